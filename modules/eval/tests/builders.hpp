#pragma once

// Small hand-made sequences for the evaluator's tests.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "odamot/eval.hpp"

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

// A new empty folder under the gtest temp dir, named after the running test.
inline std::filesystem::path freshDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::path(::testing::TempDir()) / "odamot_eval" /
                   (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string writeText(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

}  // namespace odamot::eval::testing
