// The imported DPM root filters score real objects above background on real
// frames (skips without ../shared or opencv-doc).

#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "odamot/detector.hpp"
#include "odamot/features/fhog.hpp"
#include "odamot/io/kitti_labels.hpp"
#include "odamot/io/mot_format.hpp"
#include "odamot_test/shared_data.hpp"

namespace odamot::detector {
namespace {

const std::string kPersonModel = "/usr/share/doc/opencv-doc/examples/dpm/data/inriaperson.xml";

// Best score over components and small shifts around each box (root filters
// are placed on the cell grid, so the exact box is rarely a grid placement).
double bestScoreNear(const features::FhogExtractor& extractor, const features::FeatureMap& map,
                     const CategoryModel& model, const Box& box) {
  std::vector<Box> around;
  for (const double s : {0.9, 1.0, 1.1}) {
    for (const double dx : {-0.1, 0.0, 0.1}) {
      for (const double dy : {-0.1, 0.0, 0.1}) {
        around.push_back(
            {box.cx() - s * box.w / 2 + dx * box.w, box.cy() - s * box.h / 2 + dy * box.h, s * box.w, s * box.h});
      }
    }
  }
  std::vector<const LinearModel*> models;
  for (const LinearModel& c : model.components) models.push_back(&c);
  return scoreWindows(extractor, map, around, models).maxCoeff();
}

// The share of background windows (same sizes, shifted away from every
// object) that the objects outscore on average.
double objectRankAmongBackground(const features::FhogExtractor& extractor, const features::FeatureMap& map,
                                 const CategoryModel& model, const std::vector<Box>& objects) {
  std::vector<double> object_scores, background;
  for (const Box& o : objects) object_scores.push_back(bestScoreNear(extractor, map, model, o));
  for (const Box& o : objects) {
    for (double x = 0; x + o.w <= map.image_width; x += o.w / 2) {
      const Box b{x, o.y, o.w, o.h};
      if (std::all_of(objects.begin(), objects.end(), [&](const Box& g) { return iou(g, b) < 0.1; })) {
        background.push_back(bestScoreNear(extractor, map, model, b));
      }
    }
  }
  EXPECT_GE(background.size(), 10u);
  double wins = 0;
  for (const double s : object_scores) {
    wins += static_cast<double>(std::count_if(background.begin(), background.end(), [&](double b) { return b < s; })) /
            background.size();
  }
  return wins / object_scores.size();
}

TEST(DpmOnRealImages, PersonRootFiltersPreferTudCampusPedestrians) {
  ODAMOT_REQUIRE_SHARED("data/mot15/TUD-Campus/img1/000001.jpg");
  if (!std::filesystem::exists(kPersonModel)) GTEST_SKIP() << kPersonModel << " not installed";
  const auto dir = odamot::testing::sharedDir() / "data/mot15/TUD-Campus";
  const CategoryModel person = importDpmModel(kPersonModel, "pedestrian").model;
  const features::FhogExtractor extractor;
  const features::FeatureMap map = extractor.computeMap(cv::imread((dir / "img1/000001.jpg").string()));
  std::vector<Box> people;
  for (const io::MotObject& o : io::readMotFile((dir / "gt/gt.txt").string())) {
    if (o.frame == 1 && o.box.h >= 100) people.push_back({o.box.x - 1, o.box.y - 1, o.box.w, o.box.h});
  }
  ASSERT_GE(people.size(), 3u);
  EXPECT_GT(objectRankAmongBackground(extractor, map, person, people), 0.8);
}

TEST(DpmOnRealImages, CarRootFiltersPreferKittiCars) {
  ODAMOT_REQUIRE_SHARED("data/kitti_car_frames/0001/000010.png");
  ODAMOT_REQUIRE_SHARED("models/dpm-voc2007/car.xml");
  const auto shared = odamot::testing::sharedDir();
  const CategoryModel car = importDpmModel((shared / "models/dpm-voc2007/car.xml").string(), "car").model;
  const features::FhogExtractor extractor;
  const features::FeatureMap map =
      extractor.computeMap(cv::imread((shared / "data/kitti_car_frames/0001/000010.png").string()));
  std::vector<Box> cars;
  for (const io::KittiObject& o :
       io::readKittiFile((shared / "data/kitti_tracking/training/label_02/0001.txt").string())) {
    if (o.frame == 10 && o.type == "Car" && o.occluded <= 1 && o.truncated == 0 && o.box.h >= 25) cars.push_back(o.box);
  }
  ASSERT_GE(cars.size(), 2u);
  EXPECT_GT(objectRankAmongBackground(extractor, map, car, cars), 0.8);
}

}  // namespace
}  // namespace odamot::detector
