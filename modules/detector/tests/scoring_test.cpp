#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "odamot/detector.hpp"
#include "odamot/features/fhog.hpp"

namespace odamot::detector {
namespace {

using features::DescriptorMatrix;
using features::TemplateGeometry;

LinearModel randomModel(const TemplateGeometry& g, int dim, uint64_t seed) {
  cv::RNG rng(seed);
  LinearModel m;
  m.feature_kind = "fhog";
  m.geometry = g;
  m.weights.resize(dim);
  for (int i = 0; i < dim; ++i) m.weights(i) = rng.uniform(-1.0, 1.0);
  m.bias = rng.uniform(-1.0, 1.0);
  return m;
}

TEST(ModelStack, OneProductEqualsEachModelsDotProducts) {
  const TemplateGeometry g{2, 3};
  const int dim = 2 * 3 * 32;
  ModelStack stack("fhog", g, dim);
  std::vector<LinearModel> models;
  for (uint64_t s = 0; s < 5; ++s) {
    models.push_back(randomModel(g, dim, s + 1));
    EXPECT_EQ(stack.add(models.back()), static_cast<int>(s));
  }
  DescriptorMatrix x(7, dim);
  cv::RNG rng(9);
  for (int i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(rng.uniform(0.0, 0.4));
  const ScoreMatrix scores = stack.score(x);
  ASSERT_EQ(scores.rows(), 7);
  ASSERT_EQ(scores.cols(), 5);
  for (int n = 0; n < 7; ++n) {
    for (int m = 0; m < 5; ++m) EXPECT_NEAR(scores(n, m), models[m].score(x.row(n)), 1e-4);
  }
  LinearModel updated = randomModel(g, dim, 42);
  stack.set(2, updated);
  EXPECT_NEAR(stack.score(x)(3, 2), updated.score(x.row(3)), 1e-4);
}

TEST(ModelStack, RefusesModelsOfAnotherGeometryOrKind) {
  ModelStack stack("fhog", {2, 3}, 192);
  EXPECT_THAT(
      [&] {
        stack.add(randomModel({3, 2}, 192, 1));
      },
      ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("geometry 3x2")));
  LinearModel other = randomModel({2, 3}, 192, 1);
  other.feature_kind = "minifv";
  EXPECT_THROW(stack.add(other), std::invalid_argument);
  EXPECT_THROW(stack.score(DescriptorMatrix(1, 10)), std::invalid_argument);
}

TEST(ScoreWindows, PoolsOncePerGeometryAndKeepsModelOrder) {
  features::FhogParams p;
  p.levels_per_octave = 2;
  const features::FhogExtractor extractor(p);
  cv::Mat image(120, 200, CV_8UC3);
  cv::RNG(4).fill(image, cv::RNG::UNIFORM, 0, 256);
  const features::FeatureMap map = extractor.computeMap(image);
  const std::vector<Box> boxes{{10, 10, 60, 40}, {50, 20, 30, 60}, {0, 0, 200, 120}};
  const LinearModel a = randomModel({2, 3}, 192, 1), b = randomModel({3, 2}, 192, 2), c = randomModel({2, 3}, 192, 3);
  const ScoreMatrix s = scoreWindows(extractor, map, boxes, {&a, &b, &c});
  ASSERT_EQ(s.cols(), 3);
  const DescriptorMatrix wide = extractor.pool(map, boxes, {2, 3});
  const DescriptorMatrix tall = extractor.pool(map, boxes, {3, 2});
  for (int n = 0; n < 3; ++n) {
    EXPECT_NEAR(s(n, 0), a.score(wide.row(n)), 1e-4);
    EXPECT_NEAR(s(n, 1), b.score(tall.row(n)), 1e-4);
    EXPECT_NEAR(s(n, 2), c.score(wide.row(n)), 1e-4);
  }
}

TEST(Calibration, PlattIsMonotoneAndMatchesTheClassBalance) {
  std::vector<double> scores;
  std::vector<bool> labels;
  cv::RNG rng(2);
  for (int i = 0; i < 400; ++i) {
    scores.push_back(rng.gaussian(1.0) + 1.0);
    labels.push_back(true);
    scores.push_back(rng.gaussian(1.0) - 1.0);
    labels.push_back(false);
  }
  const Calibration c = fitPlatt(scores, labels);
  EXPECT_GT(c.a, 0);
  double previous = 0;
  for (double s = -5; s <= 5; s += 0.25) {
    const double p = c.probability(s);
    EXPECT_GT(p, previous) << "at score " << s;
    previous = p;
  }
  // Two unit Gaussians at +-1 with equal priors: the log-odds are exactly 2s,
  // so a ~ 2 and b ~ 0.
  EXPECT_NEAR(c.a, 2.0, 0.35);
  EXPECT_NEAR(c.b, 0.0, 0.25);
  EXPECT_NEAR(c.probability(0), 0.5, 0.06);
  EXPECT_THROW(fitPlatt({1, 2}, {true, true}), std::invalid_argument);
  EXPECT_THROW(fitPlatt({1, 2}, {true}), std::invalid_argument);
}

TEST(Calibration, ProbabilityFallsBackToTheSigmoid) {
  LinearModel m;
  EXPECT_DOUBLE_EQ(m.probability(0), 0.5);
  EXPECT_NEAR(m.probability(800), 1.0, 1e-12);
  EXPECT_NEAR(m.probability(-800), 0.0, 1e-12);
  m.calibration = Calibration{2, -1};
  EXPECT_DOUBLE_EQ(m.probability(0.5), 0.5);
}

TEST(AveragePrecision, HandComputedCase) {
  // Image 0: two objects and a DontCare; image 1: one object.
  std::vector<ImageGroundTruth> truth(2);
  truth[0].objects = {{0, 0, 10, 10}, {20, 0, 10, 10}};
  truth[0].ignored = {{50, 50, 20, 20}};
  truth[1].objects = {{0, 0, 10, 10}};
  const std::vector<ScoredBox> detections{
      {0, {0, 0, 10, 10}, 0.9},    // TP
      {0, {0, 1, 10, 10}, 0.8},    // duplicate: FP
      {0, {55, 55, 5, 5}, 0.7},    // inside DontCare: ignored
      {1, {0, 0, 10, 11}, 0.6},    // TP
      {0, {100, 0, 10, 10}, 0.5},  // FP
  };
  const PrecisionRecall pr = averagePrecision(truth, detections, 0.5);
  EXPECT_EQ(pr.ground_truth, 3);
  EXPECT_EQ(pr.true_positives, 2);
  EXPECT_EQ(pr.false_positives, 2);
  // Points (recall, precision): (1/3, 1), (1/3, 1/2), (2/3, 2/3), (2/3, 1/2).
  // Envelope: 1 up to 1/3, 2/3 up to 2/3: AP = 1/3 + 2/9.
  EXPECT_NEAR(pr.average_precision, 1.0 / 3 + 2.0 / 9, 1e-12);
  EXPECT_NEAR(pr.max_recall, 2.0 / 3, 1e-12);
}

}  // namespace
}  // namespace odamot::detector

