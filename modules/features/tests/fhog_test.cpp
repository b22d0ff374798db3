#include <cmath>
#include <cstring>
#include <numeric>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "odamot/common/fingerprint.hpp"
#include "odamot/features.hpp"
#include "odamot_test/shared_data.hpp"

namespace odamot::features {
namespace {

using ::testing::HasSubstr;

float cellSum(const FeatureLevel& level, int r, int c, int first, int count) {
  float s = 0;
  for (int k = first; k < first + count; ++k) s += level.at(r, c, k);
  return s;
}

// A vertical step from dark (left) to bright (right) at column `edge`.
cv::Mat verticalStep(int width, int height, int edge, bool dark_to_bright) {
  cv::Mat image(height, width, CV_8UC1, cv::Scalar(dark_to_bright ? 20 : 220));
  image.colRange(edge, width).setTo(dark_to_bright ? 220 : 20);
  return image;
}

TEST(Fhog, VerticalEdgeVotesForTheHorizontalGradientBins) {
  const FeatureLevel level = computeFhogLevel(verticalStep(64, 64, 32, true), 8);
  ASSERT_EQ(level.rows, 8);
  ASSERT_EQ(level.cols, 8);
  ASSERT_EQ(level.channels, kFhogChannels);
  // Cells 3 and 4 hold the edge (pixels 31 and 32 have dx = 200, bin 0).
  for (int c : {3, 4}) {
    const float sensitive = cellSum(level, 4, c, 0, 18);
    EXPECT_GT(level.at(4, c, 0), 0.1f);
    EXPECT_FLOAT_EQ(level.at(4, c, 0), sensitive) << "only bin 0 (dx > 0) is used";
    EXPECT_FLOAT_EQ(level.at(4, c, 18), cellSum(level, 4, c, 18, 9)) << "only insensitive bin 0";
    EXPECT_GT(level.at(4, c, 27), 0.0f);
    EXPECT_EQ(level.at(4, c, kFhogTruncationChannel), 0.0f);
  }
  // Flat cells far from the edge have no gradient at all.
  EXPECT_EQ(cellSum(level, 4, 0, 0, 31), 0.0f);
  EXPECT_EQ(cellSum(level, 4, 7, 0, 31), 0.0f);
}

TEST(Fhog, OppositeContrastUsesTheOppositeSensitiveBinAndTheSameInsensitiveOne) {
  const FeatureLevel bright = computeFhogLevel(verticalStep(64, 64, 32, true), 8);
  const FeatureLevel dark = computeFhogLevel(verticalStep(64, 64, 32, false), 8);
  for (int c : {3, 4}) {
    EXPECT_FLOAT_EQ(dark.at(4, c, 9), bright.at(4, c, 0));
    EXPECT_EQ(dark.at(4, c, 0), 0.0f);
    for (int k = 18; k < kFhogChannels; ++k) EXPECT_FLOAT_EQ(dark.at(4, c, k), bright.at(4, c, k)) << "channel " << k;
  }
}

TEST(Fhog, ClippedValuesFollowTheBlockNormalisation) {
  // A lone strong edge saturates the 0.2 clipping in all 4 blocks of its cell:
  // channel 0 = 0.5 * 4 * 0.2, texture = 0.2357 * 0.2 (only bin 0 is non-zero).
  const FeatureLevel level = computeFhogLevel(verticalStep(64, 64, 32, true), 8);
  EXPECT_NEAR(level.at(4, 4, 0), 0.4f, 1e-6);
  EXPECT_NEAR(level.at(4, 4, 27), 0.2357f * 0.2f, 1e-6);
}

TEST(Fhog, ColourTakesTheStrongestChannel) {
  cv::Mat grey = verticalStep(48, 48, 24, true);
  cv::Mat colour(48, 48, CV_8UC3, cv::Scalar(50, 50, 50));
  // Red carries the step, blue a weaker one: red wins.
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 48; ++x) {
      colour.at<cv::Vec3b>(y, x) = cv::Vec3b(x >= 24 ? 60 : 50, 50, grey.at<uint8_t>(y, x));
    }
  }
  const FeatureLevel from_grey = computeFhogLevel(grey, 8);
  const FeatureLevel from_colour = computeFhogLevel(colour, 8);
  ASSERT_EQ(from_grey.data.size(), from_colour.data.size());
  for (size_t i = 0; i < from_grey.data.size(); ++i) ASSERT_FLOAT_EQ(from_grey.data[i], from_colour.data[i]);
}

