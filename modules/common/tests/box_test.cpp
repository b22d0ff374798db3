#include <cmath>

#include <gtest/gtest.h>

#include "odamot/common/box.hpp"

namespace odamot {
namespace {

TEST(Box, IouOfHandComputedBoxes) {
  const Box a{0, 0, 10, 10}, b{5, 0, 10, 10};
  EXPECT_DOUBLE_EQ(intersectionArea(a, b), 50.0);
  EXPECT_DOUBLE_EQ(iou(a, b), 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(iou(a, a), 1.0);
  EXPECT_DOUBLE_EQ(iou(a, Box{20, 20, 5, 5}), 0.0);
  EXPECT_DOUBLE_EQ(iou(a, Box{0, 0, 0, 0}), 0.0);
}

TEST(Box, IntersectionOverOwnArea) {
  const Box small{2, 2, 2, 2}, big{0, 0, 10, 10};
  EXPECT_DOUBLE_EQ(intersectionOverOwnArea(small, big), 1.0);
  EXPECT_DOUBLE_EQ(intersectionOverOwnArea(big, small), 0.04);
}

TEST(Box, CornersAndValidity) {
  const Box b = Box::fromCorners(1, 2, 4, 8);
  EXPECT_EQ(b, (Box{1, 2, 3, 6}));
  EXPECT_DOUBLE_EQ(b.x2(), 4);
  EXPECT_TRUE(b.isValid());
  EXPECT_FALSE((Box{0, 0, -1, 3}).isValid());
  EXPECT_FALSE((Box{0, std::nan(""), 1, 3}).isValid());
  EXPECT_EQ(clip(Box{-5, -5, 10, 10}, 4, 4), (Box{0, 0, 4, 4}));
}

TEST(Box, NmsKeepsBestAndBreaksTiesByIndex) {
  const std::vector<Box> boxes{{0, 0, 10, 10}, {1, 1, 10, 10}, {50, 50, 10, 10}, {0, 0, 10, 10}};
  const std::vector<double> scores{0.5, 0.9, 0.3, 0.9};
  EXPECT_EQ(nonMaximumSuppression(boxes, scores, 0.5), (std::vector<int>{1, 2}));
  // Box 0 duplicates box 3 (IoU 1), so only it goes at any threshold below 1.
  EXPECT_EQ(nonMaximumSuppression(boxes, scores, 0.99), (std::vector<int>{1, 3, 2}));
  EXPECT_EQ(nonMaximumSuppression(boxes, scores, 0.99, 2), (std::vector<int>{1, 3}));
  EXPECT_THROW(nonMaximumSuppression(boxes, {1.0}, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace odamot
