#pragma once

// ConvNet features ("cnn", paper §3.1, §5.3): the maps that the detection
// heads of a COCO-trained Darknet YOLO (Yolo-Fastest 1.1 by default) read,
// computed with OpenCV DNN. Level l of the FeatureMap is the input map of head
// l, finest stride first (Yolo-Fastest 1.1: 120 channels at stride 16, 96 at
// stride 32). The heads are 1x1 convolutions, so their objectness and class
// logits are linear in one cell of these maps (detector::importYoloHeads).
//
// The frame goes into the network without changing its aspect: it is scaled
// by one factor s (1 by default: no resize at all) and padded on the right and
// bottom to the input size, so a level's cells are square, stride / s image
// pixels wide, and cell (r, c) covers image pixels [c, c + 1) x [r, r + 1)
// times that size (docs/architecture.md, "ConvNet features").

#include <memory>
#include <string>
#include <vector>

#include "odamot/common/config.hpp"
#include "odamot/features/darknet.hpp"
#include "odamot/features/extractor.hpp"

namespace odamot::features {

struct CnnParams {
  // The Darknet model files (relative paths: against the config file's
  // folder) and their SHA-256 list (empty: SHA256SUMS beside the cfg).
  std::string cfg;
  std::string weights;
  std::string names;
  std::string digests;
  // Network input size, pixels: multiples of the network's largest stride
  // (32). 0 x 0: the frame's own size rounded up to such a multiple, so the
  // frame is only padded, never resized (KITTI 1224x370 -> 1248x384, 640x480
  // and 768x576 unchanged). Otherwise the frame is scaled by
  // min(input_width / width, input_height / height) and padded (letterbox).
  int input_width = 0;
  int input_height = 0;
  // Who computes the depthwise and 1x1 convolutions (all but the first
  // layer): "own" (features/src/cnn_convolutions.hpp: the forward pass about
  // 2x faster than with OpenCV 4.6's layers, each output's sum in a fixed
  // order) or "opencv" (its layers). The two maps differ by float rounding.
  std::string convolutions = "own";

  // Keys: cfg, weights, names (required), digests, input_width, input_height,
  // convolutions.
  static CnnParams fromConfig(const ConfigSection& section);
};

// How one frame enters the network.
struct CnnInputGeometry {
  double scale = 1;  // image pixels -> network pixels
  int width = 0;     // network input, pixels
  int height = 0;
  int resized_width = 0;  // the scaled frame inside it (top-left)
  int resized_height = 0;
};

// Pooling from a cnn map, without the network: what the tracker and the
// learner need (they never load the network). A window descriptor of geometry
// rows x cols on level L samples the level at rows x cols points spread evenly
// over the box, (cx + (j - (cols - 1) / 2) w / cols, cy + (i - (rows - 1) / 2) h / rows),
// each read from the cell that contains it (clamped to the grid); row-major
// samples, channels interleaved. With odd rows and cols the middle sample is
// the box centre's cell, the cell a YOLO head scores the box from.
class CnnPooler : public FeaturePooler {
 public:
  // Loads and checks the model files (loadDarknetModel), not the network.
  explicit CnnPooler(const CnnParams& params);

  std::string kind() const override { return "cnn"; }
  uint64_t paramsHash() const override { return hash_; }
  // rows * cols * channels of the geometry's level; throws
  // std::invalid_argument for a level the model does not have.
  int dimension(const TemplateGeometry& geometry) const override;
  // Throws std::invalid_argument for a map of another kind or parameters, a
  // geometry without rows, cols or a level, or an invalid box.
  DescriptorMatrix pool(const FeatureMap& map, const std::vector<Box>& boxes,
                        const TemplateGeometry& geometry) const override;

  CnnInputGeometry inputGeometry(int image_width, int image_height) const;
  const DarknetModel& model() const { return model_; }
  const CnnParams& params() const { return params_; }

 private:
  void checkMap(const FeatureMap& map) const;

  CnnParams params_;
  DarknetModel model_;
  uint64_t hash_ = 0;
};

// The network on OpenCV DNN (backend OpenCV, target CPU; threads are
// cv::setNumThreads, set from the profile's runtime.opencv_threads).
class CnnExtractor : public FeatureExtractor {
 public:
  // Loads the model files as CnnPooler does, then the network, and checks
  // that OpenCV reads the same head weights as the Darknet reader and has
  // the head input layers (InputError naming the cfg otherwise).
  explicit CnnExtractor(const CnnParams& params);
  ~CnnExtractor() override;

  std::string kind() const override { return pooler_.kind(); }
  uint64_t paramsHash() const override { return pooler_.paramsHash(); }
  int dimension(const TemplateGeometry& geometry) const override { return pooler_.dimension(geometry); }
  DescriptorMatrix pool(const FeatureMap& map, const std::vector<Box>& boxes,
                        const TemplateGeometry& geometry) const override {
    return pooler_.pool(map, boxes, geometry);
  }
  // One forward pass up to the heads' input maps (the heads themselves are
  // evaluated from the map by whoever needs them). Serialised: one frame at a time.
  FeatureMap computeMap(const cv::Mat& image) const override;
  // The network's input for `image` (8-bit grey or BGR): 1 x 3 x height x
  // width floats, the frame resized to the input geometry at the top left,
  // RGB scaled by 1/255 as Darknet takes it, the pad value elsewhere; the
  // same floats as cv::dnn::blobFromImage of that 8-bit canvas, in one pass.
  cv::Mat inputBlob(const cv::Mat& image) const;

  const CnnPooler& pooler() const { return pooler_; }

 private:
  // inputBlob into `blob`, which is reused when it has the input's shape.
  void writeInputBlob(const cv::Mat& image, cv::Mat& blob) const;

  struct Network;
  CnnPooler pooler_;
  std::unique_ptr<Network> network_;
};

}  // namespace odamot::features