TEST(Fhog, RejectsUnsupportedImages) {
  EXPECT_THROW(computeFhogLevel(cv::Mat(), 8), std::invalid_argument);
  EXPECT_THROW(computeFhogLevel(cv::Mat(16, 16, CV_32F, cv::Scalar(0)), 8), std::invalid_argument);
  const FhogExtractor extractor;
  EXPECT_THROW(extractor.computeMap(cv::Mat(16, 16, CV_8UC4, cv::Scalar(0))), std::invalid_argument);
}

TEST(FhogPyramid, LevelsGoFromHalfCellsToTheCoarsestOctave) {
  FhogParams params;
  params.levels_per_octave = 4;
  const FhogExtractor extractor(params);
  const FeatureMap map = extractor.computeMap(verticalStep(320, 200, 100, true));
  EXPECT_EQ(map.kind, "fhog");
  EXPECT_EQ(map.params_hash, extractor.paramsHash());
  ASSERT_GE(map.levels.size(), 8u);
  // Upsampled octave first: 4 px cells at scale 2 (= 8 px cells at twice the resolution).
  EXPECT_FLOAT_EQ(map.levels[0].cell_size, 4.0f);
  EXPECT_FLOAT_EQ(map.levels[0].scale, 2.0f);
  EXPECT_EQ(map.levels[0].cols, 80);
  EXPECT_FLOAT_EQ(map.levels[4].cell_size, 8.0f);
  EXPECT_EQ(map.levels[4].cols, 40);
  for (size_t l = 1; l < map.levels.size(); ++l) {
    EXPECT_NEAR(map.levels[l].cell_size / map.levels[l - 1].cell_size, std::pow(2.0, 0.25), 1e-5) << "level " << l;
    EXPECT_NEAR(map.levels[l].cell_size * map.levels[l].scale, 8.0f, 1e-4);
  }
  // The coarsest level keeps at least min_level_cells along the short side.
  EXPECT_GE(std::min(map.levels.back().rows, map.levels.back().cols), params.min_level_cells);
  params.upsampled_octave = false;
  const FeatureMap plain = FhogExtractor(params).computeMap(verticalStep(320, 200, 100, true));
  EXPECT_EQ(plain.levels.size() + 4, map.levels.size());
  EXPECT_NE(FhogExtractor(params).paramsHash(), extractor.paramsHash());
}

TEST(FhogParams, ReadsConfigStrictly) {
  const auto p = FhogParams::fromConfig(
      ConfigSection::loadString("fhog:\n  levels_per_octave: 5\n  upsampled_octave: false\n").section("fhog"));
  EXPECT_EQ(p.levels_per_octave, 5);
  EXPECT_FALSE(p.upsampled_octave);
  EXPECT_THROW(FhogParams::fromConfig(ConfigSection::loadString("fhog:\n  levels: 5\n").section("fhog")), ConfigError);
  EXPECT_THROW(FhogParams::fromConfig(ConfigSection::loadString("fhog:\n  cell_size: 7\n").section("fhog")),
               ConfigError);
}

