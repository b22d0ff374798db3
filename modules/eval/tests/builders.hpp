#pragma once

// Small hand-made sequences for the evaluator's tests.

#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "odamot/common/error.hpp"
#include "odamot/eval.hpp"
#include "odamot_test/files.hpp"

namespace odamot::eval::testing {

// A sequence of `frames` frames named "s" with no boxes yet.
inline SequenceBoxes sequence(int frames) { return SequenceBoxes({"s", 0, frames}, "test"); }

// Adds a box given by its corners. truncation / occlusion are the KITTI levels.
inline void put(SequenceBoxes& s, int frame, int id, const std::string& type, double x1, double y1, double x2,
                double y2, int truncation = 0, int occlusion = 0) {
  TrackBox b;
  b.id = id;
  b.type = type;
  b.box = Box::fromCorners(x1, y1, x2, y2);
  b.truncation = truncation;
  b.occlusion = occlusion;
  s.add(frame, b);
}

inline ClearMotCounts kittiCar(const SequenceBoxes& gt, const SequenceBoxes& results) {
  return kittiClearMot(gt, results, KittiClass::Car);
}

// Expects `load` to throw an InputError whose message holds `where` (file:line) and `what`.
inline void expectError(const std::function<void()>& load, const std::string& where, const std::string& what) {
  try {
    load();
    FAIL() << "expected an InputError at " << where;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(where), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

using odamot::testing::freshDir;
using odamot::testing::writeText;

}  // namespace odamot::eval::testing
