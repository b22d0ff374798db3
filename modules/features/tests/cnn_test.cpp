// The cnn extractor on real frames: the map is what the heads read (they are
// exactly linear in it), it does not depend on the thread count, and pooling
// from its int16 message equals pooling from memory.

#include "odamot/features/cnn.hpp"

#include <cstring>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "odamot/common/error.hpp"
#include "odamot/features/quantization.hpp"
#include "odamot_test/shared_data.hpp"
#include "odamot_test/yolo_model.hpp"

namespace odamot::features {
namespace {

using ::testing::HasSubstr;

const CnnExtractor& extractor() {
  static const CnnExtractor e(testing::yoloFastestParams());
  return e;
}

const cv::Mat& frame() {
  static const cv::Mat f = testing::vtestFrame(10);
  return f;
}

// The head outputs as OpenCV computes them (the network's own 1x1 convolutions).
std::vector<cv::Mat> openCvHeadOutputs(const cv::Mat& image, const CnnPooler& pooler) {
  const std::string dir = testing::yoloFastestDir().string();
  cv::dnn::Net net = cv::dnn::readNetFromDarknet(dir + "/yolo-fastest-1.1.cfg", dir + "/yolo-fastest-1.1.weights");
  const CnnInputGeometry g = pooler.inputGeometry(image.cols, image.rows);
  cv::Mat canvas(g.height, g.width, CV_8UC3, cv::Scalar::all(128));
  image.copyTo(canvas(cv::Rect(0, 0, image.cols, image.rows)));
  net.setInput(cv::dnn::blobFromImage(canvas, 1.0 / 255, cv::Size(), cv::Scalar(), true, false));
  std::vector<cv::Mat> out;
  std::vector<std::string> names;
  for (const YoloHead& h : pooler.model().heads) names.push_back("conv_" + std::to_string(h.conv_layer));
  net.forward(out, names);
  return out;
}

TEST(Cnn, TheHeadsAreExactlyLinearInTheMap) {
  ASSERT_FALSE(frame().empty()) << testing::kVtestVideo;
  const FeatureMap map = extractor().computeMap(frame());
  const std::vector<cv::Mat> heads = openCvHeadOutputs(frame(), extractor().pooler());
  ASSERT_EQ(map.levels.size(), 2u);
  for (size_t l = 0; l < map.levels.size(); ++l) {
    const FeatureLevel& level = map.levels[l];
    const YoloHead& head = extractor().pooler().model().heads[l];
    const size_t plane = static_cast<size_t>(level.rows) * level.cols;
    ASSERT_EQ(heads[l].size[2] * heads[l].size[3], static_cast<int>(plane));
    float worst = 0, largest = 0;
    for (size_t cell = 0; cell < plane; ++cell) {
      const Eigen::Map<const Eigen::VectorXf> x(&level.data[cell * level.channels], level.channels);
      const Eigen::VectorXf mine = head.weights * x + head.bias;
      for (int o = 0; o < mine.size(); ++o) {
        const float theirs = heads[l].ptr<float>()[o * plane + cell];
        worst = std::max(worst, std::abs(mine(o) - theirs));
        largest = std::max(largest, std::abs(theirs));
      }
    }
    EXPECT_LT(worst, 1e-4f) << "level " << l << " (outputs up to " << largest << ")";
    RecordProperty("max_head_difference_level_" + std::to_string(l), std::to_string(worst));
  }
}

TEST(Cnn, OwnConvolutionsGiveOpenCvsMapUpToRounding) {
  ASSERT_EQ(extractor().pooler().params().convolutions, "own");
  CnnParams params = testing::yoloFastestParams();
  params.convolutions = "opencv";
  const CnnExtractor opencv(params);
  EXPECT_NE(opencv.paramsHash(), extractor().paramsHash());
  const FeatureMap own = extractor().computeMap(frame());
  const FeatureMap theirs = opencv.computeMap(frame());
  ASSERT_EQ(own.levels.size(), theirs.levels.size());
  for (size_t l = 0; l < own.levels.size(); ++l) {
    ASSERT_EQ(own.levels[l].data.size(), theirs.levels[l].data.size());
    float worst = 0, largest = 0;
    for (size_t i = 0; i < own.levels[l].data.size(); ++i) {
      worst = std::max(worst, std::abs(own.levels[l].data[i] - theirs.levels[l].data[i]));
      largest = std::max(largest, std::abs(theirs.levels[l].data[i]));
    }
    // Over about a hundred layers the two orders of summation drift apart
    // by float rounding only: far below the int16 step of the map (largest / 32767).
    EXPECT_LT(worst, largest * 1e-5f) << "level " << l;
    EXPECT_GT(largest, 1.0f) << "level " << l;
    RecordProperty("max_map_difference_level_" + std::to_string(l), std::to_string(worst));
  }
}

// OpenCV sets a network up again (and fuses its layers again) when the input
// size changes: a map must not depend on the frames before it.
TEST(Cnn, TheMapDoesNotDependOnThePreviousFrameSize) {
  ODAMOT_REQUIRE_SHARED("data/kitti_tracking/training/image_02/0017/000000.jpg");
  const cv::Mat kitti =
      cv::imread((testing::sharedDir() / "data/kitti_tracking/training/image_02/0017/000000.jpg").string());
  for (const char* convolutions : {"own", "opencv"}) {
    CnnParams params = testing::yoloFastestParams();
    params.convolutions = convolutions;
    const CnnExtractor fresh(params);
    const FeatureMap kitti_first = fresh.computeMap(kitti);
    const FeatureMap vtest_after = fresh.computeMap(frame());
    const FeatureMap kitti_again = fresh.computeMap(kitti);
    const CnnExtractor other(params);
    const FeatureMap vtest_first = other.computeMap(frame());
    for (size_t l = 0; l < kitti_first.levels.size(); ++l) {
      EXPECT_EQ(kitti_first.levels[l].data, kitti_again.levels[l].data) << convolutions << ", level " << l;
      EXPECT_EQ(vtest_first.levels[l].data, vtest_after.levels[l].data) << convolutions << ", level " << l;
    }
  }
}

TEST(Cnn, LevelsHaveTheHeadsStridesAndChannels) {
  const FeatureMap map = extractor().computeMap(frame());
  EXPECT_EQ(map.kind, "cnn");
  EXPECT_EQ(map.params_hash, extractor().paramsHash());
  EXPECT_EQ(map.image_width, 768);
  // 768x576 is a multiple of 32: no padding, no resize.
  EXPECT_EQ(map.levels[0].cols, 48);
  EXPECT_EQ(map.levels[0].rows, 36);
  EXPECT_EQ(map.levels[0].channels, 120);
  EXPECT_EQ(map.levels[0].cell_size, 16.0f);
  EXPECT_EQ(map.levels[1].cols, 24);
  EXPECT_EQ(map.levels[1].channels, 96);
  EXPECT_EQ(map.levels[1].cell_size, 32.0f);
}

TEST(Cnn, TheMapDoesNotDependOnTheThreadCount) {
  const int before = cv::getNumThreads();
  cv::setNumThreads(1);
  const FeatureMap one = extractor().computeMap(frame());
  const FeatureMap again = extractor().computeMap(frame());
  cv::setNumThreads(2);
  const FeatureMap two = extractor().computeMap(frame());
  cv::setNumThreads(before);
  for (size_t l = 0; l < one.levels.size(); ++l) {
    const size_t bytes = one.levels[l].data.size() * sizeof(float);
    EXPECT_EQ(std::memcmp(one.levels[l].data.data(), again.levels[l].data.data(), bytes), 0) << "level " << l;
    EXPECT_EQ(std::memcmp(one.levels[l].data.data(), two.levels[l].data.data(), bytes), 0) << "level " << l;
  }
}

TEST(Cnn, PoolingTheDecodedMessageEqualsTheInMemoryMap) {
  const FeatureMap map = extractor().computeMap(frame());
  const QuantizedMap message = quantize(map);
  const FeatureMap decoded = dequantize(message);
  const std::vector<Box> boxes{{100, 200, 40, 110}, {300.5, 150.25, 60, 150}, {0, 0, 768, 576}, {-20, 500, 50, 90}};
  for (int level = 0; level < 2; ++level) {
    for (const TemplateGeometry g : {TemplateGeometry{1, 1, level}, TemplateGeometry{3, 3, level}}) {
      const DescriptorMatrix memory = extractor().pool(map, boxes, g);
      const DescriptorMatrix received = extractor().pool(decoded, boxes, g);
      ASSERT_EQ(memory.cols(), extractor().dimension(g));
      const float bound = maxQuantizationError(message.levels[level]);
      EXPECT_LE((memory - received).cwiseAbs().maxCoeff(), bound * 1.0001f) << "level " << level;
      // The middle sample is the cell holding the box centre, copied exactly.
      const int channels = map.levels[level].channels;
      const FeatureLevel& lv = map.levels[level];
      const int c = static_cast<int>(boxes[1].cx() / lv.cell_size), r = static_cast<int>(boxes[1].cy() / lv.cell_size);
      const int middle = (g.rows / 2) * g.cols + g.cols / 2;
      for (int k = 0; k < channels; ++k) EXPECT_EQ(memory(1, middle * channels + k), lv.at(r, c, k));
    }
  }
}

TEST(Cnn, PoolingRefusesAnotherMapOrLevel) {
  const FeatureMap map = extractor().computeMap(frame());
  FeatureMap other = map;
  other.params_hash += 1;
  EXPECT_THAT(
      [&] {
        extractor().pool(other, {{0, 0, 10, 10}}, {1, 1, 0});
      },
      ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("params hash")));
  EXPECT_THAT(
      [&] {
        extractor().pool(map, {{0, 0, 10, 10}}, {1, 1, 2});
      },
      ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("level 2")));
  EXPECT_THAT(
      [&] {
        extractor().pool(map, {{0, 0, 10, 10}}, {1, 1, -1});
      },
      ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("level -1")));
}

