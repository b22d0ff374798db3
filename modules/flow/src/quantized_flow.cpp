#include "odamot/flow/quantized_flow.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "odamot/common/error.hpp"
#include "odamot/common/integer_math.hpp"

namespace odamot::flow {
namespace {

int16_t toQuantum(double value, double scale) {
  const double q = std::round(value / scale);
  return static_cast<int16_t>(std::clamp(q, -double{kMaxQuantum}, double{kMaxQuantum}));
}

// Names the first non-finite pixel of block (br, bc).
[[noreturn]] void throwAtNonFinitePixel(const FlowField& flow, int br, int bc, int step) {
  for (int y = br * step; y < std::min((br + 1) * step, flow.image_height); ++y) {
    const auto* row = flow.vectors.ptr<cv::Point2f>(y);
    for (int x = bc * step; x < std::min((bc + 1) * step, flow.image_width); ++x) {
      if (!std::isfinite(row[x].x) || !std::isfinite(row[x].y)) {
        throw std::invalid_argument("quantize: flow at pixel (x " + std::to_string(x) + ", y " + std::to_string(y) +
                                    ") is not finite");
      }
    }
  }
  throw std::logic_error("quantize: a non-finite block sum without a non-finite pixel");
}

void requireField(bool ok, const std::string& what) {
  if (!ok) throw InputError("flow message: " + what);
}

}  // namespace

QuantizedFlow quantize(const FlowField& flow, int step, float scale) {
  if (flow.step != 1 || flow.vectors.type() != CV_32FC2 || flow.cols() != flow.image_width ||
      flow.rows() != flow.image_height || flow.vectors.empty()) {
    throw std::invalid_argument("quantize: expects a non-empty full-resolution CV_32FC2 field (step 1)");
  }
  if (step < 1) throw std::invalid_argument("quantize: step must be >= 1, got " + std::to_string(step));
  if (!(scale > 0) || !std::isfinite(scale)) {
    throw std::invalid_argument("quantize: scale must be positive and finite, got " + std::to_string(scale));
  }
  QuantizedFlow q;
  q.image_width = flow.image_width;
  q.image_height = flow.image_height;
  q.step = step;
  q.rows = ceilDiv(flow.image_height, step);
  q.cols = ceilDiv(flow.image_width, step);
  q.scale = scale;
  q.data.resize(static_cast<size_t>(q.rows) * q.cols * 2);
  std::vector<double> sum_x(q.cols), sum_y(q.cols);
  for (int br = 0; br < q.rows; ++br) {
    std::fill(sum_x.begin(), sum_x.end(), 0.0);
    std::fill(sum_y.begin(), sum_y.end(), 0.0);
    const int y0 = br * step, y1 = std::min(y0 + step, flow.image_height);
    // Each block sums its pixels in the order a pixel loop would (row by row, left to right), but the
    // blocks of a row go through the k-th pixel of each block together: independent sums, no
    // division per pixel.
    const int full_blocks = flow.image_width / step;
    for (int y = y0; y < y1; ++y) {
      const auto* row = flow.vectors.ptr<cv::Point2f>(y);
      for (int k = 0; k < step; ++k) {
        for (int bc = 0; bc < full_blocks; ++bc) {
          sum_x[bc] += row[bc * step + k].x;
          sum_y[bc] += row[bc * step + k].y;
        }
      }
      for (int x = full_blocks * step; x < flow.image_width; ++x) {
        sum_x[full_blocks] += row[x].x;
        sum_y[full_blocks] += row[x].y;
      }
    }
    for (int bc = 0; bc < q.cols; ++bc) {
      // Sums of finite floats stay finite in double, so a non-finite sum means a non-finite pixel.
      if (!std::isfinite(sum_x[bc]) || !std::isfinite(sum_y[bc])) throwAtNonFinitePixel(flow, br, bc, step);
    }
    for (int bc = 0; bc < q.cols; ++bc) {
      const int x0 = bc * step, x1 = std::min(x0 + step, flow.image_width);
      const double count = static_cast<double>(x1 - x0) * (y1 - y0);
      const size_t i = (static_cast<size_t>(br) * q.cols + bc) * 2;
      q.data[i] = toQuantum(sum_x[bc] / count, scale);
      q.data[i + 1] = toQuantum(sum_y[bc] / count, scale);
    }
  }
  return q;
}

FlowField dequantize(const QuantizedFlow& m) {
  requireField(m.image_width > 0 && m.image_height > 0, "image_width and image_height must be positive, got " +
                                                            std::to_string(m.image_width) + "x" +
                                                            std::to_string(m.image_height));
  requireField(m.step >= 1, "step must be >= 1, got " + std::to_string(m.step));
  requireField(m.rows == ceilDiv(m.image_height, m.step), "rows is " + std::to_string(m.rows) + " but image_height " +
                                                              std::to_string(m.image_height) + " with step " +
                                                              std::to_string(m.step) + " needs " +
                                                              std::to_string(ceilDiv(m.image_height, m.step)));
  requireField(m.cols == ceilDiv(m.image_width, m.step),
               "cols is " + std::to_string(m.cols) + " but image_width " + std::to_string(m.image_width) +
                   " with step " + std::to_string(m.step) + " needs " + std::to_string(ceilDiv(m.image_width, m.step)));
  requireField(m.scale > 0 && std::isfinite(m.scale),
               "scale must be positive and finite, got " + std::to_string(m.scale));
  const size_t expected = static_cast<size_t>(m.rows) * m.cols * 2;
  requireField(m.data.size() == expected, "data holds " + std::to_string(m.data.size()) +
                                              " values, expected rows * cols * 2 = " + std::to_string(expected));
  FlowField field;
  field.image_width = m.image_width;
  field.image_height = m.image_height;
  field.step = m.step;
  field.vectors.create(m.rows, m.cols, CV_32FC2);
  for (int r = 0; r < m.rows; ++r) {
    auto* row = field.vectors.ptr<cv::Point2f>(r);
    for (int c = 0; c < m.cols; ++c) {
      const size_t i = (static_cast<size_t>(r) * m.cols + c) * 2;
      row[c] = cv::Point2f(m.data[i] * m.scale, m.data[i + 1] * m.scale);
    }
  }
  return field;
}

}  // namespace odamot::flow
