#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/common/error.hpp"
#include "odamot/common/fingerprint.hpp"
#include "odamot/detector.hpp"
#include "odamot/features/fhog.hpp"
#include "odamot_test/files.hpp"
#include "odamot_test/shared_data.hpp"

namespace odamot::detector {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const std::string kPersonModel = "/usr/share/doc/opencv-doc/examples/dpm/data/inriaperson.xml";

std::string carModelPath() { return (odamot::testing::sharedDir() / "models/dpm-voc2007/car.xml").string(); }

using odamot::testing::readText;
using odamot::testing::tempFile;
using odamot::testing::writeText;

template <class F>
std::string inputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

TEST(DpmImport, InriaPersonHasTwoRootFilters) {
  if (!std::filesystem::exists(kPersonModel))
    GTEST_SKIP() << kPersonModel << " not installed (apt-get install opencv-doc)";
  const DpmImport person = importDpmModel(kPersonModel, "pedestrian");
  ASSERT_EQ(person.model.components.size(), 2u);
  EXPECT_EQ(person.interval, 5);
  for (const LinearModel& c : person.model.components) {
    EXPECT_EQ(c.geometry.rows, 15);
    EXPECT_EQ(c.geometry.cols, 5);
    EXPECT_EQ(c.weights.size(), 15 * 5 * 32);
    EXPECT_DOUBLE_EQ(c.bias, -6.659495);
  }
  // First value of the first root filter, as printed in the file.
  EXPECT_DOUBLE_EQ(person.model.components[0].weights(0), 0.068140);
  person.model.validate(features::FhogExtractor());
}

TEST(DpmImport, VocCarHasSixComponentsInMirroredPairs) {
  ODAMOT_REQUIRE_SHARED("models/dpm-voc2007/car.xml");
  const DpmImport car = importDpmModel(carModelPath(), "car");
  ASSERT_EQ(car.model.components.size(), 6u);
  EXPECT_EQ(car.interval, 10);
  const std::vector<std::pair<int, int>> sizes{{4, 11}, {4, 11}, {5, 9}, {5, 9}, {6, 7}, {6, 7}};
  for (size_t c = 0; c < 6; ++c) {
    EXPECT_EQ(car.model.components[c].geometry.rows, sizes[c].first);
    EXPECT_EQ(car.model.components[c].geometry.cols, sizes[c].second);
  }
  EXPECT_DOUBLE_EQ(car.model.components[2].bias, -4.148529);
  EXPECT_EQ(car.parts_ignored, std::vector<int>(6, 8));
}

TEST(DpmImport, CorruptOrMismatchedFilesNameTheFileAndNode) {
  if (!std::filesystem::exists(kPersonModel)) GTEST_SKIP() << kPersonModel << " not installed";
  const std::string original = readText(kPersonModel);
  const std::string path = tempFile("bad_person.xml");
  auto withEdit = [&](const std::string& from, const std::string& to) {
    std::string text = original;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    writeText(path, text);
    return inputErrorOf([&] { importDpmModel(path, "pedestrian"); });
  };
  EXPECT_THAT(withEdit("<SBin>8</SBin>", "<SBin>4</SBin>"), AllOf(HasSubstr(path), HasSubstr("node 'SBin'")));
  EXPECT_THAT(withEdit("<NumFeatures>32</NumFeatures>", "<NumFeatures>31</NumFeatures>"),
              HasSubstr("node 'NumFeatures'"));
  EXPECT_THAT(withEdit("-6.659495 -6.659495", "-6.659495"), AllOf(HasSubstr("node 'Bias'"), HasSubstr("1 values")));
  EXPECT_THAT(withEdit("<NumComponents>2</NumComponents>", "<NumComponents>3</NumComponents>"),
              HasSubstr("node 'Bias'"));
  EXPECT_THAT(withEdit("<cols>160</cols>", "<cols>150</cols>"), HasSubstr("node 'RootFilters[0]'"));
  EXPECT_THAT(withEdit("<Bias>\n-6.659495 -6.659495 \n</Bias>", "<Bais>-1 -1</Bais>"),
              HasSubstr("node 'Bias': missing"));
  EXPECT_THAT(withEdit("0.068140", ".nan"), HasSubstr("node 'RootFilters[0]': holds a value that is not finite"));
  writeText(path, original.substr(0, original.size() / 2));
  EXPECT_THAT(inputErrorOf([&] { importDpmModel(path, "pedestrian"); }), HasSubstr(path));
  EXPECT_THAT(inputErrorOf([&] { importDpmModel(tempFile("missing.xml"), "x"); }), HasSubstr("not found"));
}

CategoryModel smallModel() {
  CategoryModel m;
  m.category = "car";
  m.feature_kind = "fhog";
  m.source = "test";
  for (int c = 0; c < 2; ++c) {
    LinearModel l;
    l.feature_kind = "fhog";
    l.geometry = {1 + c, 2};
    l.weights = Eigen::VectorXd::LinSpaced(l.geometry.rows * 2 * 32, -1.0 / 3, 2.0 / 7);
    l.bias = -0.1 * (c + 1) / 3;
    if (c == 1) l.calibration = Calibration{1.0 / 3, -2.0 / 3};
    m.components.push_back(l);
  }
  return m;
}

TEST(ModelFile, RoundTripIsExact) {
  const std::string path = tempFile("model.yaml");
  saveModelFile(path, smallModel());
  const CategoryModel back = loadModelFile(path);
  const CategoryModel original = smallModel();
  EXPECT_EQ(back.category, "car");
  EXPECT_EQ(back.source, "test");
  ASSERT_EQ(back.components.size(), 2u);
  for (size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(back.components[c].geometry, original.components[c].geometry);
    EXPECT_EQ(back.components[c].weights, original.components[c].weights);
    EXPECT_EQ(back.components[c].bias, original.components[c].bias);
  }
  EXPECT_FALSE(back.components[0].calibration);
  ASSERT_TRUE(back.components[1].calibration);
  EXPECT_EQ(back.components[1].calibration->a, 1.0 / 3);
  back.validate(features::FhogExtractor());
}

TEST(ModelFile, AComponentsLevelRoundTrips) {
  CategoryModel m = smallModel();
  m.components[0].geometry.level = 1;
  const std::string path = tempFile("levels.yaml");
  saveModelFile(path, m);
  const CategoryModel back = loadModelFile(path);
  EXPECT_EQ(back.components[0].geometry.level, 1);
  EXPECT_EQ(back.components[1].geometry.level, -1);
  writeText(path, std::regex_replace(readText(path), std::regex("level: 1"), "level: -2"));
  EXPECT_THAT(inputErrorOf([&] { loadModelFile(path); }), HasSubstr("components[0].level': must be >= 0"));
}

TEST(ModelFile, CorruptFilesGiveFileLineAndKey) {
  const std::string good = tempFile("good.yaml");
  saveModelFile(good, smallModel());
  const std::string text = readText(good);
  const std::string path = tempFile("bad.yaml");
  auto withEdit = [&](const std::string& pattern, const std::string& to) {
    writeText(path, std::regex_replace(text, std::regex(pattern), to, std::regex_constants::format_first_only));
    return inputErrorOf([&] { loadModelFile(path); });
  };
  EXPECT_THAT(withEdit("bias:", "bais:"), AllOf(HasSubstr(path + ":"), HasSubstr("components[0].bais': unknown key")));
  // A YAML sequence as a key (`? [a, b]`) is an InputError too, not yaml-cpp's conversion exception.
  EXPECT_THAT(withEdit("bias:", "? [a, b]\n    : 1\n    bias:"),
              AllOf(HasSubstr(path + ":"), HasSubstr("components[0]': a key is a YAML sequence or mapping")));
  EXPECT_THAT(withEdit("format: [^\n]*", "format: other"), HasSubstr("is not odamot-linear-model-1"));
  EXPECT_THAT(withEdit("rows: 1", "rows: one"), HasSubstr("components[0].rows': expected an integer"));
  EXPECT_THAT(withEdit("weights: \\[[-0-9.e]+", "weights: [.nan"),
              HasSubstr("components[0].weights[0]': not a finite"));
  EXPECT_THAT(withEdit("  category: [^\n]*\n|category: [^\n]*\n", ""), HasSubstr("missing key 'category'"));
  EXPECT_THAT(withEdit("weights: \\[", "weights: {"), HasSubstr(path));
  EXPECT_THAT(inputErrorOf([&] { loadModelFile(tempFile("nope.yaml")); }), HasSubstr("not found"));
  // Syntactically valid but the wrong size for the features.
  CategoryModel wrong = smallModel();
  wrong.components[1].geometry = {3, 2};
  saveModelFile(path, wrong);
  EXPECT_THAT([&] { loadModelFile(path).validate(features::FhogExtractor()); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  AllOf(HasSubstr("component 1"), HasSubstr("128 weights"), HasSubstr("need 192"))));
}

TEST(ModelFile, ParametersOfAnotherExtractorAreNamedByTheirHashes) {
  CategoryModel model = smallModel();
  const features::FhogExtractor extractor;
  model.feature_params_hash = extractor.paramsHash() ^ 1;
  EXPECT_THAT([&] { model.validate(extractor); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  HasSubstr("needs feature parameters with hash " + hashText(model.feature_params_hash) +
                            ", the extractor has " + hashText(extractor.paramsHash()))));
  model.feature_params_hash = 0;  // any parameters of the kind
  model.validate(extractor);
}

}  // namespace
}  // namespace odamot::detector
