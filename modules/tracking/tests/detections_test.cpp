#include <gtest/gtest.h>

#include "odamot/tracking/detections.hpp"

namespace odamot::tracking {
namespace {

TEST(Detections, ThresholdValidityAndNms) {
  const std::vector<Box> boxes{{0, 0, 10, 20}, {1, 0, 10, 20}, {50, 0, 10, 20}, {80, 0, 0, 20}, {90, 0, 10, 20}};
  const std::vector<CategoryScore> scores{{0.7, 0}, {0.9, 1}, {0.65, 0}, {0.99, 0}, {0.4, 1}};
  const auto d = detectionsAbove(boxes, scores, 0.6, 0.3);
  // Box 1 suppresses box 0, the empty box 3 and the weak box 4 are dropped.
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].box, boxes[1]);
  EXPECT_EQ(d[0].component, 1);
  EXPECT_DOUBLE_EQ(d[0].score, 0.9);
  EXPECT_EQ(d[1].box, boxes[2]);
  EXPECT_THROW(detectionsAbove(boxes, {}, 0.5, 0.3), std::invalid_argument);
}

}  // namespace
}  // namespace odamot::tracking
