#pragma once

// CLEAR MOT (Bernardin & Stiefelhagen 2008) in two conventions: the KITTI
// devkit's (../shared/design/KITTI_EVAL.md) and TrackEval's MOTChallenge one.

#include <vector>

#include "odamot/eval/kitti.hpp"
#include "odamot/eval/match_frames.hpp"
#include "odamot/eval/sequence.hpp"

namespace odamot::eval {

// Counts of one sequence or, summed, of several: the devkit computes the
// figures once from the sums.
struct ClearMotCounts {
  long tp = 0;  // true positives; KITTI: including the ignored ones (the devkit's global TP)
  long fp = 0;
  long fn = 0;
  long id_switches = 0;
  long fragmentations = 0;
  long gt = 0;               // ground truth boxes that count: KITTI without the ignored ones; MOT: tp + fn
  long ignored_tp = 0;       // KITTI: matched ground truth that is ignored
  long ignored_fn = 0;       // KITTI: unmatched ground truth that is ignored
  long ignored_results = 0;  // KITTI: unmatched results ignored (neighbour class, <= 25 px, in DontCare)
  long mostly_tracked = 0;
  long partly_tracked = 0;
  long mostly_lost = 0;
  long frames = 0;
  double iou_sum = 0;  // over all true positives

  ClearMotCounts& operator+=(const ClearMotCounts& o);
};

// The counts of one frame, for per-frame plots. KITTI's tp leaves out the
// ignored true positives (unlike ClearMotCounts::tp), so that tp + fn is the
// frame's ground truth that counts; an ID switch belongs to the frame it happens in.
struct FrameCounts {
  long tp = 0;
  long fp = 0;
  long fn = 0;
  long id_switches = 0;
};

// Figures as fractions (FAR per frame); NaN where a denominator is zero.
struct ClearMotFigures {
  double mota = 0, motp = 0, moda = 0, motal = 0;
  double recall = 0, precision = 0, f1 = 0, far = 0;
  double mt = 0, pt = 0, ml = 0;  // fractions of the trajectories that count
};

// MOTA = 1 - (FN + FP + IDS) / GT, MOTP = IoU sum / TP, MODA without IDS,
// MOTAL with log10(IDS), Recall = TP / (TP + FN), Precision = TP / (TP + FP),
// FAR = FP / frames.
ClearMotFigures clearMotFigures(const ClearMotCounts& c);

// The KITTI devkit's CLEAR MOT for `cls` on one sequence: fresh gated
// Hungarian matching on 1 - IoU every frame, the ignore rules for neighbour
// classes, small and DontCare results and occluded or truncated ground truth,
// and the per-trajectory ID switch / fragmentation walk. `per_frame`, when
// given, receives the counts of every frame.
ClearMotCounts kittiClearMot(const SequenceBoxes& gt, const SequenceBoxes& results, KittiClass cls,
                             std::vector<FrameCounts>* per_frame = nullptr);

// TrackEval's CLEAR (py-motmetrics' convention): IoU >= 0.5, last frame's
// matches preferred while still valid, an ID switch whenever a ground truth's
// match differs from its previous match, even after a gap. `per_frame`, when
// given, receives the counts of every frame.
ClearMotCounts motChallengeClearMot(const MatchSequence& seq, std::vector<FrameCounts>* per_frame = nullptr);

}  // namespace odamot::eval
