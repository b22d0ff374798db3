// Head-decoded proposals equal the boxes OpenCV's YOLO layers decode.

#include "odamot/proposals/head_proposals.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "odamot/common/error.hpp"
#include "odamot_test/shared_data.hpp"
#include "odamot_test/yolo_model.hpp"

namespace odamot::proposals {
namespace {

const features::CnnExtractor& extractor() {
  static const features::CnnExtractor e(testing::yoloFastestParams());
  return e;
}

struct Reference {
  Box box;
  double objectness;
  double person;
  int component;
};

// OpenCV's own decoding (its region layers), in image pixels, clipped.
std::vector<Reference> openCvBoxes(const cv::Mat& image) {
  std::vector<Reference> refs;
  for (const testing::YoloReferenceRow& y : testing::openCvYoloRows(extractor(), image)) {
    refs.push_back({clip(y.box, image.cols, image.rows), y.objectness, y.person, y.component()});
  }
  return refs;
}

TEST(HeadProposals, EveryBoxIsOpenCvsDecodingOfTheSameCellAndAnchor) {
  const cv::Mat image = testing::vtestFrame(10);
  ASSERT_FALSE(image.empty()) << testing::kVtestVideo;
  const features::FeatureMap map = extractor().computeMap(image);
  HeadProposalParams all;
  all.top_k = 1000000;
  all.nms_iou = 1.0;  // nothing suppressed
  const HeadProposals objectness(all, extractor().pooler().model().heads, -1);
  const std::vector<Proposal> mine = objectness.propose({image, &map, 0});
  const std::vector<Reference> theirs = openCvBoxes(image);
  // 48x36 and 24x18 cells, 3 anchors each.
  ASSERT_EQ(mine.size(), theirs.size());
  ASSERT_EQ(theirs.size(), 3u * (48 * 36 + 24 * 18));
  // Proposals come best first; match each reference with a box of the same
  // component and score.
  int matched = 0;
  for (const Reference& r : theirs) {
    if (r.objectness < 0.05) continue;
    const auto it = std::find_if(mine.begin(), mine.end(), [&](const Proposal& p) {
      return p.component == r.component && std::abs(p.objectness - r.objectness) < 1e-5 && iou(p.box, r.box) > 0.9999;
    });
    if (it == mine.end()) {
      double best = 0;
      const Proposal* near = nullptr;
      for (const Proposal& p : mine) {
        if (p.component == r.component && iou(p.box, r.box) > best) {
          best = iou(p.box, r.box);
          near = &p;
        }
      }
      ADD_FAILURE() << "OpenCV's " << r.box << " (component " << r.component << ", objectness " << r.objectness
                    << ") has no match; nearest " << (near ? near->box : Box{}) << " IoU " << best << " objectness "
                    << (near ? near->objectness : 0);
    }
    ++matched;
  }
  EXPECT_GT(matched, 20);
}

TEST(HeadProposals, TheClassScoreIsYolosAndNmsKeepsTheBestFirst) {
  const cv::Mat image = testing::vtestFrame(10);
  const features::FeatureMap map = extractor().computeMap(image);
  HeadProposalParams p;
  p.top_k = 50;
  p.nms_iou = 0.5;
  const HeadProposals person(p, extractor().pooler().model().heads, 0);
  const std::vector<Proposal> boxes = person.propose({image, &map, 0});
  ASSERT_EQ(boxes.size(), 50u);
  for (size_t i = 1; i < boxes.size(); ++i) EXPECT_GE(boxes[i - 1].objectness, boxes[i].objectness);
  for (size_t i = 0; i < boxes.size(); ++i) {
    for (size_t j = i + 1; j < boxes.size(); ++j) EXPECT_LE(iou(boxes[i].box, boxes[j].box), 0.5);
  }
  // vtest.avi frame 10 has several walkers whose YOLO person score is high.
  const std::vector<Reference> theirs = openCvBoxes(image);
  double best = 0;
  for (const Reference& r : theirs) best = std::max(best, r.person);
  EXPECT_NEAR(boxes.front().objectness, best, 1e-5);
  EXPECT_GT(best, 0.5);
}

// The profile's NMS (top 1000 at IoU 0.7) over `image`'s decoded boxes equals
// greedy NMS that compares each box with every box kept so far.
void expectNmsAsAgainstEveryKeptBox(const cv::Mat& image) {
  const features::FeatureMap map = extractor().computeMap(image);
  HeadProposalParams all;
  all.top_k = 1000000;
  all.nms_iou = 1.0;  // nothing suppressed: every decoded box, best first
  const std::vector<Proposal> decoded =
      HeadProposals(all, extractor().pooler().model().heads, 0).propose({image, &map, 0});
  const HeadProposalParams profile;
  std::vector<Proposal> expected;
  for (const Proposal& p : decoded) {
    if (static_cast<int>(expected.size()) >= profile.top_k) break;
    const bool suppressed = std::any_of(expected.begin(), expected.end(),
                                        [&](const Proposal& k) { return iou(p.box, k.box) > profile.nms_iou; });
    if (!suppressed) expected.push_back(p);
  }
  const std::vector<Proposal> mine =
      HeadProposals(profile, extractor().pooler().model().heads, 0).propose({image, &map, 0});
  ASSERT_EQ(mine.size(), expected.size());
  EXPECT_LT(mine.size(), decoded.size());
  for (size_t i = 0; i < mine.size(); ++i) {
    ASSERT_EQ(mine[i].box, expected[i].box) << i;
    ASSERT_EQ(mine[i].objectness, expected[i].objectness) << i;
    ASSERT_EQ(mine[i].component, expected[i].component) << i;
  }
}

TEST(HeadProposals, NmsDecidesAsAgainstEveryKeptBoxOnVtest) {
  const cv::Mat image = testing::vtestFrame(10);
  ASSERT_FALSE(image.empty()) << testing::kVtestVideo;
  expectNmsAsAgainstEveryKeptBox(image);
}

TEST(HeadProposals, NmsDecidesAsAgainstEveryKeptBoxOnKitti) {
  ODAMOT_REQUIRE_SHARED("data/kitti_tracking/training/image_02/0017");
  for (const char* frame : {"000000.jpg", "000100.jpg"}) {
    const cv::Mat image =
        cv::imread((testing::sharedDir() / "data/kitti_tracking/training/image_02/0017" / frame).string());
    ASSERT_FALSE(image.empty()) << frame;
    expectNmsAsAgainstEveryKeptBox(image);
  }
}

TEST(HeadProposals, RefusesAMapOfAnotherKind) {
  const HeadProposals person({}, extractor().pooler().model().heads, 0);
  features::FeatureMap fhog;
  fhog.kind = "fhog";
  EXPECT_THROW(person.propose({cv::Mat(), &fhog, 0}), std::invalid_argument);
  EXPECT_THROW(person.propose({cv::Mat(), nullptr, 0}), std::invalid_argument);
  EXPECT_THROW(HeadProposals({}, extractor().pooler().model().heads, 80), std::invalid_argument);
}

}  // namespace
}  // namespace odamot::proposals
