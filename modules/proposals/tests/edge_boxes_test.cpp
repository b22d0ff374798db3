#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "odamot/common/error.hpp"
#include "odamot/common/random.hpp"
#include "odamot/proposals/edge_boxes.hpp"

namespace odamot::proposals {
namespace {

using ::testing::HasSubstr;

// A noisy grey background with three flat rectangles of different contrast.
cv::Mat rectanglesImage(std::vector<Box>& truth) {
  cv::Mat image(240, 320, CV_8UC3);
  Rng rng(7);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const auto v = static_cast<uint8_t>(110 + rng.below(11));
      image.at<cv::Vec3b>(y, x) = {v, v, v};
    }
  }
  truth = {{30, 40, 60, 90}, {150, 60, 120, 50}, {200, 150, 70, 70}};
  const cv::Scalar colours[] = {{230, 230, 230}, {20, 20, 20}, {40, 160, 220}};
  for (size_t i = 0; i < truth.size(); ++i) {
    const Box& b = truth[i];
    cv::rectangle(image, cv::Rect(int(b.x), int(b.y), int(b.w), int(b.h)), colours[i], cv::FILLED);
  }
  return image;
}

double bestIou(const Box& truth, const std::vector<Proposal>& proposals) {
  double best = 0;
  for (const auto& p : proposals) best = std::max(best, iou(truth, p.box));
  return best;
}

TEST(EdgeBoxes, FindsRectanglesOnASyntheticImage) {
  std::vector<Box> truth;
  const cv::Mat image = rectanglesImage(truth);
  EdgeBoxesParams params;
  params.count = 200;
  const EdgeBoxesProposals generator(params);
  const auto proposals = generator.propose({image});
  ASSERT_FALSE(proposals.empty());
  EXPECT_LE(proposals.size(), 200u);
  for (const Box& b : truth) EXPECT_GT(bestIou(b, proposals), 0.7) << b.x << "," << b.y;
  for (size_t i = 1; i < proposals.size(); ++i) EXPECT_GE(proposals[i - 1].objectness, proposals[i].objectness);
}

TEST(EdgeBoxes, IsDeterministicAndHonoursImageScale) {
  std::vector<Box> truth;
  const cv::Mat image = rectanglesImage(truth);
  EdgeBoxesParams params;
  params.count = 100;
  const EdgeBoxesProposals full(params);
  const auto a = full.propose({image});
  const auto b = full.propose({image});
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].box, b[i].box);

  params.image_scale = 0.5;
  const auto half = EdgeBoxesProposals(params).propose({image});
  ASSERT_FALSE(half.empty());
  // Boxes come back in full-image pixels.
  EXPECT_GT(bestIou(truth[0], half), 0.6);
}

TEST(GradientEdges, ThinEdgesWithNormalOrientation) {
  cv::Mat image(60, 80, CV_8UC1, cv::Scalar(40));
  image(cv::Rect(40, 0, 40, 30)).setTo(200);  // a vertical step at x = 40 in the top half
  image(cv::Rect(0, 45, 80, 15)).setTo(200);  // a horizontal step at y = 45
  const EdgeMap edges = computeGradientEdges(image, GradientEdgeParams{});
  ASSERT_EQ(edges.magnitude.size(), image.size());
  // One pixel wide across the vertical step, away from the corners.
  int on = 0;
  for (int x = 30; x < 50; ++x) on += edges.magnitude.at<float>(12, x) > 0;
  EXPECT_EQ(on, 1);
  int x_edge = 0;
  for (int x = 30; x < 50; ++x) x_edge = edges.magnitude.at<float>(12, x) > 0 ? x : x_edge;
  EXPECT_NEAR(x_edge, 39.5, 1.0);
  // The normal of a vertical edge points along x (0), of a horizontal one along y (pi/2).
  const float vertical = edges.orientation.at<float>(12, x_edge);
  EXPECT_TRUE(vertical < 0.1 || vertical > CV_PI - 0.1) << vertical;
  int y_edge = 0;
  for (int y = 35; y < 55; ++y) y_edge = edges.magnitude.at<float>(y, 20) > 0 ? y : y_edge;
  EXPECT_NEAR(y_edge, 44.5, 1.0);
  EXPECT_NEAR(edges.orientation.at<float>(y_edge, 20), CV_PI / 2, 0.1);
  // Flat regions have no edges.
  EXPECT_EQ(cv::countNonZero(edges.magnitude(cv::Rect(0, 0, 30, 25))), 0);
}