TEST(Cnn, InputIsThePaddedFrameOrALetterbox) {
  const CnnPooler& pooler = extractor().pooler();
  const CnnInputGeometry kitti = pooler.inputGeometry(1224, 370);
  EXPECT_EQ(kitti.width, 1248);
  EXPECT_EQ(kitti.height, 384);
  EXPECT_EQ(kitti.scale, 1.0);
  EXPECT_EQ(kitti.resized_width, 1224);
  const CnnInputGeometry mot = pooler.inputGeometry(640, 480);
  EXPECT_EQ(mot.width, 640);
  EXPECT_EQ(mot.height, 480);
  CnnParams fixed = testing::yoloFastestParams();
  fixed.input_width = 640;
  fixed.input_height = 480;
  const CnnInputGeometry box = CnnPooler(fixed).inputGeometry(1224, 370);
  EXPECT_EQ(box.width, 640);
  EXPECT_EQ(box.height, 480);
  EXPECT_DOUBLE_EQ(box.scale, 640.0 / 1224);
  EXPECT_EQ(box.resized_width, 640);
  EXPECT_EQ(box.resized_height, 193);
  EXPECT_NE(CnnPooler(fixed).paramsHash(), pooler.paramsHash());
}

// The blob as computeMap built it before inputBlob: the frame resized onto an
// 8-bit canvas of the pad value, then cv::dnn::blobFromImage.
cv::Mat blobFromImageOfTheCanvas(const cv::Mat& image, const CnnPooler& pooler) {
  const CnnInputGeometry g = pooler.inputGeometry(image.cols, image.rows);
  cv::Mat bgr = image;
  if (image.channels() == 1) cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  cv::Mat canvas(g.height, g.width, CV_8UC3, cv::Scalar::all(128));
  cv::Mat inside = canvas(cv::Rect(0, 0, g.resized_width, g.resized_height));
  cv::resize(bgr, inside, inside.size(), 0, 0, cv::INTER_LINEAR);
  return cv::dnn::blobFromImage(canvas, 1.0 / 255, cv::Size(), cv::Scalar(), true, false, CV_32F);
}

