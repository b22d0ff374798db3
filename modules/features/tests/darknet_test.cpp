// The Darknet reader on the shipped Yolo-Fastest 1.1 files, and its errors on
// broken copies of them.

#include "odamot/features/darknet.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "odamot/common/error.hpp"
#include "odamot_test/yolo_model.hpp"

namespace odamot::features {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

DarknetFiles filesOf(const CnnParams& p) { return {p.cfg, p.weights, p.names, p.digests}; }

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeAll(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

std::string loadError(const CnnParams& p) {
  try {
    loadDarknetModel(filesOf(p));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Darknet, ReadsTheTwoHeadsOfYoloFastest) {
  const DarknetModel m = loadDarknetModel(filesOf(testing::yoloFastestParams()));
  ASSERT_EQ(m.heads.size(), 2u);
  EXPECT_EQ(m.max_stride, 32);
  const YoloHead& fine = m.heads[0];
  const YoloHead& coarse = m.heads[1];
  EXPECT_EQ(fine.stride, 16);
  EXPECT_EQ(fine.channels, 120);
  EXPECT_EQ(fine.input_layer, "bn_128");
  EXPECT_EQ(fine.conv_layer, 129);
  EXPECT_EQ(coarse.stride, 32);
  EXPECT_EQ(coarse.channels, 96);
  EXPECT_EQ(coarse.input_layer, "bn_119");
  EXPECT_EQ(coarse.conv_layer, 120);
  EXPECT_EQ(fine.mask, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(coarse.mask, (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(fine.anchors[2], (std::array<float, 2>{52, 132}));
  EXPECT_EQ(coarse.anchors[0], (std::array<float, 2>{115, 73}));
  for (const YoloHead& h : m.heads) {
    EXPECT_EQ(h.classes, 80);
    EXPECT_EQ(h.weights.rows(), 255);
    EXPECT_EQ(h.weights.cols(), h.channels);
    EXPECT_EQ(h.bias.size(), 255);
    EXPECT_TRUE(h.weights.allFinite());
    EXPECT_GT(h.weights.norm(), 1.0f);
  }
  EXPECT_EQ(m.classIndex("person"), 0);
  EXPECT_EQ(m.classIndex("car"), 2);
  EXPECT_THAT([&] { m.classIndex("pedestrian"); },
              ::testing::ThrowsMessage<InputError>(AllOf(HasSubstr("coco.names"), HasSubstr("'pedestrian'"))));
}

TEST(Darknet, AChangedFileFailsItsDigestNamingIt) {
  const CnnParams p = testing::copyOfYoloFastest(::testing::TempDir() + "/digest");
  testing::rewriteDigests(p);
  std::string weights = readAll(p.weights);
  weights[1000] = static_cast<char>(weights[1000] ^ 1);
  writeAll(p.weights, weights);
  EXPECT_THAT(loadError(p), AllOf(HasSubstr("yolo-fastest-1.1.weights"), HasSubstr("SHA-256"), HasSubstr("expects")));
}

TEST(Darknet, AMissingDigestListOrEntryIsNamed) {
  const CnnParams p = testing::copyOfYoloFastest(::testing::TempDir() + "/nolist");
  EXPECT_THAT(loadError(p), AllOf(HasSubstr("SHA256SUMS"), HasSubstr("cannot open")));
  testing::rewriteDigests(p);
  const std::string list = (std::filesystem::path(p.cfg).parent_path() / "SHA256SUMS").string();
  std::string text = readAll(list);
  writeAll(list, text.substr(0, text.rfind("coco.names") - 66));
  EXPECT_THAT(loadError(p), AllOf(HasSubstr("SHA256SUMS"), HasSubstr("no SHA-256 for 'coco.names'")));
}

TEST(Darknet, ATruncatedWeightsFileIsNamed) {
  const CnnParams p = testing::copyOfYoloFastest(::testing::TempDir() + "/truncated");
  const std::string weights = readAll(p.weights);
  writeAll(p.weights, weights.substr(0, weights.size() - 4000));
  testing::rewriteDigests(p);
  EXPECT_THAT(loadError(p), AllOf(HasSubstr("yolo-fastest-1.1.weights"), HasSubstr("truncated")));
}

TEST(Darknet, ACfgWhoseHeadsDifferIsNamedWithItsLine) {
  const CnnParams p = testing::copyOfYoloFastest(::testing::TempDir() + "/heads");
  std::string cfg = readAll(p.cfg);
  // The coarse head's [yolo] with one class less: its convolution no longer fits.
  const size_t yolo = cfg.find("[yolo]");
  const size_t classes = cfg.find("classes=80", yolo);
  cfg.replace(classes, 10, "classes=79");
  writeAll(p.cfg, cfg);
  testing::rewriteDigests(p);
  EXPECT_THAT(loadError(p), AllOf(HasSubstr("yolo-fastest-1.1.cfg:854"), HasSubstr("252 filters")));
}

TEST(Darknet, ACfgWithAnotherLayerMisreadsNoWeights) {
  const CnnParams p = testing::copyOfYoloFastest(::testing::TempDir() + "/layers");
  std::string cfg = readAll(p.cfg);
  // A 1x1 convolution made 3x3: nine times its weights, the same map shapes.
  const size_t at = cfg.find("filters=96\nsize=1");
  ASSERT_NE(at, std::string::npos);
  cfg.replace(at, 17, "filters=96\nsize=3");
  writeAll(p.cfg, cfg);
  testing::rewriteDigests(p);
  EXPECT_THAT(loadError(p), AllOf(HasSubstr("yolo-fastest-1.1.weights"), HasSubstr("for another cfg")));
}

TEST(Darknet, ANamesFileOfAnotherClassCountIsNamed) {
  const CnnParams p = testing::copyOfYoloFastest(::testing::TempDir() + "/names");
  writeAll(p.names, "person\ncar\n");
  testing::rewriteDigests(p);
  EXPECT_THAT(loadError(p), AllOf(HasSubstr("coco.names"), HasSubstr("lists 2 classes")));
}

TEST(Darknet, AnUnknownLayerTypeIsNamedWithItsLine) {
  const CnnParams p = testing::copyOfYoloFastest(::testing::TempDir() + "/unknown");
  std::string cfg = readAll(p.cfg);
  cfg.replace(cfg.find("[dropout]"), 9, "[avgpool]");
  writeAll(p.cfg, cfg);
  testing::rewriteDigests(p);
  EXPECT_THAT(loadError(p), AllOf(HasSubstr("yolo-fastest-1.1.cfg:"), HasSubstr("[avgpool] is not supported")));
}

}  // namespace
}  // namespace odamot::features
