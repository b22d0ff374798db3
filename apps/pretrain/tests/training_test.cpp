#include <algorithm>
#include <cmath>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "datasets.hpp"
#include "odamot_test/shared_data.hpp"
#include "training.hpp"

namespace odamot::pretrain {
namespace {

using ::testing::HasSubstr;

TEST(WindowGrid, MinifvWindowsKeepTheAspectAndStrideOneEighthOfTheHeight) {
  const std::vector<Box> boxes = windowGrid(100, 40, minifvWindows(2.5));
  ASSERT_FALSE(boxes.empty());
  // Smallest scale: 20 px high, 50 wide, stride 2.5 px; x in [0, 50] (21
  // positions) and y in [0, 20] (9), the last ones within half a stride.
  EXPECT_EQ(boxes.front().x, 0);
  EXPECT_EQ(boxes.front().y, 0);
  EXPECT_DOUBLE_EQ(boxes.front().w, 50);
  EXPECT_DOUBLE_EQ(boxes.front().h, 20);
  const auto first_scale = std::count_if(boxes.begin(), boxes.end(), [](const Box& b) { return b.h == 20; });
  EXPECT_EQ(first_scale, 21 * 9);
  double largest = 0;
  for (const Box& b : boxes) {
    EXPECT_NEAR(b.w / b.h, 2.5, 1e-12);
    EXPECT_LE(b.x + b.w, 100 + b.h / 8);
    EXPECT_LE(b.y + b.h, 40 + b.h / 8);
    largest = std::max(largest, b.h);
  }
  // The whole crop is (nearly) one of the windows.
  EXPECT_GT(largest, 40 * std::pow(2.0, -1.0 / 5));
  EXPECT_THROW(minifvWindows(0), std::invalid_argument);
}

TEST(WindowAspect, ReadsTheSourceTextAndNeedsItOrAnOverride) {
  detector::CategoryModel model;
  model.category = "car";
  model.feature_kind = "minifv";
  model.source = "odamot-pretrain logistic regression, " + windowAspectText(2.5);
  EXPECT_DOUBLE_EQ(windowAspect(model), 2.5);
  EXPECT_DOUBLE_EQ(windowAspect(model, 1.5), 1.5);
  model.source = "some other provenance";
  try {
    windowAspect(model);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("--window-aspect"));
    EXPECT_THAT(e.what(), HasSubstr("'car'"));
  }
}

// A minifv detector trained on a few UIUC crops ranks held-out car crops
// above held-out background crops, and its model file refuses an extractor
// with other parameters.
TEST(MinifvTraining, RanksHeldOutCarsAboveBackground) {
  ODAMOT_REQUIRE_SHARED("data/uiuc_cars/TrainImages");
  const std::string uiuc = (testing::sharedDir() / "data/uiuc_cars").string();
  const std::vector<std::string> cars = uiucTrainImages(uiuc, true), background = uiucTrainImages(uiuc, false);
  ASSERT_GE(cars.size(), 500u);
  ASSERT_GE(background.size(), 450u);

  // The PCA + Gaussian from the training crops' dense descriptors.
  const features::DenseDescriptorParams descriptor;
  constexpr int kStep = 4, kTrain = 40, kHeldOut = 30;
  features::DescriptorRows samples(0, descriptor.dimension());
  for (int i = 0; i < 10; ++i) {
    for (const std::string& path : {cars[static_cast<size_t>(i)], background[static_cast<size_t>(i)]}) {
      const features::DenseDescriptors d = features::computeDenseDescriptors(readImage(path), kStep, descriptor);
      samples.conservativeResize(samples.rows() + d.values.rows(), Eigen::NoChange);
      samples.bottomRows(d.values.rows()) = d.values;
    }
  }
  const features::MiniFvExtractor extractor(features::MiniFvModel::fit(samples, descriptor, 32), kStep);

  std::vector<TrainingImage> images;
  for (int i = 0; i < kTrain; ++i) {
    for (const bool flip : {false, true})
      images.push_back({cars[static_cast<size_t>(i)], flip, {Box{0, 0, 100, 40}}, {}});
    images.push_back({background[static_cast<size_t>(i)], false, {}, {}});
  }
  TrainingParams params;
  params.windows = minifvWindows(2.5);
  params.rounds = 1;
  const detector::LinearModel model = trainLinearModel(extractor, images, params);
  ASSERT_EQ(model.weights.size(), extractor.dimension());
  EXPECT_EQ(model.geometry, features::TemplateGeometry{});

  // Whole-crop scores of crops the model never saw.
  const auto scores = [&](const std::vector<std::string>& paths) {
    std::vector<double> out;
    for (size_t i = paths.size() - kHeldOut; i < paths.size(); ++i) {
      const features::FeatureMap map = extractor.computeMap(readImage(paths[i]));
      out.push_back(detector::scoreWindows(extractor, map, {Box{0, 0, 100, 40}}, {&model})(0, 0));
    }
    return out;
  };
  const std::vector<double> car_scores = scores(cars), background_scores = scores(background);
  int ordered = 0;
  for (const double c : car_scores) {
    for (const double b : background_scores) ordered += c > b;
  }
  const double auc = static_cast<double>(ordered) / (kHeldOut * kHeldOut);
  EXPECT_GT(auc, 0.9) << "share of held-out (car, background) pairs ranked right";

  detector::CategoryModel category;
  category.category = "car";
  category.feature_kind = "minifv";
  category.feature_params_hash = extractor.paramsHash();
  category.components.push_back(model);
  EXPECT_NO_THROW(category.validate(extractor));
  const features::MiniFvExtractor other_step(extractor.model(), kStep * 2);
  EXPECT_THROW(category.validate(other_step), std::invalid_argument);

  // Detection on a full crop scores the candidate windows and keeps the
  // NMS survivors of the requested shape.
  const features::FeatureMap map = extractor.computeMap(readImage(cars.back()));
  const std::vector<detector::Detection> detections = detect(extractor, map, category, params.windows, 0);
  ASSERT_FALSE(detections.empty());
  for (size_t i = 1; i < detections.size(); ++i) EXPECT_GE(detections[i - 1].log_odds, detections[i].log_odds);
}

}  // namespace
}  // namespace odamot::pretrain