TEST(Cnn, TheInputBlobIsBlobFromImageOfTheCanvasInOnePass) {
  CnnParams kitti_size = testing::yoloFastestParams();
  kitti_size.input_width = 1248;
  kitti_size.input_height = 384;
  CnnParams letterbox = testing::yoloFastestParams();
  letterbox.input_width = 416;
  letterbox.input_height = 320;
  const CnnExtractor resizing(kitti_size), boxing(letterbox);
  cv::Mat grey;
  cv::cvtColor(frame(), grey, cv::COLOR_BGR2GRAY);
  int compared = 0;
  for (const CnnExtractor* e : {&extractor(), &resizing, &boxing}) {
    for (const cv::Mat* image : {&frame(), static_cast<const cv::Mat*>(&grey)}) {
      const cv::Mat expected = blobFromImageOfTheCanvas(*image, e->pooler());
      for (const int threads : {1, 2}) {
        cv::setNumThreads(threads);
        const cv::Mat mine = e->inputBlob(*image);
        cv::setNumThreads(1);
        ASSERT_EQ(mine.size, expected.size);
        ASSERT_EQ(mine.type(), expected.type());
        EXPECT_EQ(std::memcmp(mine.ptr(), expected.ptr(), expected.total() * expected.elemSize()), 0)
            << image->channels() << "-channel frame, input " << mine.size[3] << "x" << mine.size[2] << ", " << threads
            << " threads";
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 12);
}

TEST(Cnn, ALetterboxedMapHasCellsOfStrideOverScale) {
  CnnParams fixed = testing::yoloFastestParams();
  fixed.input_width = 416;
  fixed.input_height = 320;
  const CnnExtractor small(fixed);
  const FeatureMap map = small.computeMap(frame());
  EXPECT_EQ(map.levels[0].cols, 26);
  EXPECT_EQ(map.levels[0].rows, 20);
  EXPECT_FLOAT_EQ(map.levels[0].cell_size, static_cast<float>(16 / (416.0 / 768)));
}

TEST(Cnn, AnInputSizeOffTheStrideIsAConfigError) {
  CnnParams p = testing::yoloFastestParams();
  p.input_width = 650;
  p.input_height = 480;
  EXPECT_THAT([&] { CnnPooler{p}; },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("multiple of the network's stride 32")));
}

TEST(Cnn, ConfigResolvesPathsAndRequiresTheFiles) {
  const ConfigSection ok = ConfigSection::loadString(
      "cfg: m/a.cfg\nweights: m/a.weights\nnames: m/names\ninput_width: 640\ninput_height: 480\n", "/profiles/p.yaml");
  const CnnParams p = CnnParams::fromConfig(ok);
  EXPECT_EQ(p.cfg, "/profiles/m/a.cfg");
  EXPECT_EQ(p.input_width, 640);
  EXPECT_THROW(CnnParams::fromConfig(ConfigSection::loadString("cfg: a.cfg\nnames: n\n", "/p.yaml")), ConfigError);
  EXPECT_THROW(
      CnnParams::fromConfig(ConfigSection::loadString("cfg: a\nweights: b\nnames: c\ninput_width: 640\n", "/p.yaml")),
      ConfigError);
}

TEST(Cnn, RealKittiFrameGivesTheDocumentedMapSize) {
  ODAMOT_REQUIRE_SHARED("data/kitti_tracking/training/image_02/0017/000000.jpg");
  const cv::Mat kitti =
      cv::imread((testing::sharedDir() / "data/kitti_tracking/training/image_02/0017/000000.jpg").string());
  const FeatureMap map = extractor().computeMap(kitti);
  EXPECT_EQ(map.levels[0].cols * map.levels[0].rows * map.levels[0].channels +
                map.levels[1].cols * map.levels[1].rows * map.levels[1].channels,
            78 * 24 * 120 + 39 * 12 * 96);
  RecordProperty("int16_levels_bytes", std::to_string(encodedLevelsBytes(quantize(map))));
}

}  // namespace
}  // namespace odamot::features
