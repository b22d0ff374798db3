#pragma once

#include <iosfwd>
#include <vector>

namespace odamot {

// An axis-aligned box in image pixels: top-left corner (x, y), width w, height h.
struct Box {
  double x = 0, y = 0, w = 0, h = 0;

  static Box fromCorners(double x1, double y1, double x2, double y2) { return {x1, y1, x2 - x1, y2 - y1}; }
  double x2() const { return x + w; }
  double y2() const { return y + h; }
  double cx() const { return x + w / 2; }
  double cy() const { return y + h / 2; }
  double area() const { return w > 0 && h > 0 ? w * h : 0.0; }
  // True when every coordinate is finite and w, h are positive.
  bool isValid() const;
  bool operator==(const Box& o) const { return x == o.x && y == o.y && w == o.w && h == o.h; }
  bool operator!=(const Box& o) const { return !(*this == o); }
};

// Prints "[x y w h]" (test messages, logs).
std::ostream& operator<<(std::ostream& os, const Box& b);

double intersectionArea(const Box& a, const Box& b);
// Intersection over union, 0 when either box is empty.
double iou(const Box& a, const Box& b);
// Intersection over the area of `own` (KITTI's DontCare rule), 0 when `own` is empty.
double intersectionOverOwnArea(const Box& own, const Box& other);
// Box clipped to [0, width) x [0, height); may become empty.
Box clip(const Box& b, double width, double height);

// Greedy non-maximum suppression: indices of kept boxes, highest score first.
// Ties in score keep the lower index first, so the result is deterministic.
// A box is kept unless iou() with a kept box exceeds the threshold; for
// thresholds >= 0 over finite boxes, it is compared only with the kept boxes
// that intersect it (a grid of them), which decides the same.
std::vector<int> nonMaximumSuppression(const std::vector<Box>& boxes, const std::vector<double>& scores,
                                       double iou_threshold, int max_kept = -1);

}  // namespace odamot
