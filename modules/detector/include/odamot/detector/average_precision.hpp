#pragma once

// Detection average precision, PASCAL VOC style: detections sorted by score,
// each matched to the unmatched ground-truth box it overlaps most (IoU >=
// threshold); matches to "ignore" boxes (DontCare, too small) are neither true
// nor false positives; AP is the area under the interpolated precision/recall
// curve (all points, VOC 2010+).

#include <vector>

#include "odamot/common/box.hpp"

namespace odamot::detector {

struct ImageGroundTruth {
  std::vector<Box> objects;
  std::vector<Box> ignored;
};

struct ScoredBox {
  int image = 0;
  Box box;
  double score = 0;
};

struct PrecisionRecall {
  double average_precision = 0;
  int ground_truth = 0;
  int true_positives = 0;
  int false_positives = 0;
  double max_recall = 0;
};

PrecisionRecall averagePrecision(const std::vector<ImageGroundTruth>& truth, const std::vector<ScoredBox>& detections,
                                 double iou_threshold);

}  // namespace odamot::detector
