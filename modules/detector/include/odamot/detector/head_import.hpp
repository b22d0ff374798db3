#pragma once

// Import of a Darknet YOLO's detection heads as the generic linear detector of
// the cnn features: one component per (level, anchor), finest level first.
// Each head is a 1x1 convolution over the level's map, so the objectness and
// the class logits of an anchor are linear models w . f(cell) + b over one
// cell (features::CnnPooler); ODAMOT's score of a component combines them
// linearly, so that P = sigmoid(w . phi + b) as the paper's learner needs
// (Eq. (1)-(3) act on w). Why the combination and the template below were chosen
// is in docs/architecture.md ("ConvNet features").

#include <array>
#include <string>
#include <vector>

#include "odamot/common/config.hpp"
#include "odamot/detector/linear_model.hpp"
#include "odamot/features/darknet.hpp"
#include "odamot/features/feature_map.hpp"

namespace odamot::detector {

struct HeadImportParams {
  // The class of the names file (coco.names) the detector scores.
  std::string coco_class = "person";
  // The component's score from its anchor's logits:
  //   score[0] * objectness + score[1] * class logit + score[2].
  std::vector<double> score{1.0, 1.0, 0.0};
  // The template: rows x cols samples over a box on the component's level
  // (odd sizes). The head's weights are the middle sample's, the others
  // start at zero and are learned on-line.
  int rows = 1;
  int cols = 1;

  // Keys: coco_class, score, rows, cols.
  static HeadImportParams fromConfig(const ConfigSection& section);
};

// Throws InputError naming the names file for an unknown class, and
// std::invalid_argument for a score that is not 3 finite numbers or an even
// template size. `feature_params_hash` is the cnn extractor's
// (CnnPooler::paramsHash), which covers the weights' digest.
CategoryModel importYoloHeads(const features::DarknetModel& model, uint64_t feature_params_hash,
                              const std::string& category, const HeadImportParams& params);

// A calibration of the score that needs no labels: the [a, b, c] for which
// P = sigmoid(a * objectness + b * class logit + c) best matches YOLO's own
// score sigmoid(objectness) * sigmoid(class logit) (cross-entropy with YOLO's
// score as a soft target), over every cell and anchor of the maps added. The
// linear P then means what YOLO's score means, so thresholds on it keep
// their meaning.
class HeadScoreFit {
 public:
  // Throws InputError (via classIndex) for an unknown class.
  HeadScoreFit(const features::DarknetModel& model, const std::string& coco_class);
  // A cnn map of the model's network (std::invalid_argument otherwise).
  void add(const features::FeatureMap& map);
  // Newton's method from [1, 1, 0]; throws std::invalid_argument without samples.
  std::array<double, 3> fit() const;
  size_t samples() const { return logits_.size(); }

 private:
  const features::DarknetModel& model_;
  int class_index_;
  std::vector<std::array<float, 2>> logits_;  // (objectness, class) per cell and anchor
};

}  // namespace odamot::detector
