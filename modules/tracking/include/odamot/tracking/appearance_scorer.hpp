#pragma once

#include <vector>

#include "odamot/common/box.hpp"

namespace odamot::tracking {

// The category model's verdict on one window.
struct CategoryScore {
  double probability = 0;  // P(x | z; w_bar) of the best component
  int component = 0;       // that component
};

// The windows one target wants scored (its particles, or its estimate).
struct ScoringRequest {
  int target_id = -1;
  int component = 0;  // the target's category component
  std::vector<Box> boxes;
};

// Per box of a request: P(x | z; w_i) and P(x | z; w_bar_c).
struct TargetScores {
  std::vector<double> target;
  std::vector<double> category;
};

// What the tracker asks of the appearance models of frame t-1 (paper §4.1).
// The implementation over the feature map and the linear models pools every
// window once per geometry and scores all of them under the category model
// and every target model in one batched product; the tracker only sees
// probabilities, so its logic is testable on its own.
class AppearanceScorer {
 public:
  virtual ~AppearanceScorer() = default;
  // `components` is empty or has one entry per box: the category component
  // that alone scores the box (head proposals), or -1 for the best of all.
  virtual std::vector<CategoryScore> scoreCategory(const std::vector<Box>& boxes,
                                                   const std::vector<int>& components) const = 0;
  // One TargetScores per request, in order. Throws for an unknown target.
  virtual std::vector<TargetScores> scoreTargets(const std::vector<ScoringRequest>& requests) const = 0;
  // Per box: the box the generic detector's category `component` itself
  // decodes at the cell of the box's centre (a ConvNet head's box
  // regression), or an invalid Box{} where it decodes none. The default
  // decodes none (detectors without box regression: DPM, fhog templates).
  virtual std::vector<Box> decodedBoxes(const std::vector<Box>& boxes, int component) const;
};

}  // namespace odamot::tracking
