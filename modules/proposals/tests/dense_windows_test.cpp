#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/common/random.hpp"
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

LinearFilter randomFilter(int rows, int cols, int channels, Rng& rng) {
  LinearFilter f{rows, cols, channels, {}, -0.5};
  f.weights.resize(static_cast<size_t>(rows) * cols * channels);
  for (float& w : f.weights) w = static_cast<float>(rng.uniform() - 0.5);
  return f;
}

// Writes the filter's own weights (its best-matching pattern) at (row, col).
void plant(FeatureLevel& level, const LinearFilter& f, int row, int col) {
  for (int r = 0; r < f.rows; ++r) {
    for (int c = 0; c < f.cols; ++c) {
      for (int k = 0; k < f.channels; ++k) {
        level.data[((static_cast<size_t>(row + r)) * level.cols + col + c) * level.channels + k] =
            2 * f.weights[(static_cast<size_t>(r) * f.cols + c) * f.channels + k];
      }
    }
  }
}

// Three levels, finest first: cells of 8, 11.3 and 16 image pixels.
FeatureMap pyramid(Rng& rng) {
  FeatureMap map;
  map.kind = "test";
  map.image_width = 320;
  map.image_height = 240;
  map.levels = {noiseLevel(30, 40, 4, 8, rng), noiseLevel(21, 28, 4, 11.3f, rng), noiseLevel(15, 20, 4, 16, rng)};
  return map;
}

TEST(DenseWindows, CorrelationEqualsDirectSum) {
  Rng rng(1);
  const FeatureLevel level = noiseLevel(9, 11, 3, 8, rng);
  const std::vector<LinearFilter> filters{randomFilter(3, 2, 3, rng), randomFilter(1, 4, 3, rng),
                                          randomFilter(10, 2, 3, rng)};
  const auto maps = correlateFilters(level, filters);
  ASSERT_EQ(maps.size(), 3u);
  EXPECT_TRUE(maps[2].empty());  // taller than the level
  for (int f = 0; f < 2; ++f) {
    const LinearFilter& filter = filters[f];
    ASSERT_EQ(maps[f].rows, level.rows - filter.rows + 1);
    ASSERT_EQ(maps[f].cols, level.cols - filter.cols + 1);
    for (int r = 0; r < maps[f].rows; ++r) {
      for (int c = 0; c < maps[f].cols; ++c) {
        double direct = filter.bias;
        for (int dr = 0; dr < filter.rows; ++dr)
          for (int dc = 0; dc < filter.cols; ++dc)
            for (int k = 0; k < 3; ++k)
              direct += filter.weights[(dr * filter.cols + dc) * 3 + k] * level.at(r + dr, c + dc, k);
        EXPECT_NEAR(maps[f].at<float>(r, c), direct, 1e-5) << f << " " << r << " " << c;
      }
    }
  }
}

TEST(DenseWindows, RecoversThePlantedLocationAndScale) {
  Rng rng(2);
  FeatureMap map = pyramid(rng);
  const std::vector<LinearFilter> filters{randomFilter(5, 3, 4, rng), randomFilter(3, 5, 4, rng)};
  plant(map.levels[1], filters[1], 7, 12);
  DenseWindowParams params;
  params.top_k = 20;
  params.sample_ratio = 0;
  const DenseWindowProposals generator(params, filters);
  const auto proposals = generator.propose({cv::Mat(), &map, 0});
  ASSERT_EQ(proposals.size(), 20u);
  const Proposal& best = proposals.front();
  EXPECT_EQ(best.component, 1);
  EXPECT_FALSE(best.sampled);
  const Box expected{12 * 11.3, 7 * 11.3, 5 * 11.3, 3 * 11.3};
  EXPECT_NEAR(best.box.x, expected.x, 1e-3);
  EXPECT_NEAR(best.box.y, expected.y, 1e-3);
  EXPECT_NEAR(best.box.w, expected.w, 1e-3);
  EXPECT_NEAR(best.box.h, expected.h, 1e-3);
  for (size_t i = 1; i < proposals.size(); ++i) {
    EXPECT_GE(proposals[i - 1].objectness, proposals[i].objectness);
    for (size_t j = 0; j < i; ++j) EXPECT_LE(iou(proposals[i].box, proposals[j].box), params.nms_iou);
  }
}

TEST(DenseWindows, SamplingIsSeededPerFrameAndDeterministic) {
  Rng rng(3);
  const FeatureMap map = pyramid(rng);
  const std::vector<LinearFilter> filters{randomFilter(4, 4, 4, rng)};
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
  EXPECT_GT(differs, 0);  // another frame draws other negatives
  for (size_t i = 0; i < 40; ++i) EXPECT_EQ(a[i].box, c[i].box);  // the top windows do not depend on the frame
  // Sampled windows cover several scales.
  std::set<double> widths;
  for (size_t i = 40; i < a.size(); ++i) widths.insert(a[i].box.w);
  EXPECT_GE(widths.size(), 2u);
}

TEST(DenseWindows, BadInputsGiveClearErrors) {
  Rng rng(4);
  const FeatureMap map = pyramid(rng);
  const DenseWindowParams params;
  EXPECT_THAT([&] { DenseWindowProposals(params, {}); }, ::testing::Throws<std::invalid_argument>());
  LinearFilter short_weights{2, 2, 4, std::vector<float>(15, 0.f), 0};
  try {
    DenseWindowProposals generator(params, {short_weights});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("filter 0: linear filter: 2x2x4 needs 16 weights, got 15"));
  }
  const DenseWindowProposals wrong_channels(params, {randomFilter(2, 2, 32, rng)});
  try {
    wrong_channels.propose({cv::Mat(), &map, 0});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("filter 0 has 32 channels, the feature level 4"));
  }
  const DenseWindowProposals ok(params, {randomFilter(2, 2, 4, rng)});
  EXPECT_THROW(ok.propose({cv::Mat(), nullptr, 0}), std::invalid_argument);
  DenseWindowParams bad;
  bad.top_k = 0;
  EXPECT_THROW(DenseWindowProposals(bad, {randomFilter(2, 2, 4, rng)}), ConfigError);
  EXPECT_THAT(
      [] { DenseWindowParams::fromConfig(ConfigSection::loadString("d:\n  nms_iou: 2\n", "d.yaml").section("d")); },
      ::testing::ThrowsMessage<ConfigError>(HasSubstr("d.yaml:2: key 'd.nms_iou'")));
}

}  // namespace
}  // namespace odamot::proposals
