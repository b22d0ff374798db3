#include "odamot/features/cnn.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <opencv2/core/utility.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "cnn_convolutions.hpp"
#include "odamot/common/error.hpp"
#include "odamot/common/fingerprint.hpp"
#include "odamot/common/integer_math.hpp"

namespace odamot::features {
namespace {

// Darknet pads its letterbox with 0.5; 128 / 255 is the 8-bit value nearest to it.
constexpr int kPadValue = 128;

int roundUp(int value, int multiple) { return ceilDiv(value, multiple) * multiple; }

std::vector<uchar> fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the file");
  return std::vector<uchar>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The cfg as OpenCV reads it for the map: every [yolo] section read as a
// [dropout] one (an identity layer). OpenCV runs every layer before the last
// output asked for, so the stride-32 head's permutation and region decoding
// ran before the stride-16 head's input was ready, for an output nobody reads
// (the heads are decoded from the map: proposals::HeadProposals). The number
// of sections, and with it every layer's name and every route's index, stays.
std::vector<uchar> cfgForTheMap(const std::string& path) {
  const std::vector<uchar> bytes = fileBytes(path);
  std::istringstream lines(std::string(bytes.begin(), bytes.end()));
  std::string text, line;
  while (std::getline(lines, line)) {
    const size_t first = line.find_first_not_of(" \t\r");
    const size_t last = line.find_last_not_of(" \t\r");
    const bool yolo = first != std::string::npos && line.compare(first, last - first + 1, "[yolo]") == 0;
    text += yolo ? "[dropout]" : line;
    text += '\n';
  }
  return std::vector<uchar>(text.begin(), text.end());
}

// One row of BGR bytes into the R, G and B float planes, times `scale`:
// each value one exact conversion and one rounded product, so every
// instruction set gives the same floats (the baseline's cannot load the
// interleaved bytes as vectors; AVX2's and AVX-512's can).
__attribute__((target_clones("avx512f", "avx2", "default"))) void planesOfRow(const uchar* __restrict pixel, int width,
                                                                              float scale, float* __restrict red,
                                                                              float* __restrict green,
                                                                              float* __restrict blue) {
  for (int x = 0; x < width; ++x) {
    blue[x] = static_cast<float>(pixel[3 * x]) * scale;
    green[x] = static_cast<float>(pixel[3 * x + 1]) * scale;
    red[x] = static_cast<float>(pixel[3 * x + 2]) * scale;
  }
}

}  // namespace

CnnParams CnnParams::fromConfig(const ConfigSection& s) {
  CnnParams p;
  for (auto [key, value] : {std::pair{"cfg", &p.cfg}, {"weights", &p.weights}, {"names", &p.names}}) {
    s.readRequired(key, *value);
    *value = s.resolvePath(*value);
  }
  s.read("digests", p.digests);
  p.digests = s.resolvePath(p.digests);
  s.read("input_width", p.input_width, Range<int>{0, 8192});
  s.read("input_height", p.input_height, Range<int>{0, 8192});
  s.read("convolutions", p.convolutions, {"own", "opencv"});
  if ((p.input_width == 0) != (p.input_height == 0)) {
    throw ConfigError(s.where("input_width") +
                      ": input_width and input_height are both 0 (the frame's size) or both set");
  }
  s.finish();
  return p;
}

CnnPooler::CnnPooler(const CnnParams& params)
    : params_(params), model_(loadDarknetModel({params.cfg, params.weights, params.names, params.digests})) {
  const int m = model_.max_stride;
  if (params_.input_width % m != 0 || params_.input_height % m != 0) {
    throw ConfigError("cnn: input " + std::to_string(params_.input_width) + "x" + std::to_string(params_.input_height) +
                      " is not a multiple of the network's stride " + std::to_string(m) + " (" + params_.cfg + ")");
  }
  Fingerprint f;
  for (const std::string* digest : {&model_.cfg_sha256, &model_.weights_sha256}) f.add(digest->data(), digest->size());
  f.add(static_cast<int32_t>(params_.input_width));
  f.add(static_cast<int32_t>(params_.input_height));
  f.add(static_cast<int32_t>(kPadValue));
  f.add(params_.convolutions.data(), params_.convolutions.size());
  hash_ = f.value();
}

CnnInputGeometry CnnPooler::inputGeometry(int image_width, int image_height) const {
  if (image_width <= 0 || image_height <= 0) {
    throw std::invalid_argument("cnn: empty image " + std::to_string(image_width) + "x" + std::to_string(image_height));
  }
  CnnInputGeometry g;
  if (params_.input_width == 0) {
    g.width = roundUp(image_width, model_.max_stride);
    g.height = roundUp(image_height, model_.max_stride);
    g.resized_width = image_width;
    g.resized_height = image_height;
    return g;
  }
  g.width = params_.input_width;
  g.height = params_.input_height;
  g.scale = std::min(static_cast<double>(g.width) / image_width, static_cast<double>(g.height) / image_height);
  g.resized_width = std::min(g.width, static_cast<int>(std::lround(image_width * g.scale)));
  g.resized_height = std::min(g.height, static_cast<int>(std::lround(image_height * g.scale)));
  return g;
}

int CnnPooler::dimension(const TemplateGeometry& geometry) const {
  if (geometry.level < 0 || geometry.level >= static_cast<int>(model_.heads.size())) {
    throw std::invalid_argument("cnn: level " + std::to_string(geometry.level) + " does not exist (the network has " +
                                std::to_string(model_.heads.size()) + " heads)");
  }
  return geometry.rows * geometry.cols * model_.heads[geometry.level].channels;
}

void CnnPooler::checkMap(const FeatureMap& map) const {
  if (map.kind != kind() || map.params_hash != paramsHash()) {
    throw std::invalid_argument("CnnPooler::pool: the map is of kind '" + map.kind + "' with params hash " +
                                std::to_string(map.params_hash) + ", expected 'cnn' with " +
                                std::to_string(paramsHash()));
  }
  if (map.levels.size() != model_.heads.size()) {
    throw std::invalid_argument("CnnPooler::pool: the map has " + std::to_string(map.levels.size()) +
                                " levels, the network " + std::to_string(model_.heads.size()));
  }
  for (size_t l = 0; l < map.levels.size(); ++l) {
    const FeatureLevel& level = map.levels[l];
    if (level.channels != model_.heads[l].channels || level.rows <= 0 || level.cols <= 0 || level.cell_size <= 0 ||
        level.data.size() != static_cast<size_t>(level.rows) * level.cols * level.channels) {
      throw std::invalid_argument("CnnPooler::pool: level " + std::to_string(l) + " has " +
                                  std::to_string(level.channels) + " channels (the network " +
                                  std::to_string(model_.heads[l].channels) +
                                  "), or a grid that does not match its data");
    }
  }
}

DescriptorMatrix CnnPooler::pool(const FeatureMap& map, const std::vector<Box>& boxes,
                                 const TemplateGeometry& geometry) const {
  if (geometry.rows <= 0 || geometry.cols <= 0) {
    throw std::invalid_argument("CnnPooler::pool: the template geometry must have rows, cols > 0, got " +
                                std::to_string(geometry.rows) + "x" + std::to_string(geometry.cols));
  }
  const int dim = dimension(geometry);
  checkMap(map);
  const FeatureLevel& level = map.levels[geometry.level];
  const int channels = level.channels;
  DescriptorMatrix out(static_cast<Eigen::Index>(boxes.size()), dim);
  auto cellIndex = [&](double pixel, int cells) {
    const double c = std::floor(pixel / level.cell_size);
    return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(cells - 1)));
  };
  for (size_t b = 0; b < boxes.size(); ++b) {
    const Box& box = boxes[b];
    if (!box.isValid()) {
      throw std::invalid_argument("CnnPooler::pool: box " + std::to_string(b) +
                                  " is not a finite box with positive size");
    }
    float* row = out.row(static_cast<Eigen::Index>(b)).data();
    for (int i = 0; i < geometry.rows; ++i) {
      const int r = cellIndex(box.cy() + (i - (geometry.rows - 1) / 2.0) * box.h / geometry.rows, level.rows);
      for (int j = 0; j < geometry.cols; ++j) {
        const int c = cellIndex(box.cx() + (j - (geometry.cols - 1) / 2.0) * box.w / geometry.cols, level.cols);
        const float* cell = &level.data[(static_cast<size_t>(r) * level.cols + c) * channels];
        std::copy(cell, cell + channels, row + (static_cast<size_t>(i) * geometry.cols + j) * channels);
      }
    }
  }
  return out;
}

