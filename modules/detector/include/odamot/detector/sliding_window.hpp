#pragma once

// The sliding-window detector: every component's filter correlated with every
// fhog pyramid level (features::scoreDense), then non-maximum suppression.

#include <vector>

#include "odamot/common/config.hpp"
#include "odamot/detector/linear_model.hpp"
#include "odamot/features/feature_map.hpp"

namespace odamot::detector {

struct SlidingWindowParams {
  // Windows scoring below this are dropped (raw score, before calibration).
  double score_threshold = -1.5;
  // Greedy NMS overlap (IoU) across components and levels.
  double nms_iou = 0.5;
  // Kept after NMS, best first.
  int max_detections = 500;
  // Windows kept per level before NMS, best first (bounds the NMS cost).
  int max_candidates_per_level = 2000;
  // A filter may hang outside the image by up to this share of its size,
  // over truncation cells (DPM's padding), to find truncated objects. 0 by
  // default: without their parts, DPM root filters over-score windows on the
  // padding (VOC car root filters on kitti_car_frames 0001: AP 0.37 at 0,
  // 0.08 at 0.25, 0.05 at 0.5; docs/results.md).
  double max_outside_fraction = 0.0;

  static SlidingWindowParams fromConfig(const ConfigSection& section);
};

struct Detection {
  Box box;              // clipped to the image
  double score = 0;     // raw linear score of its component
  double log_odds = 0;  // a * score + b with the component's calibration, else the score
  int component = 0;
};

// Detections are ranked (for NMS and output) by log-odds, so the components
// of a calibrated model compete on a common scale; without calibration this
// is the raw score, as in DPM. Throws std::invalid_argument when the model is not fhog or the map is not
// an fhog map.
std::vector<Detection> detectSlidingWindow(const features::FeatureMap& map, const CategoryModel& model,
                                           const SlidingWindowParams& params);

}  // namespace odamot::detector
