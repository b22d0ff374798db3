#include "odamot/flow/median_flow.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace odamot::flow {
namespace {

// Samples [first, last) whose centres (i + 0.5) * step lie in [lo, hi), within [0, count).
void sampleRange(double lo, double hi, int step, int count, int& first, int& last) {
  first = static_cast<int>(std::ceil(lo / step - 0.5));
  last = static_cast<int>(std::ceil(hi / step - 0.5));
  if (last <= first) {  // thinner than a sample: the one under the centre
    first = static_cast<int>(std::floor((lo + hi) / 2 / step));
    last = first + 1;
  }
  first = std::max(first, 0);
  last = std::min(last, count);
}

float median(std::vector<float>& values) {
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const float upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const float lower = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return (lower + upper) / 2;
}

}  // namespace

std::optional<cv::Point2f> medianFlow(const FlowField& flow, const Box& box) {
  if (!box.isValid() || flow.vectors.empty()) return std::nullopt;
  int c0, c1, r0, r1;
  sampleRange(box.x, box.x2(), flow.step, flow.cols(), c0, c1);
  sampleRange(box.y, box.y2(), flow.step, flow.rows(), r0, r1);
  if (c1 <= c0 || r1 <= r0) return std::nullopt;
  std::vector<float> dx, dy;
  dx.reserve(static_cast<size_t>(c1 - c0) * (r1 - r0));
  dy.reserve(dx.capacity());
  for (int r = r0; r < r1; ++r) {
    const auto* row = flow.vectors.ptr<cv::Point2f>(r);
    for (int c = c0; c < c1; ++c) {
      dx.push_back(row[c].x);
      dy.push_back(row[c].y);
    }
  }
  return cv::Point2f(median(dx), median(dy));
}

}  // namespace odamot::flow
