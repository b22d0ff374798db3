// The imported Yolo-Fastest heads, scored on the int16-decoded cnn map as the
// tracker scores windows, reproduce OpenCV's own YOLO output for its boxes.

#include "odamot/detector/head_import.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/common/error.hpp"
#include "odamot/detector/scoring.hpp"
#include "odamot/features/quantization.hpp"
#include "odamot_test/yolo_model.hpp"

namespace odamot::detector {
namespace {

using ::testing::HasSubstr;

const features::CnnExtractor& extractor() {
  static const features::CnnExtractor e(testing::yoloFastestParams());
  return e;
}

TEST(HeadImport, OneComponentPerLevelAndAnchorWithTheHeadAtTheMiddleSample) {
  HeadImportParams p;
  p.rows = 3;
  p.cols = 3;
  const CategoryModel m = importYoloHeads(extractor().pooler().model(), extractor().paramsHash(), "pedestrian", p);
  ASSERT_EQ(m.components.size(), 6u);
  m.validate(extractor());
  EXPECT_EQ(m.feature_kind, "cnn");
  for (size_t c = 0; c < 6; ++c) {
    const LinearModel& k = m.components[c];
    const int level = c < 3 ? 0 : 1, channels = level == 0 ? 120 : 96;
    EXPECT_EQ(k.geometry, (features::TemplateGeometry{3, 3, level}));
    ASSERT_EQ(k.weights.size(), 9 * channels);
    EXPECT_EQ(k.weights.head(4 * channels).norm(), 0.0);
    EXPECT_GT(k.weights.segment(4 * channels, channels).norm(), 0.0);
    EXPECT_EQ(k.weights.tail(4 * channels).norm(), 0.0);
  }
}

TEST(HeadImport, ScoresOfTheDecodedMapReproduceOpenCvsYoloOutput) {
  const cv::Mat image = testing::vtestFrame(10);
  ASSERT_FALSE(image.empty()) << testing::kVtestVideo;
  const features::FeatureMap decoded = features::dequantize(features::quantize(extractor().computeMap(image)));
  HeadImportParams objectness, person;
  objectness.score = {1, 0, 0};
  person.score = {0, 1, 0};
  const auto& model = extractor().pooler().model();
  const CategoryModel obj = importYoloHeads(model, extractor().paramsHash(), "pedestrian", objectness);
  const CategoryModel cls = importYoloHeads(model, extractor().paramsHash(), "pedestrian", person);

  int compared = 0, people = 0;
  double worst_objectness = 0, worst_person = 0;
  for (const testing::YoloReferenceRow& y : testing::openCvYoloRows(extractor(), image)) {
    if (y.objectness < 0.05) continue;
    // The box centre lies in the cell that scored it, so pooling the box's
    // centre cell on the box's level reads that cell.
    const float cell = decoded.levels[y.level].cell_size;
    ASSERT_EQ(static_cast<int>(y.box.cx() / cell), y.col);
    ASSERT_EQ(static_cast<int>(y.box.cy() / cell), y.row);
    const int c = y.component();
    const ScoreMatrix s = scoreWindows(extractor(), decoded, {y.box}, {&obj.components[c], &cls.components[c]});
    const double p_obj = sigmoid(s(0, 0)), p_person = p_obj * sigmoid(s(0, 1));
    worst_objectness = std::max(worst_objectness, std::abs(p_obj - y.objectness));
    if (y.person > 0) {
      worst_person = std::max(worst_person, std::abs(p_person - y.person));
      ++people;
    }
    ++compared;
  }
  EXPECT_GT(compared, 20);
  EXPECT_GT(people, 5);
  // What is left is the int16 quantisation of the map (largest error 1.5e-4
  // of a value of 5): a few 1e-4 of probability.
  EXPECT_LT(worst_objectness, 2e-3);
  EXPECT_LT(worst_person, 2e-3);
  RecordProperty("max_objectness_difference", std::to_string(worst_objectness));
  RecordProperty("max_person_difference", std::to_string(worst_person));
}

TEST(HeadImport, TheFittedScoreMatchesYolosOwnOnTheFramesItWasFittedOn) {
  const auto& model = extractor().pooler().model();
  HeadScoreFit fit(model, "person");
  std::vector<features::FeatureMap> maps;
  for (const int f : {0, 40, 80}) {
    maps.push_back(extractor().computeMap(testing::vtestFrame(f)));
    fit.add(maps.back());
  }
  EXPECT_EQ(fit.samples(), 3u * 3 * (48 * 36 + 24 * 18));
  const std::array<double, 3> score = fit.fit();
  // The mean cross-entropy to YOLO's score is lower than with the plain sum of logits.
  auto crossEntropy = [&](const std::array<double, 3>& k) {
    double total = 0;
    int n = 0;
    for (const features::FeatureMap& map : maps) {
      for (size_t l = 0; l < 2; ++l) {
        const features::YoloHead& h = model.heads[l];
        const features::FeatureLevel& level = map.levels[l];
        for (int cell = 0; cell < level.rows * level.cols; ++cell) {
          const Eigen::Map<const Eigen::VectorXf> x(&level.data[cell * level.channels], level.channels);
          const Eigen::VectorXf out = h.weights * x + h.bias;
          for (int a = 0; a < 3; ++a) {
            const double o = out(h.row(a, 4)), c = out(h.row(a, 5));
            const double target = sigmoid(o) * sigmoid(c), p = sigmoid(k[0] * o + k[1] * c + k[2]);
            total -= target * std::log(p) + (1 - target) * std::log1p(-p);
            ++n;
          }
        }
      }
    }
    return total / n;
  };
  EXPECT_LT(crossEntropy(score), crossEntropy({1, 1, 0}));
  EXPECT_GT(score[0], 0);
  EXPECT_GT(score[1], 0);
  RecordProperty("fitted_score",
                 std::to_string(score[0]) + " " + std::to_string(score[1]) + " " + std::to_string(score[2]));
}

TEST(HeadImport, AnUnknownClassOrABadScoreIsAnError) {
  const auto& model = extractor().pooler().model();
  HeadImportParams p;
  p.coco_class = "pedestrian";
  EXPECT_THAT([&] { importYoloHeads(model, 0, "pedestrian", p); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("coco.names")));
  p = {};
  p.score = {1, 1};
  EXPECT_THROW(importYoloHeads(model, 0, "pedestrian", p), std::invalid_argument);
  p = {};
  p.rows = 2;
  EXPECT_THROW(importYoloHeads(model, 0, "pedestrian", p), std::invalid_argument);
  EXPECT_THROW(HeadImportParams::fromConfig(ConfigSection::loadString("score: [1, 2]\n")), ConfigError);
  EXPECT_THROW(HeadImportParams::fromConfig(ConfigSection::loadString("rows: 4\n")), ConfigError);
}

}  // namespace
}  // namespace odamot::detector
