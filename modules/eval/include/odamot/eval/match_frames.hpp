#pragma once

// The per-frame data TrackEval's metrics (HOTA, Identity, CLEAR) take, and
// the ways this project builds it: TrackEval's Kitti2DBox preprocessing and
// its MotChallenge2DBox preprocessing of each MOTChallenge benchmark.

#include <vector>

#include <Eigen/Core>

#include "odamot/eval/convention.hpp"
#include "odamot/eval/kitti.hpp"
#include "odamot/eval/sequence.hpp"

namespace odamot::eval {

// One frame: ground truth and tracker ids relabelled to 0 .. n - 1 (in
// increasing order of the original ids, as TrackEval does) and the IoU of
// every (ground truth, tracker) pair.
struct MatchFrame {
  std::vector<int> gt_ids;
  std::vector<int> tracker_ids;
  Eigen::MatrixXd similarity;  // gt_ids.size() x tracker_ids.size()
};

struct MatchSequence {
  std::vector<MatchFrame> frames;
  int num_gt_ids = 0;
  int num_tracker_ids = 0;

  long numGtBoxes() const;
  long numTrackerBoxes() const;
};

// TrackEval's MotChallenge2DBox preprocessing for `convention`, per frame.
// Mot15: every result box; the ground truth that is not zero-marked.
// Mot16 / Mot20: result boxes matched (Hungarian on IoU >= 0.5, maximum total
// IoU, against every ground truth box of any class and mark) to a ground truth
// of a distractor class (motDistractorClasses) are removed; then only
// pedestrians that are not zero-marked stay as ground truth. Result boxes
// matched to other non-pedestrian classes, or to zero-marked pedestrians, stay
// (and count as false positives), as in TrackEval.
MatchSequence motChallengeFrames(const SequenceBoxes& gt, const SequenceBoxes& results, Convention convention);

// TrackEval's Kitti2DBox preprocessing for `cls`, which the KITTI benchmark's
// HOTA uses: tracker boxes of exactly that type; ground truth of that type and
// its distractor ("van"; "person" for pedestrians). Per frame, tracker boxes
// matched (Hungarian on IoU >= 0.5, maximum total IoU) to a distractor or to a
// ground truth with occlusion > 2 or truncation > 0 are removed, as are
// unmatched ones at most 25 px high or more than half inside a DontCare
// region; then only non-occluded, non-truncated ground truth of the class stays.
MatchSequence trackEvalKittiFrames(const SequenceBoxes& gt, const SequenceBoxes& results, KittiClass cls);

// IoU of every pair, ground truth in rows.
Eigen::MatrixXd iouMatrix(const std::vector<Box>& gt, const std::vector<Box>& tracker);

// The pairs (row, col) of a maximum-total-score assignment whose score is
// above `min_score`, sorted by row: scipy's linear_sum_assignment(-score)
// followed by TrackEval's "actually matched" mask.
std::vector<std::pair<int, int>> maxScoreMatches(const Eigen::MatrixXd& score, double min_score);

}  // namespace odamot::eval