namespace odamot::detector {
namespace {

TEST(LogisticRegression, SeparatesTwoGaussiansAndIsDeterministic) {
  const int n = 400, d = 6;
  features::DescriptorMatrix x(n, d);
  std::vector<bool> labels(n);
  cv::RNG rng(5);
  for (int i = 0; i < n; ++i) {
    labels[i] = i % 3 == 0;  // unbalanced classes
    for (int k = 0; k < d; ++k) x(i, k) = static_cast<float>(rng.gaussian(1.0) + (labels[i] && k < 2 ? 2.0 : 0.0));
  }
  LogisticRegressionParams p;
  p.lambda = 0.1;
  const LogisticRegressionResult r = trainLogisticRegression(x, labels, p);
  // Only the first two dimensions carry the class.
  EXPECT_GT(r.weights(0), 1.0);
  EXPECT_GT(r.weights(1), 1.0);
  for (int k = 2; k < d; ++k) EXPECT_LT(std::abs(r.weights(k)), 0.5) << k;
  int correct = 0;
  for (int i = 0; i < n; ++i) {
    const double s = x.row(i).cast<double>().dot(r.weights) + r.bias;
    correct += (s > 0) == labels[i];
  }
  EXPECT_GT(correct, 0.9 * n);
  const LogisticRegressionResult again = trainLogisticRegression(x, labels, p);
  EXPECT_EQ(again.weights, r.weights);
  EXPECT_EQ(again.bias, r.bias);
  EXPECT_THROW(trainLogisticRegression(x, std::vector<bool>(n, true), p), std::invalid_argument);
}

}  // namespace
}  // namespace odamot::detector
