#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "odamot/common/random.hpp"
#include "odamot/features.hpp"
#include "odamot_test/shared_data.hpp"

namespace odamot::features {
namespace {

using ::testing::HasSubstr;

FeatureLevel smallLevel() {
  FeatureLevel level;
  level.rows = 2;
  level.cols = 3;
  level.channels = 2;
  level.scale = 0.5f;
  level.cell_size = 16;
  // Channel 0 spans [-3, 4], channel 1 is all zero.
  level.data = {4.0f, 0, -3.0f, 0, 1.0f, 0, 0.25f, 0, 2.0f, 0, -0.1f, 0};
  return level;
}

TEST(Quantization, PerChannelScaleMapsTheLargestMagnitudeToFullRange) {
  const QuantizedLevel q = quantize(smallLevel());
  ASSERT_EQ(q.channel_scale.size(), 2u);
  EXPECT_FLOAT_EQ(q.channel_scale[0], 4.0f / 32767);
  EXPECT_EQ(q.channel_scale[1], 0.0f);
  EXPECT_EQ(q.data[0], 32767);
  EXPECT_EQ(q.data[2], static_cast<int16_t>(std::lround(-3.0 / 4.0 * 32767)));
  EXPECT_EQ(q.data[1], 0);
  const FeatureLevel back = dequantize(q);
  EXPECT_EQ(back.rows, 2);
  EXPECT_EQ(back.cell_size, 16.0f);
  EXPECT_EQ(back.scale, 0.5f);
  for (size_t i = 0; i < back.data.size(); ++i) {
    EXPECT_LE(std::abs(back.data[i] - smallLevel().data[i]), maxQuantizationError(q) * 1.0001f) << "value " << i;
  }
}

TEST(Quantization, QuantaAreTheValueOverTheScaleRoundedHalfAwayFromZero) {
  // Channel 0 spans +-32767 (scale exactly 1): halves such as 2.5 and -2.5
  // must round away from zero, as std::round does; channel 1 holds random
  // values of another scale, channel 2 a denormal maximum (scale 0),
  // channel 3 values whose scale is subnormal (about 3e-41).
  FeatureLevel level;
  level.rows = 1;
  level.channels = 4;
  std::vector<float> channel0{32767.0f, -32767.0f, 0.5f, -0.5f, 1.5f, -1.5f, 2.5f, -2.5f, 0.49999997f, -0.49999997f};
  Rng rng(7);
  for (int i = 0; i < 200; ++i) channel0.push_back(static_cast<float>(rng.uniform() * 65534.0 - 32767.0));
  level.cols = static_cast<int>(channel0.size());
  for (int c = 0; c < level.cols; ++c) {
    level.data.push_back(channel0[c]);
    level.data.push_back(static_cast<float>(rng.uniform() * 6.0 - 3.0));
    level.data.push_back(c == 0 ? 1e-42f : 0.0f);
    level.data.push_back(static_cast<float>((rng.uniform() * 2.0 - 1.0) * 1e-36));
  }
  const QuantizedLevel q = quantize(level);
  ASSERT_EQ(q.channel_scale[0], 1.0f);
  ASSERT_EQ(q.channel_scale[2], 0.0f);
  ASSERT_GT(q.channel_scale[3], 0.0f);
  ASSERT_LT(q.channel_scale[3], std::numeric_limits<float>::min());
  for (std::size_t i = 0; i < level.data.size(); ++i) {
    const float s = q.channel_scale[i % 4];
    const float expected = s > 0 ? std::clamp(std::round(level.data[i] / s), -32767.0f, 32767.0f) : 0.0f;
    EXPECT_EQ(q.data[i], static_cast<int16_t>(expected)) << "value " << i << " = " << level.data[i];
  }
  EXPECT_EQ(q.data[2 * 4], 1);   // 0.5
  EXPECT_EQ(q.data[3 * 4], -1);  // -0.5
  EXPECT_EQ(q.data[6 * 4], 3);   // 2.5
  EXPECT_EQ(q.data[8 * 4], 0);   // 0.49999997
}

TEST(Quantization, RejectsNonFiniteValuesAndCorruptLevels) {
  FeatureLevel bad = smallLevel();
  bad.data[3] = NAN;
  EXPECT_THAT([&] { quantize(bad); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("value 3")));
  QuantizedLevel q = quantize(smallLevel());
  q.data.pop_back();
  EXPECT_THAT([&] { dequantize(q); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("data holds 11")));
  q = quantize(smallLevel());
  q.channel_scale.push_back(1);
  EXPECT_THAT([&] { dequantize(q); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("channel_scale")));
  q = quantize(smallLevel());
  q.channel_scale[1] = -1;
  EXPECT_THROW(dequantize(q), std::invalid_argument);
  QuantizedMap map;
  map.levels = {quantize(smallLevel()), q};
  EXPECT_THAT([&] { dequantize(map); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("level 1")));
}

// Features pooled from the decoded map match the in-memory ones within the
// bound stated in quantization.hpp, on a real KITTI frame.
TEST(Quantization, PooledFeaturesOfTheDecodedMapStayWithinTheBound) {
  ODAMOT_REQUIRE_SHARED("data/kitti_car_frames/0016/000007.png");
  const cv::Mat image = cv::imread((odamot::testing::sharedDir() / "data/kitti_car_frames/0016/000007.png").string());
  ASSERT_FALSE(image.empty());
  const FhogExtractor extractor;
  const FeatureMap map = extractor.computeMap(image);
  const QuantizedMap message = quantize(map);
  const FeatureMap decoded = dequantize(message);
  EXPECT_EQ(decoded.kind, map.kind);
  EXPECT_EQ(decoded.params_hash, map.params_hash);
  ASSERT_EQ(decoded.levels.size(), map.levels.size());
  float bound = 0;
  for (const QuantizedLevel& level : message.levels) bound = std::max(bound, maxQuantizationError(level));
  // fhog values are at most 0.4 (two clipped halves): the bound is ~6e-6.
  EXPECT_LT(bound, 1e-5f);

  std::vector<Box> boxes;
  cv::RNG rng(11);
  for (int i = 0; i < 300; ++i) {
    const double h = rng.uniform(20.0, 300.0);
    const double w = h * rng.uniform(0.4, 3.0);
    boxes.push_back({rng.uniform(-50.0, 1242.0), rng.uniform(-50.0, 375.0), w, h});
  }
  const TemplateGeometry geometry{4, 11};
  const DescriptorMatrix original = extractor.pool(map, boxes, geometry);
  const DescriptorMatrix restored = extractor.pool(decoded, boxes, geometry);
  const float worst = (original - restored).cwiseAbs().maxCoeff();
  EXPECT_LE(worst, bound * 1.001f);
  EXPECT_GT(worst, 0.0f) << "quantisation should lose something";

  const size_t bytes = encodedLevelsBytes(message);
  ::testing::Test::RecordProperty("fhog_message_bytes", static_cast<int>(bytes));
  std::cout << "fhog map of 1242x375 (" << map.levels.size() << " levels): " << bytes << " bytes as int16\n";
  EXPECT_GT(bytes, 1000000u);
  EXPECT_LT(bytes, 16000000u);
}

}  // namespace
}  // namespace odamot::features
