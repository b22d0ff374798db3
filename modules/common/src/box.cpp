#include "odamot/common/box.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>
#include <utility>

namespace odamot {

bool Box::isValid() const {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(w) && std::isfinite(h) && w > 0 && h > 0;
}

std::ostream& operator<<(std::ostream& os, const Box& b) {
  return os << '[' << b.x << ' ' << b.y << ' ' << b.w << ' ' << b.h << ']';
}

namespace {

// A box as the overlap measures compute with it (area() is w * h for w, h > 0,
// else 0); the NMS grid keeps its kept boxes in this form.
struct Corners {
  double x1, y1, x2, y2, area;
};

Corners cornersOf(const Box& b) { return {b.x, b.y, b.x2(), b.y2(), b.area()}; }

double intersectionArea(const Corners& a, const Corners& b) {
  const double iw = std::min(a.x2, b.x2) - std::max(a.x1, b.x1);
  const double ih = std::min(a.y2, b.y2) - std::max(a.y1, b.y1);
  return iw > 0 && ih > 0 ? iw * ih : 0.0;
}

double iou(const Corners& a, const Corners& b) {
  const double inter = intersectionArea(a, b);
  if (!(inter > 0)) return 0.0;  // what the division gives too, without it
  const double uni = a.area + b.area - inter;
  return uni > 0 ? inter / uni : 0.0;
}

}  // namespace

double intersectionArea(const Box& a, const Box& b) { return intersectionArea(cornersOf(a), cornersOf(b)); }

double iou(const Box& a, const Box& b) { return iou(cornersOf(a), cornersOf(b)); }

double intersectionOverOwnArea(const Box& own, const Box& other) {
  const double area = own.area();
  return area > 0 ? intersectionArea(own, other) / area : 0.0;
}

Box clip(const Box& b, double width, double height) {
  const double x1 = std::clamp(b.x, 0.0, width), y1 = std::clamp(b.y, 0.0, height);
  const double x2 = std::clamp(b.x2(), 0.0, width), y2 = std::clamp(b.y2(), 0.0, height);
  return Box::fromCorners(x1, y1, std::max(x1, x2), std::max(y1, y2));
}

namespace {

// Boxes whose corners are finite and far from overflow: for them the grid
// below finds every kept box that iou() could count as overlapping.
bool gridFriendly(const Box& b) {
  constexpr double kLimit = 1e15;
  return std::abs(b.x) < kLimit && std::abs(b.y) < kLimit && std::abs(b.w) < kLimit && std::abs(b.h) < kLimit;
}

// The kept boxes filed in a grid over the boxes' extent: a box is listed in
// every cell its closed extent touches, so a kept box that intersects a
// candidate (iou() > 0 needs x and y extents that overlap) shares the cell of
// the point (max of the left edges, max of the top edges) with it. The cell of
// a coordinate is a monotonic function of it, which is all this needs: it
// holds for the rounded arithmetic too. A candidate is then compared only with
// the kept boxes of its cells, by the same iou() on their corners and areas,
// which gives the same decisions as comparing it with every kept box.
class KeptBoxGrid {
 public:
  KeptBoxGrid(const std::vector<Box>& boxes, const std::vector<int>& order) : boxes_(boxes) {
    double x1 = 0, y1 = 0, x2 = 0, y2 = 0, area_sum = 0;
    int counted = 0;
    for (const int i : order) {
      const Box& b = boxes[i];
      if (!(b.w > 0 && b.h > 0)) continue;
      x1 = counted == 0 ? b.x : std::min(x1, b.x);
      y1 = counted == 0 ? b.y : std::min(y1, b.y);
      x2 = counted == 0 ? b.x2() : std::max(x2, b.x2());
      y2 = counted == 0 ? b.y2() : std::max(y2, b.y2());
      area_sum += b.area();
      ++counted;
    }
    // Cells about the mean box's side: a box then touches a few cells.
    const double side = counted > 0 ? std::sqrt(area_sum / counted) : 1.0;
    origin_x_ = x1;
    origin_y_ = y1;
    cols_ = cellsAlong(x2 - x1, side);
    rows_ = cellsAlong(y2 - y1, side);
    cell_w_ = cols_ > 1 ? (x2 - x1) / cols_ : 1.0;
    cell_h_ = rows_ > 1 ? (y2 - y1) / rows_ : 1.0;
    cells_.resize(static_cast<size_t>(cols_) * rows_);
  }

