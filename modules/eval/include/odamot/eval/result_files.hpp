#pragma once

// Scoring result files against a ground truth set: what `odamot eval --results`
// does, and what odamot-run asks of the file it has just written, so the two
// tools give the same JSON for the same files.

#include <string>
#include <vector>

#include "odamot/eval/dataset.hpp"
#include "odamot/eval/report.hpp"

namespace odamot::eval {

// The frames first .. first + max_frames - 1 of `boxes`, the rest dropped (a
// run stopped early, e.g. odamot-run --max-frames). A negative max_frames, or
// one that reaches past the range, keeps everything.
SequenceBoxes firstFrames(SequenceBoxes boxes, int max_frames);

struct ResultFilesScoring {
  std::string method;                        // the row label and the JSON's "method"
  KittiClass kitti_class = KittiClass::Car;  // KITTI ground truth only
  int max_frames = -1;                       // firstFrames of every sequence; negative: all frames
};

// Scores the result file of every sequence of `set` (resultFileFor(results,
// ...)) by the set's convention. Reader warnings (input accepted
// as the reference tool accepts it) are appended to `warnings`. Throws
// InputError for a missing or malformed file.
MethodScores scoreResultFiles(const GroundTruthSet& set, const std::string& results, const ResultFilesScoring& how,
                              std::vector<std::string>& warnings);

}  // namespace odamot::eval
