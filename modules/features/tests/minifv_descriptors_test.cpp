#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "minifv_test_support.hpp"
#include "odamot/features/minifv_descriptors.hpp"

namespace odamot::features {
namespace {

constexpr int kD = DenseDescriptorParams::kGradientDimension;
constexpr int kOrient = DenseDescriptorParams::kOrientations;

// Energy of each orientation summed over the 16 spatial bins.
std::vector<float> orientationTotals(const DescriptorRows& values, int row) {
  std::vector<float> totals(kOrient, 0.0f);
  for (int i = 0; i < kD; ++i) totals[i % kOrient] += values(row, i);
  return totals;
}

TEST(MiniFvDescriptors, GridCoversTheImage) {
  const cv::Mat image = testing::texture(37, 21, 1);
  const DenseDescriptors d = computeDenseDescriptors(image, 4, {});
  EXPECT_EQ(d.rows, 6);
  EXPECT_EQ(d.cols, 10);
  EXPECT_EQ(d.values.rows(), 60);
  EXPECT_EQ(d.values.cols(), 128);
  DenseDescriptorParams colour;
  colour.colour = true;
  EXPECT_EQ(computeDenseDescriptors(image, 5, colour).values.cols(), 224);
}

TEST(MiniFvDescriptors, EdgeEnergyIsInTheGradientOrientation) {
  // Dark left half, bright right half: the gradient points along +x
  // (orientation bin 0); the transposed image has it along +y (bin 2).
  cv::Mat vertical_edge(64, 64, CV_8U, cv::Scalar(30));
  vertical_edge.colRange(32, 64).setTo(220);
  const cv::Mat horizontal_edge = vertical_edge.t();
  const int centre = 8 * 16 + 8;  // cell (8, 8) at step 4: pixel (34, 34)
  for (const auto& [image, bin] : {std::pair{vertical_edge, 0}, std::pair{horizontal_edge, 2}}) {
    const DescriptorRows v = computeDenseDescriptors(image, 4, {}).values;
    const std::vector<float> totals = orientationTotals(v, centre);
    for (int k = 0; k < kOrient; ++k) {
      if (k != bin) {
        EXPECT_LT(totals[k], 1e-3f * totals[bin]) << "orientation " << k;
      }
    }
    EXPECT_NEAR(v.row(centre).norm(), 1.0f, 1e-5f);
    // Far from the edge the image is flat: no descriptor.
    EXPECT_EQ(v.row(0).norm(), 0.0f);
  }
}

TEST(MiniFvDescriptors, LowContrastPatchesFade) {
  const cv::Mat strong = testing::texture(64, 64, 2);
  cv::Mat weak;
  strong.convertTo(weak, CV_8U, 0.02, 120);  // about 5 grey levels of contrast
  const int centre = 8 * 16 + 8;
  const float strong_norm = computeDenseDescriptors(strong, 4, {}).values.row(centre).norm();
  const float weak_norm = computeDenseDescriptors(weak, 4, {}).values.row(centre).norm();
  EXPECT_NEAR(strong_norm, 1.0f, 1e-5f);
  EXPECT_GT(weak_norm, 0.0f);
  EXPECT_LT(weak_norm, 0.5f);
}

TEST(MiniFvDescriptors, ColourStatisticsOfAUniformPatch) {
  const cv::Mat image(48, 48, CV_8UC3, cv::Scalar(50, 100, 200));
  DenseDescriptorParams p;
  p.colour = true;
  const DescriptorRows v = computeDenseDescriptors(image, 4, p).values;
  const int centre = 6 * 12 + 6;
  EXPECT_EQ(v.row(centre).head(kD).norm(), 0.0f);
  for (int bin = 0; bin < 16; ++bin) {
    const float* stats = v.row(centre).data() + kD + bin * 6;
    EXPECT_NEAR(stats[0], 50 / 255.0f, 1e-5f);
    EXPECT_NEAR(stats[1], 100 / 255.0f, 1e-5f);
    EXPECT_NEAR(stats[2], 200 / 255.0f, 1e-5f);
    for (int k = 3; k < 6; ++k) EXPECT_NEAR(stats[k], 0.0f, 1e-3f);
  }
}

TEST(MiniFvDescriptors, GreyAndBgrAgreeOnTheGradientPart) {
  const cv::Mat bgr = testing::texture(50, 40, 3);
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  EXPECT_EQ((computeDenseDescriptors(bgr, 4, {}).values - computeDenseDescriptors(grey, 4, {}).values).norm(), 0.0f);
}

TEST(MiniFvDescriptors, RejectsBadInput) {
  const cv::Mat image = testing::texture(20, 20, 4);
  DenseDescriptorParams odd;
  odd.bin_size = 3;
  EXPECT_THROW(computeDenseDescriptors(image, 4, odd), std::invalid_argument);
  EXPECT_THROW(computeDenseDescriptors(image, 0, {}), std::invalid_argument);
  EXPECT_THROW(computeDenseDescriptors(cv::Mat(), 4, {}), std::invalid_argument);
  cv::Mat f;
  image.convertTo(f, CV_32FC3);
  EXPECT_THROW(computeDenseDescriptors(f, 4, {}), std::invalid_argument);
  EXPECT_THROW(DenseDescriptorParams::fromConfig(ConfigSection::loadString("d:\n  bin_size: 5\n").section("d")),
               ConfigError);
}

}  // namespace
}  // namespace odamot::features