struct CnnExtractor::Network {
  cv::dnn::Net net;
  std::vector<std::string> outputs;  // the heads' input layers, finest first
  std::mutex mutex;                  // cv::dnn::Net::forward is not re-entrant
  // The own convolution that reads the network's input (empty: none), and
  // the blob it read last: OpenCV's own input buffer, which Net::setInput
  // copies the blob into. A frame written there is not copied again
  // (Mat::copyTo onto itself does nothing); anywhere else it would be.
  std::string input_reader;
  cv::Mat input;
};

CnnExtractor::CnnExtractor(const CnnParams& params) : pooler_(params), network_(std::make_unique<Network>()) {
  const DarknetModel& model = pooler_.model();
  try {
    const std::vector<uchar> cfg = cfgForTheMap(params.cfg), weights = fileBytes(params.weights);
    network_->net = params.convolutions == "own" ? detail::readDarknetWithOwnConvolutions(cfg, weights)
                                                 : cv::dnn::readNetFromDarknet(cfg, weights);
  } catch (const cv::Exception& e) {
    throw InputError(params.cfg, 0, std::string("OpenCV DNN cannot load the network: ") + e.what());
  }
  network_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  network_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  const std::vector<std::string> names = network_->net.getLayerNames();
  for (const YoloHead& head : model.heads) {
    if (std::find(names.begin(), names.end(), head.input_layer) == names.end()) {
      throw InputError(params.cfg, head.cfg_line, "OpenCV's network has no layer '" + head.input_layer + "'");
    }
    // The Darknet reader and OpenCV must agree on the head, weight for weight.
    const std::string conv = "conv_" + std::to_string(head.conv_layer);
    const cv::Ptr<cv::dnn::Layer> layer = network_->net.getLayer(conv);
    bool same = layer->blobs.size() == 2 && layer->blobs[0].total() == static_cast<size_t>(head.weights.size()) &&
                layer->blobs[1].total() == static_cast<size_t>(head.bias.size());
    for (int o = 0; same && o < head.weights.rows(); ++o) {
      same = head.bias(o) == layer->blobs[1].ptr<float>()[o];
      for (int c = 0; same && c < head.channels; ++c) {
        same = head.weights(o, c) == layer->blobs[0].ptr<float>()[static_cast<size_t>(o) * head.channels + c];
      }
    }
    if (!same) {
      throw InputError(
          params.cfg, head.cfg_line,
          "OpenCV DNN reads other weights for head '" + conv + "' from " + params.weights + " than the Darknet reader");
    }
    network_->outputs.push_back(head.input_layer);
    // The heads are decoded from their input maps, so their own outputs
    // are never read (the stride-32 head's 96 -> 255 convolution ran before
    // the stride-16 head's input was ready).
    if (params.convolutions == "own") detail::leaveUncomputed(network_->net, conv);
  }
  if (params.convolutions == "own") {
    detail::fuseBlocks(network_->net, network_->outputs);
    for (const std::string& name : names) {
      const std::vector<cv::Ptr<cv::dnn::Layer>> inputs = network_->net.getLayerInputs(network_->net.getLayerId(name));
      if (inputs.size() == 1 && network_->net.getLayerId(inputs[0]->name) == 0 &&
          detail::keepInput(network_->net, name)) {
        network_->input_reader = name;
        break;
      }
    }
  }
}