// A textured image, so every cell differs.
cv::Mat noiseImage(int width, int height) {
  cv::Mat image(height, width, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  return image;
}

class FhogPooling : public ::testing::Test {
 protected:
  FhogPooling() : extractor_(params()), map_(extractor_.computeMap(noiseImage(240, 160))) {}
  static FhogParams params() {
    FhogParams p;
    p.levels_per_octave = 3;
    return p;
  }
  FhogExtractor extractor_;
  FeatureMap map_;
};

TEST_F(FhogPooling, BoxOnTheGridCopiesTheCells) {
  const TemplateGeometry geometry{3, 5};
  for (const int l : {0, 2, 4}) {
    const FeatureLevel& level = map_.levels[l];
    const int r0 = 2, c0 = 3;
    const Box box{c0 * level.cell_size, r0 * static_cast<double>(level.cell_size), 5.0 * level.cell_size,
                  3.0 * level.cell_size};
    ASSERT_EQ(FhogExtractor::bestLevel(map_, box, geometry), l);
    const DescriptorMatrix d = extractor_.pool(map_, {box}, geometry);
    ASSERT_EQ(d.cols(), 3 * 5 * kFhogChannels);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 5; ++j) {
        for (int k = 0; k < kFhogChannels; ++k) {
          ASSERT_EQ(d(0, (i * 5 + j) * kFhogChannels + k), level.at(r0 + i, c0 + j, k))
              << "level " << l << " cell " << i << "," << j << " channel " << k;
        }
      }
    }
  }
}

TEST_F(FhogPooling, HalfCellShiftAveragesNeighboursAndOutsideIsTruncation) {
  const TemplateGeometry geometry{2, 2};
  const FeatureLevel& level = map_.levels[0];
  const double cs = level.cell_size;
  // Shifted right by half a cell: each template cell is the mean of two cells.
  const DescriptorMatrix d = extractor_.pool(map_, {Box{4.5 * cs, 3 * cs, 2 * cs, 2 * cs}}, geometry);
  for (int k = 0; k < kFhogChannels; ++k) {
    EXPECT_NEAR(d(0, k), 0.5f * (level.at(3, 4, k) + level.at(3, 5, k)), 1e-6);
  }
  // A box left of the image reads truncation cells.
  const DescriptorMatrix outside = extractor_.pool(map_, {Box{-3 * cs, 0, 2 * cs, 2 * cs}}, geometry);
  for (int k = 0; k < kFhogChannels; ++k) EXPECT_EQ(outside(0, k), k == kFhogTruncationChannel ? 1.0f : 0.0f);
}

TEST_F(FhogPooling, RejectsForeignMapsAndBadInput) {
  FhogParams other = params();
  other.levels_per_octave = 4;
  EXPECT_THAT(
      [&] {
        FhogExtractor(other).pool(map_, {Box{0, 0, 40, 24}}, {3, 5});
      },
      ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("params hash " + hashText(extractor_.paramsHash()) +
                                                                ", expected 'fhog' with " +
                                                                hashText(FhogExtractor(other).paramsHash()))));
  EXPECT_THROW(extractor_.pool(map_, {Box{0, 0, 40, 24}}, {0, 5}), std::invalid_argument);
  EXPECT_THROW(extractor_.pool(map_, {Box{0, 0, NAN, 24}}, {3, 5}), std::invalid_argument);
  EXPECT_EQ(extractor_.pool(map_, {}, {3, 5}).rows(), 0);
}

