#include <cmath>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>

#include "odamot/common/random.hpp"
#include "odamot/features/fhog.hpp"
#include "odamot/proposals/dense_windows.hpp"

namespace odamot::proposals {
namespace {

using features::FeatureLevel;
using features::FeatureMap;
using ::testing::HasSubstr;

FeatureLevel noiseLevel(int rows, int cols, int channels, float cell_size, Rng& rng) {
  FeatureLevel level;
  level.rows = rows;
  level.cols = cols;
  level.channels = channels;
  level.cell_size = cell_size;
  level.scale = 8 / cell_size;
  level.data.resize(static_cast<size_t>(rows) * cols * channels);
  for (float& v : level.data) v = static_cast<float>(0.1 * rng.uniform());
  return level;
}

constexpr int kChannels = features::kFhogChannels;

features::GridFilter randomFilter(int rows, int cols, Rng& rng) {
  features::GridFilter f{{rows, cols}, {}, -0.5f};
  f.weights.resize(static_cast<size_t>(rows) * cols * kChannels);
  for (float& w : f.weights) w = static_cast<float>(rng.uniform() - 0.5);
  return f;
}

// The filter's response at (row, col), summed directly.
double directScore(const FeatureLevel& level, const features::GridFilter& f, int row, int col) {
  double s = f.bias;
  for (int r = 0; r < f.geometry.rows; ++r)
    for (int c = 0; c < f.geometry.cols; ++c)
      for (int k = 0; k < kChannels; ++k)
        s += f.weights[(static_cast<size_t>(r) * f.geometry.cols + c) * kChannels + k] * level.at(row + r, col + c, k);
  return s;
}

// Writes the filter's own weights (its best-matching pattern) at (row, col).
void plant(FeatureLevel& level, const features::GridFilter& f, int row, int col) {
  for (int r = 0; r < f.geometry.rows; ++r) {
    for (int c = 0; c < f.geometry.cols; ++c) {
      for (int k = 0; k < kChannels; ++k) {
        level.data[((static_cast<size_t>(row + r)) * level.cols + col + c) * level.channels + k] =
            2 * f.weights[(static_cast<size_t>(r) * f.geometry.cols + c) * kChannels + k];
      }
    }
  }
}

// Three levels, finest first: cells of 8, 11.3 and 16 image pixels.
FeatureMap pyramid(Rng& rng) {
  FeatureMap map;
  map.kind = "fhog";
  map.image_width = 320;
  map.image_height = 240;
  map.levels = {noiseLevel(30, 40, kChannels, 8, rng), noiseLevel(21, 28, kChannels, 11.3f, rng),
                noiseLevel(15, 20, kChannels, 16, rng)};
  return map;
}

TEST(DenseWindows, RecoversThePlantedLocationAndScale) {
  Rng rng(2);
  FeatureMap map = pyramid(rng);
  const std::vector<features::GridFilter> filters{randomFilter(5, 3, rng), randomFilter(3, 5, rng)};
  plant(map.levels[1], filters[1], 7, 12);
  DenseWindowParams params;
  params.top_k = 20;
  params.sample_ratio = 0;
  const DenseWindowProposals generator(params, filters);
  const auto proposals = generator.propose({cv::Mat(), &map, 0});
  ASSERT_EQ(proposals.size(), 20u);
  const Proposal& best = proposals.front();
  EXPECT_EQ(best.filter, 1);
  EXPECT_EQ(best.component, -1);
  EXPECT_FALSE(best.sampled);
  const Box expected{12 * 11.3, 7 * 11.3, 5 * 11.3, 3 * 11.3};
  EXPECT_NEAR(best.box.x, expected.x, 1e-3);
  EXPECT_NEAR(best.box.y, expected.y, 1e-3);
  EXPECT_NEAR(best.box.w, expected.w, 1e-3);
  EXPECT_NEAR(best.box.h, expected.h, 1e-3);
  EXPECT_NEAR(best.objectness, directScore(map.levels[1], filters[1], 7, 12), 1e-3);
  for (size_t i = 1; i < proposals.size(); ++i) {
    EXPECT_GE(proposals[i - 1].objectness, proposals[i].objectness);
    for (size_t j = 0; j < i; ++j) EXPECT_LE(iou(proposals[i].box, proposals[j].box), params.nms_iou);
  }
}

TEST(DenseWindows, NmsEqualsPlainGreedyNms) {
  Rng rng(5);
  const FeatureMap map = pyramid(rng);
  const std::vector<features::GridFilter> filters{randomFilter(4, 2, rng), randomFilter(2, 3, rng)};
  DenseWindowParams params;
  params.top_k = 150;
  params.sample_ratio = 0;
  params.max_outside_fraction = 0;
  const auto proposals = DenseWindowProposals(params, filters).propose({cv::Mat(), &map, 0});
  // Every placement, enumerated as (level, filter, row, col), through common's NMS.
  std::vector<Box> boxes;
  std::vector<double> scores;
  for (const FeatureLevel& level : map.levels) {
    const auto dense = features::scoreDense(level, filters, 0, 0);
    for (const auto& d : dense) {
      for (int r = 0; r < d.scores.rows; ++r) {
        for (int c = 0; c < d.scores.cols; ++c) {
          boxes.push_back(clip(d.placementBox(r, c), map.image_width, map.image_height));
          scores.push_back(d.scores.at<float>(r, c));
        }
      }
    }
  }
  const auto kept = nonMaximumSuppression(boxes, scores, params.nms_iou, params.top_k);
  ASSERT_EQ(proposals.size(), kept.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    EXPECT_EQ(proposals[i].box, boxes[kept[i]]) << i;
    EXPECT_EQ(proposals[i].objectness, scores[kept[i]]) << i;
  }
}

TEST(DenseWindows, SamplingIsSeededPerFrameAndDeterministic) {
  Rng rng(3);
  const FeatureMap map = pyramid(rng);
  const std::vector<features::GridFilter> filters{randomFilter(4, 4, rng)};
  DenseWindowParams params;
  params.top_k = 40;
  params.sample_ratio = 0.5;
  const DenseWindowProposals generator(params, filters);
  const auto a = generator.propose({cv::Mat(), &map, 5});
  const auto b = generator.propose({cv::Mat(), &map, 5});
  const auto c = generator.propose({cv::Mat(), &map, 6});
  ASSERT_EQ(a.size(), 60u);
  ASSERT_EQ(b.size(), a.size());
  int sampled = 0, differs = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].box, b[i].box);
    EXPECT_EQ(a[i].objectness, b[i].objectness);
    EXPECT_EQ(a[i].sampled, i >= 40);
    sampled += a[i].sampled;
    differs += a[i].box != c[i].box;
  }
  EXPECT_EQ(sampled, 20);
  EXPECT_GT(differs, 0);                                          // another frame draws other negatives
  for (size_t i = 0; i < 40; ++i) EXPECT_EQ(a[i].box, c[i].box);  // the top windows do not depend on the frame
  // Sampled windows cover several scales.
  std::set<double> widths;
  for (size_t i = 40; i < a.size(); ++i) widths.insert(a[i].box.w);
  EXPECT_GE(widths.size(), 2u);
}