CnnExtractor::~CnnExtractor() = default;

cv::Mat CnnExtractor::inputBlob(const cv::Mat& image) const {
  cv::Mat blob;
  writeInputBlob(image, blob);
  return blob;
}

void CnnExtractor::writeInputBlob(const cv::Mat& image, cv::Mat& blob) const {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw std::invalid_argument("CnnExtractor: expected a non-empty 8-bit grey or BGR image");
  }
  const CnnInputGeometry g = pooler_.inputGeometry(image.cols, image.rows);
  cv::Mat bgr = image;
  if (image.channels() == 1) cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  cv::Mat resized = bgr;
  if (g.resized_width != image.cols || g.resized_height != image.rows) {
    cv::resize(bgr, resized, cv::Size(g.resized_width, g.resized_height), 0, 0, cv::INTER_LINEAR);
  }
  // blobFromImage converts to float, then scales by the factor as a float:
  // the same single rounding per value here.
  const float scale = static_cast<float>(1.0 / 255);
  const float pad = static_cast<float>(kPadValue) * scale;
  const int sizes[] = {1, 3, g.height, g.width};
  blob.create(4, sizes, CV_32F);
  const size_t plane = static_cast<size_t>(g.height) * g.width;
  // Rows are independent, so any thread count gives the same blob.
  cv::parallel_for_(cv::Range(0, g.height), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      float* red = blob.ptr<float>() + static_cast<size_t>(y) * g.width;
      float* green = red + plane;
      float* blue = green + plane;
      int x = 0;
      if (y < g.resized_height) {
        planesOfRow(resized.ptr<uchar>(y), g.resized_width, scale, red, green, blue);
        x = g.resized_width;
      }
      for (float* channel : {red, green, blue}) std::fill(channel + x, channel + g.width, pad);
    }
  });
}

