#pragma once

#include <vector>

#include "odamot/common/box.hpp"
#include "odamot/tracking/appearance_scorer.hpp"

namespace odamot::tracking {

// A window the category model accepts.
struct Detection {
  Box box;
  double score = 0;
  int component = 0;  // the category component that fired
};

// The valid boxes whose category probability exceeds `threshold`, after
// greedy NMS at `nms_iou`, best first. Used by ODAMOT to start new targets
// and by the SORT-style baseline as its detections.
std::vector<Detection> detectionsAbove(const std::vector<Box>& boxes, const std::vector<CategoryScore>& scores,
                                       double threshold, double nms_iou);

}  // namespace odamot::tracking
