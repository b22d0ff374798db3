#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "minifv_test_support.hpp"
#include "odamot/common/fingerprint.hpp"
#include "odamot/features/minifv.hpp"
#include "odamot/features/quantization.hpp"
#include "odamot_test/shared_data.hpp"

namespace odamot::features {
namespace {

using ::testing::HasSubstr;

class MiniFv : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { extractor_ = new MiniFvExtractor(testing::textureModel(), 4); }
  static void TearDownTestSuite() {
    delete extractor_;
    extractor_ = nullptr;
  }
  static const MiniFvExtractor& extractor() { return *extractor_; }
  static MiniFvExtractor* extractor_;
};
MiniFvExtractor* MiniFv::extractor_ = nullptr;

// The descriptor of one box written out directly: for each region, the cells
// whose centres lie in it, their statistics summed and turned into the Fisher
// vector, then signed square root and L2 normalisation.
Eigen::RowVectorXf directDescriptor(const FeatureMap& map, const Box& box, int step) {
  const FeatureLevel& level = map.levels.at(0);
  const int k = level.channels / 2;
  Eigen::RowVectorXf fv = Eigen::RowVectorXf::Zero(17 * level.channels);
  auto region = [&](int index, double x0, double x1, double y0, double y1) {
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(level.channels);
    int n = 0;
    for (int r = 0; r < level.rows; ++r)
      for (int c = 0; c < level.cols; ++c) {
        const double cx = (c + 0.5) * step, cy = (r + 0.5) * step;
        if (cx < x0 || cx >= x1 || cy < y0 || cy >= y1) continue;
        ++n;
        for (int j = 0; j < level.channels; ++j) sum[j] += level.at(r, c, j);
      }
    if (n == 0) return;
    for (int j = 0; j < level.channels; ++j)
      fv[index * level.channels + j] = static_cast<float>(j < k ? sum[j] / n : sum[j] / (n * std::sqrt(2.0)));
  };
  region(0, box.x, box.x2(), box.y, box.y2());
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      region(1 + 4 * i + j, box.x + box.w * j / 4, box.x + box.w * (j + 1) / 4, box.y + box.h * i / 4,
             box.y + box.h * (i + 1) / 4);
  for (int i = 0; i < fv.size(); ++i) fv[i] = std::copysign(std::sqrt(std::abs(fv[i])), fv[i]);
  if (fv.norm() > 0) fv /= fv.norm();
  return fv;
}

TEST_F(MiniFv, DimensionIsThePapers2176) {
  EXPECT_EQ(extractor().dimension(), 2176);
  EXPECT_EQ(extractor().kind(), "minifv");
}

TEST_F(MiniFv, MapHoldsOneCellPerDescriptor) {
  const FeatureMap map = extractor().computeMap(testing::texture(123, 77, 5));
  ASSERT_EQ(map.levels.size(), 1u);
  EXPECT_EQ(map.levels[0].rows, 20);
  EXPECT_EQ(map.levels[0].cols, 31);
  EXPECT_EQ(map.levels[0].channels, 128);
  EXPECT_EQ(map.levels[0].cell_size, 4.0f);
  EXPECT_EQ(map.params_hash, extractor().paramsHash());
}

TEST_F(MiniFv, PoolingWithIntegralImagesEqualsDirectComputation) {
  const FeatureMap map = extractor().computeMap(testing::texture(150, 100, 6));
  Rng rng(7);
  std::vector<Box> boxes{{0, 0, 150, 100},      {-20, -10, 60, 50}, {120, 70, 80, 80}, {33.3, 41.7, 2.5, 3.1},
                         {10.2, 20.9, 7.3, 30}, {300, 300, 10, 10}, {5, 5, 0, 10}};
  for (int i = 0; i < 40; ++i) {
    boxes.push_back(
        {rng.uniform() * 170 - 20, rng.uniform() * 120 - 20, 2 + rng.uniform() * 100, 2 + rng.uniform() * 80});
  }
  const DescriptorMatrix pooled = extractor().pool(map, boxes);
  ASSERT_EQ(pooled.rows(), static_cast<Eigen::Index>(boxes.size()));
  ASSERT_EQ(pooled.cols(), 2176);
  for (size_t b = 0; b < boxes.size(); ++b) {
    const Eigen::RowVectorXf direct = directDescriptor(map, boxes[b], 4);
    EXPECT_LT((pooled.row(static_cast<Eigen::Index>(b)) - direct).cwiseAbs().maxCoeff(), 1e-5f) << "box " << b;
  }
  // Outside the image and empty boxes give zero rows; the others have unit norm.
  EXPECT_EQ(pooled.row(5).norm(), 0.0f);
  EXPECT_EQ(pooled.row(6).norm(), 0.0f);
  EXPECT_NEAR(pooled.row(0).norm(), 1.0f, 1e-5f);
  EXPECT_NEAR(pooled.row(1).norm(), 1.0f, 1e-5f);
}

TEST_F(MiniFv, PoolingAReusedIntegralGivesTheSameRows) {
  const FeatureMap map = extractor().computeMap(testing::texture(90, 60, 8));
  const std::vector<Box> boxes{{10, 10, 40, 30}, {0, 0, 90, 60}};
  const MiniFvIntegral integral = extractor().integrate(map);
  EXPECT_EQ(extractor().pool(integral, boxes), extractor().pool(map, boxes));
}

TEST_F(MiniFv, MapIsDeterministicAndIndependentOfThreadCount) {
  const cv::Mat image = testing::texture(200, 120, 9);
  const int saved = cv::getNumThreads();
  cv::setNumThreads(1);
  const FeatureMap one = extractor().computeMap(image);
  cv::setNumThreads(2);
  const FeatureMap two = extractor().computeMap(image);
  const FeatureMap again = extractor().computeMap(image);
  cv::setNumThreads(saved);
  EXPECT_EQ(one.levels[0].data, two.levels[0].data);
  EXPECT_EQ(two.levels[0].data, again.levels[0].data);
}

// The map as it travels in features_t (int16 per channel): the region
// averages are within max_error of the in-memory ones; signed square root
// turns that into at most sqrt(max_error) per value before the final L2
// normalisation, whose effect the cosine similarity shows.
TEST_F(MiniFv, PoolingADecodedMessageMatchesTheInMemoryMap) {
  const FeatureMap map = extractor().computeMap(testing::texture(150, 100, 11));
  const QuantizedMap message = quantize(map);
  const float max_error = maxQuantizationError(message.levels.at(0));
  const FeatureMap decoded = dequantize(message);
  Rng rng(12);
  std::vector<Box> boxes;
  for (int i = 0; i < 30; ++i) {
    boxes.push_back({rng.uniform() * 120, rng.uniform() * 80, 8 + rng.uniform() * 80, 8 + rng.uniform() * 60});
  }
  const DescriptorMatrix a = extractor().pool(map, boxes), b = extractor().pool(decoded, boxes);
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    EXPECT_GT(a.row(i).dot(b.row(i)), 0.9999f) << "box " << i;
    EXPECT_LT((a.row(i) - b.row(i)).cwiseAbs().maxCoeff(), std::sqrt(max_error)) << "box " << i;
  }
  RecordProperty("max_quantization_error", std::to_string(max_error));
}