FeatureMap CnnExtractor::computeMap(const cv::Mat& image) const {
  const CnnInputGeometry g = pooler_.inputGeometry(image.cols, image.rows);
  std::vector<cv::Mat> outputs;
  {
    const std::lock_guard<std::mutex> lock(network_->mutex);
    // Every value of the blob is written, whatever the buffer held.
    writeInputBlob(image, network_->input);
    network_->net.setInput(network_->input);
    network_->net.forward(outputs, network_->outputs);
    network_->input =
        network_->input_reader.empty() ? cv::Mat() : detail::keptInput(network_->net, network_->input_reader);
  }

  FeatureMap map;
  map.kind = kind();
  map.params_hash = paramsHash();
  map.image_width = image.cols;
  map.image_height = image.rows;
  const std::vector<YoloHead>& heads = pooler_.model().heads;
  for (size_t l = 0; l < heads.size(); ++l) {
    const cv::Mat& out = outputs[l];  // 1 x C x rows x cols
    FeatureLevel level;
    level.scale = static_cast<float>(g.scale);
    level.cell_size = static_cast<float>(heads[l].stride / g.scale);
    level.channels = out.size[1];
    level.rows = out.size[2];
    level.cols = out.size[3];
    if (level.channels != heads[l].channels || level.rows * heads[l].stride != g.height ||
        level.cols * heads[l].stride != g.width) {
      throw std::logic_error("CnnExtractor: layer " + heads[l].input_layer + " gave an unexpected shape");
    }
    level.data.resize(static_cast<size_t>(level.rows) * level.cols * level.channels);
    const float* planes = out.ptr<float>();
    const size_t plane = static_cast<size_t>(level.rows) * level.cols;
    // Channel planes to cells, a row of cells per task (a copy: any thread
    // count gives the same map).
    cv::parallel_for_(cv::Range(0, level.rows), [&](const cv::Range& rows) {
      for (size_t cell = static_cast<size_t>(rows.start) * level.cols;
           cell < static_cast<size_t>(rows.end) * level.cols; ++cell) {
        float* dst = &level.data[cell * level.channels];
        for (int k = 0; k < level.channels; ++k) dst[k] = planes[k * plane + cell];
      }
    });
    map.levels.push_back(std::move(level));
  }
  return map;
}

}  // namespace odamot::features
