#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/common/error.hpp"
#include "odamot/common/random.hpp"
#include "odamot/flow/quantized_flow.hpp"

namespace odamot::flow {
namespace {

using ::testing::HasSubstr;

FlowField randomField(int width, int height, double spread, uint64_t seed) {
  Rng rng(seed);
  FlowField f;
  f.image_width = width;
  f.image_height = height;
  f.vectors.create(height, width, CV_32FC2);
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c)
      f.vectors.at<cv::Point2f>(r, c) =
          cv::Point2f(static_cast<float>(spread * rng.normal()), static_cast<float>(spread * rng.normal()));
  return f;
}

// The mean over the block of sample (br, bc), cut at the border, computed directly.
cv::Point2d blockMean(const FlowField& f, int step, int br, int bc) {
  cv::Point2d sum(0, 0);
  int n = 0;
  for (int y = br * step; y < std::min((br + 1) * step, f.image_height); ++y)
    for (int x = bc * step; x < std::min((bc + 1) * step, f.image_width); ++x, ++n) sum += cv::Point2d(f.at(y, x));
  return sum / n;
}

TEST(QuantizedFlow, ErrorIsAtMostHalfAQuantumOfTheBlockMean) {
  // 37 x 21 is not a multiple of the step: the last blocks are partial.
  const FlowField field = randomField(37, 21, 8.0, 7);
  const int step = 4;
  const float scale = 1.0f / 64;
  const QuantizedFlow q = quantize(field, step, scale);
  ASSERT_EQ(q.rows, 6);
  ASSERT_EQ(q.cols, 10);
  ASSERT_EQ(q.data.size(), 6u * 10u * 2u);
  const FlowField decoded = dequantize(q);
  ASSERT_EQ(decoded.step, step);
  ASSERT_EQ(decoded.image_width, 37);
  double worst = 0;
  for (int r = 0; r < q.rows; ++r) {
    for (int c = 0; c < q.cols; ++c) {
      const cv::Point2d truth = blockMean(field, step, r, c);
      const cv::Point2f got = decoded.at(r, c);
      worst = std::max({worst, std::abs(got.x - truth.x), std::abs(got.y - truth.y)});
    }
  }
  EXPECT_LE(worst, scale / 2 + 1e-6);
  EXPECT_GT(worst, scale / 8);  // the values really were rounded
}

// Each block's mean summed pixel by pixel over the whole field, row by row: the order quantize()
// must keep, so that its quanta do not change with how its loops are arranged.
std::vector<int16_t> quantaSummedPixelByPixel(const FlowField& f, int step, double scale) {
  const int rows = (f.image_height + step - 1) / step, cols = (f.image_width + step - 1) / step;
  std::vector<int16_t> quanta(static_cast<size_t>(rows) * cols * 2);
  for (int br = 0; br < rows; ++br) {
    std::vector<double> sx(cols, 0.0), sy(cols, 0.0);
    const int y1 = std::min((br + 1) * step, f.image_height);
    for (int y = br * step; y < y1; ++y) {
      for (int x = 0; x < f.image_width; ++x) {
        sx[x / step] += f.vectors.at<cv::Point2f>(y, x).x;
        sy[x / step] += f.vectors.at<cv::Point2f>(y, x).y;
      }
    }
    for (int bc = 0; bc < cols; ++bc) {
      const double count = static_cast<double>(std::min((bc + 1) * step, f.image_width) - bc * step) * (y1 - br * step);
      for (int k = 0; k < 2; ++k) {
        const double q = std::round((k == 0 ? sx[bc] : sy[bc]) / count / scale);
        quanta[(static_cast<size_t>(br) * cols + bc) * 2 + k] =
            static_cast<int16_t>(std::clamp(q, -double{kMaxQuantum}, double{kMaxQuantum}));
      }
    }
  }
  return quanta;
}

TEST(QuantizedFlow, QuantaEqualThoseOfAPixelByPixelSumBitForBit) {
  for (const auto& [width, height, step] : {std::tuple{37, 23, 4}, std::tuple{1224, 370, 4}, std::tuple{9, 5, 1}}) {
    const FlowField field = randomField(width, height, 3.0, 11 + step);
    const float scale = 0.05f;
    EXPECT_EQ(quantize(field, step, scale).data, quantaSummedPixelByPixel(field, step, scale))
        << width << "x" << height << " step " << step;
  }
}

TEST(QuantizedFlow, ClampsLargeFlows) {
  FlowField field = randomField(8, 8, 1.0, 3);
  field.vectors.at<cv::Point2f>(0, 0) = cv::Point2f(1000.0f, -1000.0f);
  const QuantizedFlow q = quantize(field, 1, 1.0f / 64);
  EXPECT_EQ(q.data[0], kMaxQuantum);
  EXPECT_EQ(q.data[1], -kMaxQuantum);
  EXPECT_FLOAT_EQ(dequantize(q).at(0, 0).x, kMaxQuantum / 64.0f);
}

TEST(QuantizedFlow, StepOneRoundTripsValuesOnTheQuantumGrid) {
  FlowField field = randomField(5, 3, 1.0, 11);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 5; ++c) field.vectors.at<cv::Point2f>(r, c) = cv::Point2f(0.25f * c - 1, -0.5f * r);
  const FlowField back = dequantize(quantize(field, 1, 0.25f));
  EXPECT_EQ(cv::norm(back.vectors, field.vectors, cv::NORM_INF), 0.0);
}

TEST(QuantizedFlow, RejectsBadInput) {
  FlowField field = randomField(6, 4, 1.0, 5);
  field.vectors.at<cv::Point2f>(2, 3).y = std::nanf("");
  try {
    quantize(field, 2, 0.1f);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("pixel (x 3, y 2) is not finite"));
  }
  EXPECT_THROW(quantize(randomField(6, 4, 1.0, 5), 0, 0.1f), std::invalid_argument);
  EXPECT_THROW(quantize(randomField(6, 4, 1.0, 5), 2, 0.0f), std::invalid_argument);
}

std::string dequantizeError(QuantizedFlow q) {
  try {
    dequantize(q);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(QuantizedFlow, InconsistentMessageNamesTheField) {
  const QuantizedFlow good = quantize(randomField(10, 7, 1.0, 9), 3, 0.05f);
  EXPECT_EQ(dequantizeError(good), "");
  QuantizedFlow q = good;
  q.rows = 2;
  EXPECT_THAT(dequantizeError(q), HasSubstr("rows is 2 but image_height 7 with step 3 needs 3"));
  q = good;
  q.data.pop_back();
  EXPECT_THAT(dequantizeError(q), HasSubstr("data holds 23 values, expected rows * cols * 2 = 24"));
  q = good;
  q.scale = std::nanf("");
  EXPECT_THAT(dequantizeError(q), HasSubstr("scale must be positive and finite"));
  q = good;
  q.step = 0;
  EXPECT_THAT(dequantizeError(q), HasSubstr("step must be >= 1"));
  // Sizes near INT_MAX (a fuzzed flow_t): the block count is computed
  // without overflow, and the message is refused for its rows.
  q = good;
  q.image_height = 2147483647;
  q.step = 2147483000;
  EXPECT_THAT(dequantizeError(q), HasSubstr("rows is 3 but image_height 2147483647 with step 2147483000 needs 2"));
}

}  // namespace
}  // namespace odamot::flow
