#include "odamot/detector/average_precision.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace odamot::detector {

PrecisionRecall averagePrecision(const std::vector<ImageGroundTruth>& truth, const std::vector<ScoredBox>& detections,
                                 double iou_threshold) {
  PrecisionRecall out;
  for (const ImageGroundTruth& t : truth) out.ground_truth += static_cast<int>(t.objects.size());
  std::vector<int> order(detections.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return detections[a].score > detections[b].score; });
  std::vector<std::vector<bool>> used(truth.size());
  for (size_t i = 0; i < truth.size(); ++i) used[i].assign(truth[i].objects.size(), false);

  std::vector<double> precision, recall;
  int tp = 0, fp = 0;
  for (const int d : order) {
    const ScoredBox& det = detections[d];
    if (det.image < 0 || det.image >= static_cast<int>(truth.size())) {
      throw std::invalid_argument("averagePrecision: detection of image " + std::to_string(det.image) + ", only " +
                                  std::to_string(truth.size()) + " images");
    }
    const ImageGroundTruth& t = truth[det.image];
    int best = -1;
    double best_iou = iou_threshold;
    for (size_t g = 0; g < t.objects.size(); ++g) {
      const double o = iou(det.box, t.objects[g]);
      if (o >= best_iou && !used[det.image][g]) {
        best_iou = o;
        best = static_cast<int>(g);
      }
    }
    if (best >= 0) {
      used[det.image][best] = true;
      ++tp;
    } else {
      const bool ignored = std::any_of(t.ignored.begin(), t.ignored.end(), [&](const Box& b) {
        return iou(det.box, b) >= iou_threshold || intersectionOverOwnArea(det.box, b) >= 0.5;
      });
      if (ignored) continue;
      ++fp;
    }
    precision.push_back(static_cast<double>(tp) / (tp + fp));
    recall.push_back(out.ground_truth > 0 ? static_cast<double>(tp) / out.ground_truth : 0.0);
  }
  out.true_positives = tp;
  out.false_positives = fp;
  out.max_recall = recall.empty() ? 0.0 : recall.back();
  if (out.ground_truth == 0) return out;
  // Area under the precision envelope (precision made monotone from the right).
  for (int i = static_cast<int>(precision.size()) - 2; i >= 0; --i)
    precision[i] = std::max(precision[i], precision[i + 1]);
  double previous_recall = 0;
  for (size_t i = 0; i < precision.size(); ++i) {
    out.average_precision += (recall[i] - previous_recall) * precision[i];
    previous_recall = recall[i];
  }
  return out;
}

}  // namespace odamot::detector
