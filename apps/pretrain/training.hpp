#pragma once

// The training and detection core of odamot-pretrain, for any feature kind:
// logistic regression with hard-negative mining (paper §5.2) over candidate
// windows of one shape, and detection over the same windows for features
// without dense scoring (minifv).

#include <optional>
#include <string>
#include <vector>

#include "odamot/common/box.hpp"
#include "odamot/detector.hpp"
#include "odamot/features.hpp"

namespace odamot::pretrain {

// Candidate windows of one shape, on a grid of cells: a window is
// width_cells x height_cells cells, the stride one cell, and cell sizes go
// from `min_cell` pixels up to the image size, `per_octave` per octave.
struct WindowShape {
  double width_cells = 1;
  double height_cells = 1;
  double min_cell = 4;  // pixels
  int per_octave = 5;
  double aspect() const { return width_cells / height_cells; }
};

// fhog: the template's cells, from 4 pixels, stride one fhog cell.
WindowShape fhogWindows(const features::TemplateGeometry& geometry);
// minifv (no grid): the positives' aspect (width / height), 20 pixels high
// and up, stride 1/8 of the height.
WindowShape minifvWindows(double aspect);

// The windows of `shape` over a width x height image; a window may hang
// over the image border by half a stride, and one larger than the image (by
// less than a stride) is centred on it.
std::vector<Box> windowGrid(int width, int height, const WindowShape& shape);

// One training image with its positive boxes and the boxes negatives must
// stay away from (IoU < 0.3).
struct TrainingImage {
  std::string path;
  bool flip = false;
  std::vector<Box> positives;
  std::vector<Box> avoid;
};

struct TrainingParams {
  features::TemplateGeometry geometry;  // of the descriptor (0 x 0 for minifv)
  WindowShape windows;                  // where negatives are taken and mined
  int rounds = 3;                       // hard-negative mining rounds
  detector::LogisticRegressionParams regression;
  int random_negatives_per_image = 10;
  int hard_negatives_per_image = 20;
  double hard_margin = -1.0;  // windows scoring above are "hard"
  uint64_t seed = 20150907;
};

// Throws odamot::InputError for an unreadable image.
cv::Mat readImage(const std::string& path);

// Trains one linear model on the images' features: positives, random
// negatives, then up to `rounds` rounds adding the highest-scoring windows
// above the margin that overlap no avoided box (progress goes to stdout).
detector::LinearModel trainLinearModel(const features::FeatureExtractor& extractor,
                                       const std::vector<TrainingImage>& images, const TrainingParams& params);

// The window aspect a minifv model detects with, from its `source` text
// ("window aspect <w/h>"), which the model file has no field for; `override`
// wins. Throws std::invalid_argument when neither gives it.
double windowAspect(const detector::CategoryModel& model, std::optional<double> override = std::nullopt);
// The text windowAspect reads.
std::string windowAspectText(double aspect);

// Detections of a category model on one map, ranked by log-odds after NMS:
// fhog slides over its pyramid, other kinds score `windows` (per component).
std::vector<detector::Detection> detect(const features::FeatureExtractor& extractor, const features::FeatureMap& map,
                                        const detector::CategoryModel& model, const WindowShape& windows,
                                        double max_outside_fraction);

}  // namespace odamot::pretrain