// The levels are scored on OpenCV's threads: the proposals, sampled ones
// included, are the same with one thread and with two.
TEST(DenseWindows, ProposalsDoNotDependOnTheThreadCount) {
  Rng rng(5);
  const FeatureMap map = pyramid(rng);
  const std::vector<features::GridFilter> filters{randomFilter(4, 4, rng), randomFilter(3, 5, rng)};
  DenseWindowParams params;
  params.top_k = 40;
  params.sample_ratio = 0.5;
  const DenseWindowProposals generator(params, filters);
  const int before = cv::getNumThreads();
  cv::setNumThreads(1);
  const auto one = generator.propose({cv::Mat(), &map, 2});
  cv::setNumThreads(2);
  const auto two = generator.propose({cv::Mat(), &map, 2});
  cv::setNumThreads(before);
  ASSERT_EQ(one.size(), 60u);
  ASSERT_EQ(two.size(), one.size());
  for (size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].box, two[i].box) << i;
    EXPECT_EQ(one[i].objectness, two[i].objectness) << i;
    EXPECT_EQ(one[i].component, two[i].component) << i;
  }
}

TEST(DenseWindows, BadInputsGiveClearErrors) {
  Rng rng(4);
  FeatureMap map = pyramid(rng);
  const DenseWindowParams params;
  EXPECT_THAT([&] { DenseWindowProposals(params, {}); }, ::testing::Throws<std::invalid_argument>());
  const features::GridFilter short_weights{{2, 2}, std::vector<float>(100, 0.f), 0};
  EXPECT_THAT([&] { DenseWindowProposals(params, {short_weights}); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("filter 0 of 2x2 fhog cells needs 128 weights, got 100")));
  features::GridFilter not_finite = randomFilter(2, 2, rng);
  not_finite.weights[3] = std::nanf("");
  EXPECT_THROW(DenseWindowProposals(params, {not_finite}), std::invalid_argument);
  const DenseWindowProposals ok(params, {randomFilter(2, 2, rng)});
  EXPECT_THROW(ok.propose({cv::Mat(), nullptr, 0}), std::invalid_argument);
  map.kind = "minifv";
  EXPECT_THAT(
      [&] {
        ok.propose({cv::Mat(), &map, 0});
      },
      ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("needs an fhog feature map, got 'minifv'")));
  DenseWindowParams bad;
  bad.top_k = 0;
  EXPECT_THROW(DenseWindowProposals(bad, {randomFilter(2, 2, rng)}), ConfigError);
  EXPECT_THAT(
      [] { DenseWindowParams::fromConfig(ConfigSection::loadString("d:\n  nms_iou: 2\n", "d.yaml").section("d")); },
      ::testing::ThrowsMessage<ConfigError>(HasSubstr("d.yaml:2: key 'd.nms_iou'")));
}

}  // namespace
}  // namespace odamot::proposals