  // True when a kept box overlaps boxes[i] by IoU above the threshold (>= 0).
  bool suppresses(int i, double iou_threshold) {
    const Box& box = boxes_[i];
    if (!(box.w > 0 && box.h > 0)) return false;  // iou() is 0 with every box
    const Corners b = cornersOf(box);
    return forEachCellOf(b, [&](std::vector<int>& cell) {
      for (const int k : cell) {
        if (seen_by_[k] == i) continue;
        seen_by_[k] = i;
        if (iou(b, kept_[k]) > iou_threshold) return true;
      }
      return false;
    });
  }

  void keep(int i) {
    const Box& box = boxes_[i];
    if (!(box.w > 0 && box.h > 0)) return;
    const Corners b = cornersOf(box);
    const int slot = static_cast<int>(kept_.size());
    kept_.push_back(b);
    seen_by_.push_back(-1);
    forEachCellOf(b, [&](std::vector<int>& cell) {
      cell.push_back(slot);
      return false;
    });
  }

 private:
  // Calls visit(cell) for every cell box `b` touches, until visit returns
  // true; returns whether one did.
  template <class Visit>
  bool forEachCellOf(const Corners& b, Visit visit) {
    const int c0 = col(b.x1), c1 = col(b.x2), r0 = row(b.y1), r1 = row(b.y2);
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        if (visit(cells_[static_cast<size_t>(r) * cols_ + c])) return true;
      }
    }
    return false;
  }
  static int cellsAlong(double extent, double side) {
    constexpr double kMaxCells = 64;
    return static_cast<int>(std::clamp(std::ceil(extent / std::max(side, 1e-9)), 1.0, kMaxCells));
  }
  static int cellOf(double v, double origin, double cell, int cells) {
    return static_cast<int>(std::clamp(std::floor((v - origin) / cell), 0.0, static_cast<double>(cells - 1)));
  }
  int col(double x) const { return cellOf(x, origin_x_, cell_w_, cols_); }
  int row(double y) const { return cellOf(y, origin_y_, cell_h_, rows_); }

  const std::vector<Box>& boxes_;
  double origin_x_ = 0, origin_y_ = 0, cell_w_ = 1, cell_h_ = 1;
  int cols_ = 1, rows_ = 1;
  std::vector<std::vector<int>> cells_;  // slots of kept_
  std::vector<Corners> kept_;
  std::vector<int> seen_by_;  // per slot: the candidate it was last compared with
};

}  // namespace

std::vector<int> nonMaximumSuppression(const std::vector<Box>& boxes, const std::vector<double>& scores,
                                       double iou_threshold, int max_kept) {
  if (boxes.size() != scores.size()) {
    throw std::invalid_argument("nonMaximumSuppression: " + std::to_string(boxes.size()) + " boxes but " +
                                std::to_string(scores.size()) + " scores");
  }
  // Best score first, ties in index order. Sorted as (score, index) pairs,
  // which the comparisons read without going back to `scores`.
  std::vector<std::pair<double, int>> ranked(boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i) ranked[i] = {scores[i], static_cast<int>(i)};
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<int> order(boxes.size());
  for (size_t i = 0; i < ranked.size(); ++i) order[i] = ranked[i].second;
  std::vector<int> kept;
  const auto full = [&] { return max_kept >= 0 && static_cast<int>(kept.size()) >= max_kept; };
  // Disjoint boxes have IoU 0, which suppresses only below a threshold of 0;
  // the grid skips them, so it serves thresholds >= 0 over ordinary boxes.
  if (iou_threshold >= 0 && std::all_of(boxes.begin(), boxes.end(), gridFriendly)) {
    KeptBoxGrid grid(boxes, order);
    for (const int i : order) {
      if (full()) break;
      if (grid.suppresses(i, iou_threshold)) continue;
      grid.keep(i);
      kept.push_back(i);
    }
    return kept;
  }
  for (const int i : order) {
    if (full()) break;
    const bool suppressed =
        std::any_of(kept.begin(), kept.end(), [&](int k) { return iou(boxes[i], boxes[k]) > iou_threshold; });
    if (!suppressed) kept.push_back(i);
  }
  return kept;
}

}  // namespace odamot
