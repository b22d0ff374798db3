#include <gtest/gtest.h>

#include "odamot/flow/median_flow.hpp"

namespace odamot::flow {
namespace {

// A 6 x 4 field whose flow at pixel (c, r) is (c, 10 r).
FlowField rampField(int step = 1) {
  FlowField f;
  f.step = step;
  f.image_width = 6 * step;
  f.image_height = 4 * step;
  f.vectors.create(4, 6, CV_32FC2);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 6; ++c) f.vectors.at<cv::Point2f>(r, c) = cv::Point2f(c, 10.0f * r);
  return f;
}

TEST(MedianFlow, MedianOfTheSamplesInsideTheBox) {
  // Columns 1..3 (odd count) and rows 0..1 (even count: mean of the middle two).
  const auto v = medianFlow(rampField(), Box{1, 0, 3, 2});
  ASSERT_TRUE(v.has_value());
  EXPECT_FLOAT_EQ(v->x, 2.0f);
  EXPECT_FLOAT_EQ(v->y, 5.0f);
}

TEST(MedianFlow, IsRobustToOutliers) {
  FlowField f = rampField();
  for (int c = 0; c < 6; ++c)
    for (int r = 0; r < 4; ++r) f.vectors.at<cv::Point2f>(r, c) = cv::Point2f(2, -1);
  f.vectors.at<cv::Point2f>(1, 1) = cv::Point2f(500, 500);
  f.vectors.at<cv::Point2f>(2, 2) = cv::Point2f(-500, 90);
  const auto v = medianFlow(f, Box{0, 0, 6, 4});
  ASSERT_TRUE(v.has_value());
  EXPECT_FLOAT_EQ(v->x, 2.0f);
  EXPECT_FLOAT_EQ(v->y, -1.0f);
}

TEST(MedianFlow, ClipsBoxesPartlyOutsideTheImage) {
  // Only columns 4, 5 and row 3 are inside.
  const auto v = medianFlow(rampField(), Box{4, 3, 10, 10});
  ASSERT_TRUE(v.has_value());
  EXPECT_FLOAT_EQ(v->x, 4.5f);
  EXPECT_FLOAT_EQ(v->y, 30.0f);
  const auto left = medianFlow(rampField(), Box{-5, -5, 6, 6});  // column 0, row 0
  ASSERT_TRUE(left.has_value());
  EXPECT_FLOAT_EQ(left->x, 0.0f);
  EXPECT_FLOAT_EQ(left->y, 0.0f);
}

TEST(MedianFlow, EmptyInvalidOrOutsideBoxesHaveNoVelocity) {
  EXPECT_FALSE(medianFlow(rampField(), Box{1, 1, 0, 2}).has_value());
  EXPECT_FALSE(medianFlow(rampField(), Box{1, 1, -2, 2}).has_value());
  EXPECT_FALSE(medianFlow(rampField(), Box{std::nan(""), 1, 2, 2}).has_value());
  EXPECT_FALSE(medianFlow(rampField(), Box{20, 1, 2, 2}).has_value());
  EXPECT_FALSE(medianFlow(rampField(), Box{-9, 1, 3, 2}).has_value());
  EXPECT_FALSE(medianFlow(FlowField{}, Box{0, 0, 2, 2}).has_value());
}

TEST(MedianFlow, BoxThinnerThanASampleUsesTheSampleUnderItsCentre) {
  const auto v = medianFlow(rampField(), Box{3.1, 2.2, 0.3, 0.2});
  ASSERT_TRUE(v.has_value());
  EXPECT_FLOAT_EQ(v->x, 3.0f);
  EXPECT_FLOAT_EQ(v->y, 20.0f);
}

TEST(MedianFlow, CoarseFieldsMapBoxesThroughTheStep) {
  // Step 4: sample c is centred at 4 c + 2; the box [5, 15) holds centres 6, 10, 14.
  const auto v = medianFlow(rampField(4), Box{5, 0, 10, 7});
  ASSERT_TRUE(v.has_value());
  EXPECT_FLOAT_EQ(v->x, 2.0f);
  EXPECT_FLOAT_EQ(v->y, 5.0f);  // centres 2 and 6 are in [0, 7)
}

}  // namespace
}  // namespace odamot::flow
