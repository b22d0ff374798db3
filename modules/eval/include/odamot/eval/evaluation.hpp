#pragma once

// Scoring one tracker against ground truth: CLEAR MOT in the chosen
// convention plus HOTA and IDF1, per sequence and combined.

#include <string>
#include <vector>

#include "odamot/eval/clear_mot.hpp"
#include "odamot/eval/convention.hpp"
#include "odamot/eval/hota.hpp"
#include "odamot/eval/kitti.hpp"
#include "odamot/eval/sequence.hpp"

namespace odamot::eval {

struct EvaluationOptions {
  Convention convention = Convention::Kitti;
  KittiClass kitti_class = KittiClass::Car;  // KITTI only
};

// The counts of one sequence, or summed over several.
struct SequenceScores {
  std::string name;
  int first_frame = 0;                 // the evaluator's number of per_frame[0]
  std::vector<FrameCounts> per_frame;  // one sequence's frames; empty when combined
  ClearMotCounts clear;
  HotaCounts hota;
  IdentityCounts identity;
};

struct Figures {
  ClearMotFigures clear;
  HotaFigures hota;
  IdentityFigures identity;
};

// Scores `results` against `gt`, which must cover the same frames (an
// std::invalid_argument otherwise).
SequenceScores evaluateSequence(const SequenceBoxes& gt, const SequenceBoxes& results,
                                const EvaluationOptions& options);

// Counts summed over the sequences, as the devkit and TrackEval combine them.
SequenceScores combineScores(const std::vector<SequenceScores>& sequences, const std::string& name);

Figures computeFigures(const SequenceScores& scores);

}  // namespace odamot::eval
