#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "odamot/io/mot_format.hpp"
#include "odamot/proposals/bing.hpp"
#include "odamot/proposals/edge_boxes.hpp"
#include "odamot_test/shared_data.hpp"

namespace odamot::proposals {
namespace {

// The pedestrians of TUD-Campus frame 1 and the share of them that `proposals` cover at IoU 0.5.
double tudRecall(const std::vector<Proposal>& proposals) {
  const auto rows = io::readMotFile((testing::sharedDir() / "data/mot15/TUD-Campus/gt/gt.txt").string());
  int truth = 0, found = 0;
  for (const auto& r : rows) {
    if (r.frame != 1 || r.confidence == 0) continue;
    const Box b{r.box.x - 1, r.box.y - 1, r.box.w, r.box.h};
    ++truth;
    for (const auto& p : proposals) {
      if (iou(b, p.box) >= 0.5) {
        ++found;
        break;
      }
    }
  }
  EXPECT_GT(truth, 3);
  return truth ? static_cast<double>(found) / truth : 0;
}

cv::Mat tudFrame() {
  return cv::imread((testing::sharedDir() / "data/mot15/TUD-Campus/img1/000001.jpg").string(), cv::IMREAD_COLOR);
}

// docs/results.md measures recall over whole sequences; this guards one real
// frame against regressions such as a wrong orientation convention.
TEST(RealFrames, EdgeBoxesCoverTudCampusPedestrians) {
  ODAMOT_REQUIRE_SHARED("data/mot15/TUD-Campus");
  const cv::Mat image = tudFrame();
  ASSERT_FALSE(image.empty());
  EdgeBoxesParams params;
  params.count = 2000;
  EXPECT_GE(tudRecall(EdgeBoxesProposals(params).propose({image})), 0.8);
}

TEST(RealFrames, BingCoversTudCampusPedestrians) {
  ODAMOT_REQUIRE_SHARED("data/mot15/TUD-Campus");
  if (!std::filesystem::is_directory(BingParams{}.model_dir)) GTEST_SKIP() << "BING models not installed";
  EXPECT_GE(tudRecall(BingProposals(BingParams{}).propose({tudFrame()})), 0.8);
}

}  // namespace
}  // namespace odamot::proposals
