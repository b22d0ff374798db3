#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "odamot/common/error.hpp"
#include "odamot/proposals/bing.hpp"

namespace odamot::proposals {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

#define REQUIRE_BING_MODELS()                                                                                       \
  do {                                                                                                              \
    if (!fs::is_directory(BingParams{}.model_dir)) {                                                                \
      GTEST_SKIP() << "BING models not installed at " << BingParams{}.model_dir << " (apt-get install opencv-doc)"; \
    }                                                                                                               \
  } while (0)

TEST(Bing, ReturnsRankedBoxesInsideTheImage) {
  REQUIRE_BING_MODELS();
  cv::Mat image(240, 320, CV_8UC3, cv::Scalar(90, 100, 110));
  cv::rectangle(image, cv::Rect(40, 50, 80, 120), cv::Scalar(230, 220, 210), cv::FILLED);
  cv::circle(image, cv::Point(230, 120), 45, cv::Scalar(20, 60, 200), cv::FILLED);
  BingParams params;
  params.count = 300;
  const BingProposals generator(params);
  const auto proposals = generator.propose({image});
  ASSERT_FALSE(proposals.empty());
  EXPECT_LE(proposals.size(), 300u);
  for (size_t i = 0; i < proposals.size(); ++i) {
    const Box& b = proposals[i].box;
    EXPECT_TRUE(b.isValid());
    EXPECT_GE(b.x, 0);
    EXPECT_GE(b.y, 0);
    EXPECT_LE(b.x2(), image.cols);
    EXPECT_LE(b.y2(), image.rows);
    if (i > 0) {
      EXPECT_GE(proposals[i - 1].objectness, proposals[i].objectness);
    }
  }
  const auto again = generator.propose({image});
  ASSERT_EQ(again.size(), proposals.size());
  EXPECT_EQ(again.front().box, proposals.front().box);
  EXPECT_THROW(generator.propose({cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))}), std::invalid_argument);
}

TEST(Bing, MissingModelFolderIsAClearError) {
  BingParams params;
  params.model_dir = "/nonexistent/bing/models";
  try {
    BingProposals generator(params);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/bing/models"));
    EXPECT_THAT(e.what(), HasSubstr("bing.model_dir"));
  }
}

TEST(Bing, MissingModelFileIsNamed) {
  REQUIRE_BING_MODELS();
  const fs::path dir = fs::temp_directory_path() / "odamot_proposals_bing_partial";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& entry : fs::directory_iterator(BingParams{}.model_dir)) {
    if (entry.path().filename().string().find("HSV.wS2") == std::string::npos) {
      fs::copy_file(entry.path(), dir / entry.path().filename());
    }
  }
  BingParams params;
  params.model_dir = dir.string();
  try {
    BingProposals generator(params);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("ObjNessB2W8HSV.wS2.yml.gz"));
  }
  fs::remove_all(dir);
}

TEST(Bing, ConfigResolvesRelativeFolderAndChecksCount) {
  const auto p = BingParams::fromConfig(
      ConfigSection::loadString("bing:\n  model_dir: models/bing\n  count: 50\n", "/etc/odamot/p.yaml")
          .section("bing"));
  EXPECT_EQ(p.model_dir, "/etc/odamot/models/bing");
  EXPECT_EQ(p.count, 50);
  EXPECT_THROW(BingParams::fromConfig(ConfigSection::loadString("bing:\n  count: 0\n").section("bing")), ConfigError);
}

}  // namespace
}  // namespace odamot::proposals