TEST_F(FhogPooling, DenseScoresEqualPooledWindowScores) {
  std::vector<GridFilter> filters(2);
  filters[0].geometry = {3, 5};
  filters[1].geometry = {4, 2};
  cv::RNG rng(3);
  for (GridFilter& f : filters) {
    f.weights.resize(static_cast<size_t>(extractor_.dimension(f.geometry)));
    for (float& w : f.weights) w = static_cast<float>(rng.uniform(-1.0, 1.0));
    f.bias = -0.5f;
  }
  const int l = 3;
  const std::vector<DenseScores> dense = scoreDense(map_.levels[l], filters, 2, 3);
  ASSERT_EQ(dense.size(), 2u);
  for (size_t f = 0; f < filters.size(); ++f) {
    const DenseScores& s = dense[f];
    ASSERT_EQ(s.scores.rows, map_.levels[l].rows + 4 - filters[f].geometry.rows + 1);
    ASSERT_EQ(s.scores.cols, map_.levels[l].cols + 6 - filters[f].geometry.cols + 1);
    for (const auto& [i, j] :
         std::vector<std::pair<int, int>>{{0, 0}, {3, 4}, {s.scores.rows - 1, s.scores.cols - 1}}) {
      const Box box = s.placementBox(i, j);
      ASSERT_EQ(FhogExtractor::bestLevel(map_, box, filters[f].geometry), l);
      const DescriptorMatrix d = extractor_.pool(map_, {box}, filters[f].geometry);
      const float pooled =
          Eigen::Map<const Eigen::VectorXf>(filters[f].weights.data(), d.cols()).dot(d.row(0)) + filters[f].bias;
      EXPECT_NEAR(s.scores.at<float>(i, j), pooled, 1e-4) << "filter " << f << " placement " << i << "," << j;
    }
  }
  GridFilter wrong = filters[0];
  wrong.weights.pop_back();
  EXPECT_THROW(scoreDense(map_.levels[l], wrong, 0, 0), std::invalid_argument);
}

TEST(FhogRealImage, KittiFrameMapHasTheExpectedPyramid) {
  ODAMOT_REQUIRE_SHARED("data/kitti_car_frames/0001/000010.png");
  const cv::Mat image = cv::imread((odamot::testing::sharedDir() / "data/kitti_car_frames/0001/000010.png").string());
  ASSERT_EQ(image.cols, 1242);
  const FhogExtractor extractor;
  const FeatureMap map = extractor.computeMap(image);
  // DPM's pyramid for 1242x375 with interval 10: the upsampled octave, then
  // levels down to >= 5 cells on the 375 px side.
  EXPECT_EQ(map.levels[0].cols, 311);
  EXPECT_EQ(map.levels[10].cols, 155);
  EXPECT_EQ(map.levels[10].rows, 47);
  EXPECT_GE(map.levels.back().rows, 5);
  EXPECT_LT(map.levels.back().rows, 5 * std::pow(2.0, 0.1) + 1);
  // Natural images have every orientation; sensitive bins sum to about the
  // insensitive ones.
  const FeatureLevel& level = map.levels[10];
  double sensitive = 0, insensitive = 0;
  for (int r = 0; r < level.rows; ++r) {
    for (int c = 0; c < level.cols; ++c) {
      sensitive += cellSum(level, r, c, 0, 18);
      insensitive += cellSum(level, r, c, 18, 9);
    }
  }
  EXPECT_GT(sensitive, 0.0);
  EXPECT_GT(insensitive, 0.5 * sensitive);
}

// The pyramid's chains of levels run on OpenCV's threads: the map is bitwise
// the same with one and with two, and level for level in the same order.
TEST(FhogRealImage, TheMapDoesNotDependOnTheThreadCount) {
  ODAMOT_REQUIRE_SHARED("data/kitti_car_frames/0001/000010.png");
  const cv::Mat image = cv::imread((odamot::testing::sharedDir() / "data/kitti_car_frames/0001/000010.png").string());
  const FhogExtractor extractor;
  const int before = cv::getNumThreads();
  cv::setNumThreads(1);
  const FeatureMap one = extractor.computeMap(image);
  cv::setNumThreads(2);
  const FeatureMap two = extractor.computeMap(image);
  cv::setNumThreads(before);
  ASSERT_EQ(one.levels.size(), two.levels.size());
  for (size_t l = 0; l < one.levels.size(); ++l) {
    EXPECT_EQ(one.levels[l].cell_size, two.levels[l].cell_size) << "level " << l;
    EXPECT_EQ(one.levels[l].scale, two.levels[l].scale) << "level " << l;
    ASSERT_EQ(one.levels[l].data.size(), two.levels[l].data.size()) << "level " << l;
    EXPECT_EQ(std::memcmp(one.levels[l].data.data(), two.levels[l].data.data(), one.levels[l].data.size() * 4), 0)
        << "level " << l;
  }
}

}  // namespace
}  // namespace odamot::features
