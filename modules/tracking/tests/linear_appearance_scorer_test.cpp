#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "odamot/detector/scoring.hpp"
#include "odamot/features/fhog.hpp"
#include "odamot/proposals/head_proposals.hpp"
#include "odamot/tracking/linear_appearance_scorer.hpp"
#include "odamot_test/yolo_model.hpp"

namespace odamot::tracking {
namespace {

// A textured frame with a bright object at `object`.
cv::Mat frameWithObject(const Box& object) {
  cv::Mat img(160, 320, CV_8UC3);
  cv::randu(img, cv::Scalar::all(0), cv::Scalar::all(60));
  cv::rectangle(img,
                cv::Rect(static_cast<int>(object.x), static_cast<int>(object.y), static_cast<int>(object.w),
                         static_cast<int>(object.h)),
                cv::Scalar(220, 200, 180), cv::FILLED);
  cv::circle(img, cv::Point(static_cast<int>(object.cx()), static_cast<int>(object.cy())), 8, cv::Scalar(10, 10, 10),
             cv::FILLED);
  return img;
}

detector::LinearModel templateOf(const features::FhogExtractor& fhog, const features::FeatureMap& map, const Box& box,
                                 features::TemplateGeometry g, double bias) {
  const features::DescriptorMatrix d = fhog.pool(map, {box}, g);
  detector::LinearModel m;
  m.feature_kind = "fhog";
  m.geometry = g;
  m.weights = d.row(0).transpose().cast<double>();
  m.weights -= Eigen::VectorXd::Constant(m.weights.size(), m.weights.mean());
  m.bias = bias;
  return m;
}

TEST(LinearAppearanceScorer, MatchesDirectScoringAndPrefersTheObject) {
  const Box object{100, 40, 48, 64};
  const features::FhogExtractor fhog;
  const features::FeatureMap map = fhog.computeMap(frameWithObject(object));
  AppearanceModels models;
  models.category.push_back(templateOf(fhog, map, object, {8, 6}, -1.0));
  models.category.push_back(templateOf(fhog, map, object, {6, 6}, -2.0));
  models.targets[7] = templateOf(fhog, map, object, {6, 6}, 0.5);
  const LinearAppearanceScorer scorer(fhog, map, models);

  const std::vector<Box> boxes{object, {220, 60, 48, 64}, {10, 90, 48, 64}};
  const auto category = scorer.scoreCategory(boxes, {});
  ASSERT_EQ(category.size(), 3u);
  EXPECT_GT(category[0].probability, category[1].probability);
  EXPECT_GT(category[0].probability, category[2].probability);

  const auto targets = scorer.scoreTargets({{7, 1, boxes}});
  ASSERT_EQ(targets.size(), 1u);
  const auto direct = detector::scoreWindows(fhog, map, boxes, {&models.category[1], &models.targets[7]});
  for (int b = 0; b < 3; ++b) {
    EXPECT_DOUBLE_EQ(targets[0].category[b], models.category[1].probability(direct(b, 0)));
    EXPECT_DOUBLE_EQ(targets[0].target[b], models.targets[7].probability(direct(b, 1)));
  }
  // The best component for the object is reported with its probability (a
  // one-row product may round differently from a batched one: float GEMM).
  const int c = category[0].component;
  const auto alone = detector::scoreWindows(fhog, map, {object}, {&models.category[c]});
  EXPECT_NEAR(category[0].probability, models.category[c].probability(alone(0, 0)), 1e-6);
}

TEST(LinearAppearanceScorer, ABoxGivenItsComponentIsScoredByItAlone) {
  const Box object{100, 40, 48, 64};
  const features::FhogExtractor fhog;
  const features::FeatureMap map = fhog.computeMap(frameWithObject(object));
  AppearanceModels models;
  models.category.push_back(templateOf(fhog, map, object, {8, 6}, 5.0));
  models.category.push_back(templateOf(fhog, map, object, {6, 6}, -2.0));
  const LinearAppearanceScorer scorer(fhog, map, models);
  const std::vector<Box> boxes{object, object};
  const auto best = scorer.scoreCategory(boxes, {});
  const auto own = scorer.scoreCategory(boxes, {1, -1});
  EXPECT_EQ(best[0].component, 0);
  EXPECT_EQ(own[0].component, 1);
  EXPECT_LT(own[0].probability, best[0].probability);
  EXPECT_EQ(own[1].component, best[1].component);
  EXPECT_EQ(own[1].probability, best[1].probability);
  EXPECT_THROW(scorer.scoreCategory(boxes, {2, 0}), std::invalid_argument);
  EXPECT_THROW(scorer.scoreCategory(boxes, {0}), std::invalid_argument);
}

TEST(LinearAppearanceScorer, RejectsUnknownTargetsAndComponents) {
  const features::FhogExtractor fhog;
  const features::FeatureMap map = fhog.computeMap(frameWithObject({10, 10, 40, 40}));
  AppearanceModels models;
  models.category.push_back(templateOf(fhog, map, {10, 10, 40, 40}, {5, 5}, 0));
  const LinearAppearanceScorer scorer(fhog, map, models);
  EXPECT_THROW(scorer.scoreTargets({{3, 0, {{10, 10, 40, 40}}}}), std::invalid_argument);
  EXPECT_THROW(scorer.scoreTargets({{3, 2, {{10, 10, 40, 40}}}}), std::invalid_argument);
}

// The box decoded at a box's centre cell is the head proposal of that cell
// and anchor (HeadProposals decodes every cell), for every component; a
// scorer without heads, and a point off the map, decode none.
TEST(LinearAppearanceScorer, DecodesAtABoxsCentreTheHeadProposalOfThatCellAndAnchor) {
  const cv::Mat image = testing::vtestFrame(10);
  ASSERT_FALSE(image.empty()) << testing::kVtestVideo;
  const features::CnnExtractor cnn(testing::yoloFastestParams());
  const features::FeatureMap map = cnn.computeMap(image);
  const std::vector<features::YoloHead>& heads = cnn.pooler().model().heads;
  proposals::HeadProposalParams all;
  all.top_k = 1000000;
  all.nms_iou = 1.0;  // nothing suppressed
  const std::vector<proposals::Proposal> decoded = proposals::HeadProposals(all, heads, 0).propose({image, &map, 0});
  AppearanceModels models;
  models.category.resize(6);  // the heads' six anchors; decoding scores nothing
  const LinearAppearanceScorer scorer(cnn.pooler(), map, models, &heads);
  const Box inside{0, 0, static_cast<double>(image.cols), static_cast<double>(image.rows)};
  int compared = 0;
  for (const proposals::Proposal& p : decoded) {
    if (intersectionOverOwnArea(p.box, inside) < 1 || p.box.x <= 0 || p.box.y <= 0 || p.box.x2() >= image.cols ||
        p.box.y2() >= image.rows) {
      continue;  // clipped by the proposals
    }
    const Box again = scorer.decodedBoxes({p.box}, p.component).at(0);
    ASSERT_TRUE(again.isValid()) << p.box;
    EXPECT_NEAR(again.x, p.box.x, 1e-3) << p.component;
    EXPECT_NEAR(again.y, p.box.y, 1e-3) << p.component;
    EXPECT_NEAR(again.w, p.box.w, 1e-3) << p.component;
    EXPECT_NEAR(again.h, p.box.h, 1e-3) << p.component;
    ++compared;
  }
  EXPECT_GT(compared, 1000);
  EXPECT_FALSE(scorer.decodedBoxes({{-100, -100, 20, 20}}, 0).at(0).isValid());
  EXPECT_THROW(scorer.decodedBoxes({inside}, 6), std::invalid_argument);
  const LinearAppearanceScorer without(cnn.pooler(), map, models);
  EXPECT_FALSE(without.decodedBoxes({decoded.front().box}, decoded.front().component).at(0).isValid());
}

}  // namespace
}  // namespace odamot::tracking
