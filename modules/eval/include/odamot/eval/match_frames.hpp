#pragma once

// The per-frame data TrackEval's metrics (HOTA, Identity, CLEAR) take, and
// the two ways this project builds it: TrackEval's Kitti2DBox preprocessing
// and its MOT15 convention (no preprocessing).

#include <vector>

#include <Eigen/Core>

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

// Every box of both sides, as TrackEval's MOT15 mode evaluates them.
MatchSequence motChallengeFrames(const SequenceBoxes& gt, const SequenceBoxes& results);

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