TEST_F(MiniFv, RejectsForeignMapsAndNonFiniteBoxes) {
  FeatureMap map = extractor().computeMap(testing::texture(40, 40, 10));
  const std::vector<Box> box{{0, 0, 20, 20}};
  FeatureMap other = map;
  other.params_hash ^= 1;
  try {
    extractor().pool(other, box);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("params hash " + hashText(other.params_hash) + ", expected 'minifv' with " +
                                    hashText(extractor().paramsHash())));
  }
  other = map;
  other.levels[0].data.pop_back();
  EXPECT_THROW(extractor().pool(other, box), std::invalid_argument);
  other = map;
  other.image_width = 80;
  EXPECT_THROW(extractor().pool(other, box), std::invalid_argument);
  // A size near INT_MAX (a decoded message may carry one) is refused for its
  // rows, without the overflow of (height + step - 1).
  other = map;
  other.image_height = 2147483647;
  EXPECT_THROW(extractor().pool(other, box), std::invalid_argument);
  // Another step is another extractor: its hash differs.
  const MiniFvExtractor coarse(extractor().model(), 8);
  EXPECT_NE(coarse.paramsHash(), extractor().paramsHash());
  EXPECT_THROW(coarse.pool(map, box), std::invalid_argument);
  EXPECT_THROW(extractor().pool(map, {Box{0, std::nan(""), 5, 5}}), std::invalid_argument);
}

TEST_F(MiniFv, ParamsFromConfigResolveTheModelPath) {
  const auto p = MiniFvParams::fromConfig(
      ConfigSection::loadString("minifv:\n  model: models/minifv.yaml\n  step: 6\n", "/etc/odamot/paper.yaml")
          .section("minifv"));
  EXPECT_EQ(p.model, "/etc/odamot/models/minifv.yaml");
  EXPECT_EQ(p.step, 6);
  EXPECT_THROW(MiniFvParams::fromConfig(ConfigSection::loadString("minifv:\n  step: 6\n").section("minifv")),
               ConfigError);
  const std::string path = ::testing::TempDir() + "/minifv_extractor_model.yaml";
  extractor().model().save(path);
  MiniFvParams loaded;
  loaded.model = path;
  EXPECT_EQ(MiniFvExtractor(loaded).paramsHash(), extractor().paramsHash());
}

// On a real KITTI frame: a car's descriptor (car 2 of sequence 0001, frame 10,
// from label_02) is closer to that of the same car shifted by a few pixels
// than to the road or the background above it.
TEST_F(MiniFv, NearbyWindowsOnARealFrameAreMostSimilar) {
  ODAMOT_REQUIRE_SHARED("data/kitti_car_frames/0001/000010.png");
  const cv::Mat frame =
      cv::imread((odamot::testing::sharedDir() / "data/kitti_car_frames/0001/000010.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(frame.empty());
  const FeatureMap map = extractor().computeMap(frame);
  const DescriptorMatrix d =
      extractor().pool(map, {{780, 179, 237, 156}, {784, 182, 237, 156}, {420, 250, 237, 120}, {780, 0, 237, 156}});
  const float shifted = d.row(0).dot(d.row(1));
  EXPECT_GT(shifted, 0.8f) << "road " << d.row(0).dot(d.row(2)) << ", background " << d.row(0).dot(d.row(3));
  EXPECT_GT(shifted, d.row(0).dot(d.row(2)));
  EXPECT_GT(shifted, d.row(0).dot(d.row(3)));
}

}  // namespace
}  // namespace odamot::features
