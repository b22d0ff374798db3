#include "odamot/tracking/detections.hpp"

#include <stdexcept>
#include <string>

namespace odamot::tracking {

std::vector<Detection> detectionsAbove(const std::vector<Box>& boxes, const std::vector<CategoryScore>& scores,
                                       double threshold, double nms_iou) {
  if (boxes.size() != scores.size()) {
    throw std::invalid_argument("detectionsAbove: " + std::to_string(boxes.size()) + " boxes but " +
                                std::to_string(scores.size()) + " scores");
  }
  std::vector<Detection> candidates;
  std::vector<Box> candidate_boxes;
  std::vector<double> probabilities;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    if (scores[i].probability > threshold && boxes[i].isValid()) {
      candidates.push_back({boxes[i], scores[i].probability, scores[i].component});
      candidate_boxes.push_back(boxes[i]);
      probabilities.push_back(scores[i].probability);
    }
  }
  std::vector<Detection> kept;
  for (int i : nonMaximumSuppression(candidate_boxes, probabilities, nms_iou)) kept.push_back(candidates[i]);
  return kept;
}

}  // namespace odamot::tracking