TEST(GradientEdges, DropsShortAndWeakChains) {
  cv::Mat image(60, 60, CV_8UC1, cv::Scalar(100));
  image(cv::Rect(10, 10, 2, 2)).setTo(180);   // a speck: too short a chain
  image(cv::Rect(30, 5, 25, 50)).setTo(106);  // faint contrast: below high_threshold
  GradientEdgeParams params;
  params.min_pixels = 12;
  const EdgeMap edges = computeGradientEdges(image, params);
  EXPECT_EQ(cv::countNonZero(edges.magnitude), 0);
}

TEST(EdgeBoxes, MissingStructuredEdgeModelIsAClearError) {
  EdgeBoxesParams params;
  params.sed_model = "/nonexistent/sed/model.yml.gz";
  try {
    EdgeBoxesProposals generator(params);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/sed/model.yml.gz"));
    EXPECT_THAT(e.what(), HasSubstr("edge_boxes.sed_model"));
  }
}

TEST(EdgeBoxes, CorruptStructuredEdgeModelIsAClearError) {
  const auto path = std::filesystem::temp_directory_path() / "odamot_proposals_corrupt_sed.yml";
  { std::ofstream(path) << "%YAML:1.0\nnot_a_forest: 1\n"; }
  EdgeBoxesParams params;
  params.sed_model = path.string();
  EXPECT_THROW(EdgeBoxesProposals{params}, InputError);
  std::filesystem::remove(path);
}

std::string configError(const std::string& yaml) {
  try {
    EdgeBoxesParams::fromConfig(ConfigSection::loadString(yaml, "p.yaml").section("edge_boxes"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(EdgeBoxes, ConfigReadsKeysAndRejectsBadValues) {
  const auto p = EdgeBoxesParams::fromConfig(
      ConfigSection::loadString("edge_boxes:\n  count: 500\n  alpha: 0.7\n  edges:\n    nms_radius: 2\n")
          .section("edge_boxes"));
  EXPECT_EQ(p.count, 500);
  EXPECT_DOUBLE_EQ(p.alpha, 0.7);
  EXPECT_EQ(p.edges.nms_radius, 2);
  EXPECT_DOUBLE_EQ(p.beta, EdgeBoxesParams{}.beta);
  EXPECT_THAT(configError("edge_boxes:\n  alpha: 1.5\n"), HasSubstr("p.yaml:2: key 'edge_boxes.alpha'"));
  EXPECT_THAT(configError("edge_boxes:\n  count: 0\n"), HasSubstr("out of range"));
  EXPECT_THAT(configError("edge_boxes:\n  colour: red\n"), HasSubstr("unknown key 'edge_boxes.colour'"));
  EXPECT_THAT(configError("edge_boxes:\n  edges:\n    low_threshold: 0.5\n    high_threshold: 0.2\n"),
              HasSubstr("low_threshold <= high_threshold"));
}

TEST(EdgeBoxes, RejectsBadImagesAndParams) {
  const EdgeBoxesProposals generator{EdgeBoxesParams{}};
  EXPECT_THROW(generator.propose({cv::Mat()}), std::invalid_argument);
  EXPECT_THROW(generator.propose({cv::Mat(20, 20, CV_32FC1, cv::Scalar(0))}), std::invalid_argument);
  EdgeBoxesParams bad;
  bad.alpha = 1.0;
  EXPECT_THROW(EdgeBoxesProposals{bad}, ConfigError);
}

}  // namespace
}  // namespace odamot::proposals
