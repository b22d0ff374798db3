#include "odamot/common/box.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <ostream>
#include <stdexcept>

namespace odamot {

bool Box::isValid() const {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(w) && std::isfinite(h) && w > 0 && h > 0;
}

std::ostream& operator<<(std::ostream& os, const Box& b) {
  return os << '[' << b.x << ' ' << b.y << ' ' << b.w << ' ' << b.h << ']';
}

double intersectionArea(const Box& a, const Box& b) {
  const double iw = std::min(a.x2(), b.x2()) - std::max(a.x, b.x);
  const double ih = std::min(a.y2(), b.y2()) - std::max(a.y, b.y);
  return iw > 0 && ih > 0 ? iw * ih : 0.0;
}

double iou(const Box& a, const Box& b) {
  const double inter = intersectionArea(a, b);
  const double uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

double intersectionOverOwnArea(const Box& own, const Box& other) {
  const double area = own.area();
  return area > 0 ? intersectionArea(own, other) / area : 0.0;
}

Box clip(const Box& b, double width, double height) {
  const double x1 = std::clamp(b.x, 0.0, width), y1 = std::clamp(b.y, 0.0, height);
  const double x2 = std::clamp(b.x2(), 0.0, width), y2 = std::clamp(b.y2(), 0.0, height);
  return Box::fromCorners(x1, y1, std::max(x1, x2), std::max(y1, y2));
}

std::vector<int> nonMaximumSuppression(const std::vector<Box>& boxes, const std::vector<double>& scores,
                                       double iou_threshold, int max_kept) {
  if (boxes.size() != scores.size()) {
    throw std::invalid_argument("nonMaximumSuppression: " + std::to_string(boxes.size()) + " boxes but " +
                                std::to_string(scores.size()) + " scores");
  }
  std::vector<int> order(boxes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return scores[a] > scores[b]; });
  std::vector<int> kept;
  for (int i : order) {
    if (max_kept >= 0 && static_cast<int>(kept.size()) >= max_kept) break;
    const bool suppressed =
        std::any_of(kept.begin(), kept.end(), [&](int k) { return iou(boxes[i], boxes[k]) > iou_threshold; });
    if (!suppressed) kept.push_back(i);
  }
  return kept;
}

}  // namespace odamot
