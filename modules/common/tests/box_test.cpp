#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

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

// The greedy NMS as the definition states it: every candidate, best first,
// against every box kept so far.
std::vector<int> nmsAgainstEveryKeptBox(const std::vector<Box>& boxes, const std::vector<double>& scores, double t,
                                        int max_kept) {
  std::vector<int> order(boxes.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return scores[a] > scores[b]; });
  std::vector<int> kept;
  for (const int i : order) {
    if (max_kept >= 0 && static_cast<int>(kept.size()) >= max_kept) break;
    bool suppressed = false;
    for (const int k : kept) suppressed = suppressed || iou(boxes[i], boxes[k]) > t;
    if (!suppressed) kept.push_back(i);
  }
  return kept;
}

TEST(Box, NmsEqualsComparingWithEveryKeptBoxOnRandomBoxes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  size_t suppressed = 0;
  for (int trial = 0; trial < 24; ++trial) {
    // Boxes from 1 to 400 px in a 1224x370 frame, as the head proposals'
    // anchors give; some duplicated, some empty, scores with ties.
    const int n = 50 + trial * 50;
    std::vector<Box> boxes;
    std::vector<double> scores;
    for (int i = 0; i < n; ++i) {
      const double w = std::exp(unit(rng) * std::log(400.0)), h = std::exp(unit(rng) * std::log(400.0));
      Box b{unit(rng) * 1224 - w / 4, unit(rng) * 370 - h / 4, w, h};
      if (i % 17 == 3) b.w = 0;
      if (i % 23 == 5) b.h = -2;
      if (i % 11 == 7 && !boxes.empty()) b = boxes[static_cast<size_t>(i) / 2];
      boxes.push_back(b);
      scores.push_back(std::round(unit(rng) * 50) / 50);
    }
    for (const double t : {0.0, 0.3, 0.5, 0.7, 1.0}) {
      for (const int max_kept : {-1, n / 10}) {
        const std::vector<int> expected = nmsAgainstEveryKeptBox(boxes, scores, t, max_kept);
        ASSERT_EQ(nonMaximumSuppression(boxes, scores, t, max_kept), expected)
            << "trial " << trial << " threshold " << t << " max_kept " << max_kept;
        suppressed += boxes.size() - expected.size();
      }
    }
  }
  EXPECT_GT(suppressed, 10000u);  // the comparisons decided something
}

TEST(Box, NmsOfNonFiniteBoxesAndNegativeThresholds) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Box> boxes{
      {0, 0, 10, 10}, {std::nan(""), 0, 10, 10}, {1, 1, 10, 10}, {0, 0, inf, 10}, {40, 40, 5, 5}};
  const std::vector<double> scores{0.9, 0.8, 0.7, 0.6, 0.5};
  for (const double t : {-0.5, 0.0, 0.5}) {
    EXPECT_EQ(nonMaximumSuppression(boxes, scores, t), nmsAgainstEveryKeptBox(boxes, scores, t, -1)) << t;
  }
  EXPECT_EQ(nonMaximumSuppression(boxes, scores, 0.5), (std::vector<int>{0, 1, 3, 4}));
  // Below 0 even disjoint boxes (IoU 0) suppress.
  EXPECT_EQ(nonMaximumSuppression(boxes, scores, -0.5), (std::vector<int>{0}));
}

}  // namespace
}  // namespace odamot
