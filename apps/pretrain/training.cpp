#include "training.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "odamot/common/error.hpp"
#include "odamot/common/random.hpp"

namespace odamot::pretrain {

using detector::CategoryModel;
using detector::Detection;
using features::DescriptorMatrix;
using features::FeatureMap;

namespace {

constexpr int kMinifvCellsHigh = 8;
constexpr double kMinifvMinHeight = 20;
const std::string kAspectKey = "window aspect ";

// scoreWindows in batches, so that the pooled descriptors of the ~10^5
// candidate windows of a large frame (2176 floats each for minifv) are never
// all in memory at once.
detector::ScoreMatrix scoreInBatches(const features::FeatureExtractor& extractor, const FeatureMap& map,
                                     const std::vector<Box>& boxes,
                                     const std::vector<const detector::LinearModel*>& models) {
  constexpr size_t kBatch = 4096;
  detector::ScoreMatrix scores(static_cast<Eigen::Index>(boxes.size()), static_cast<Eigen::Index>(models.size()));
  for (size_t first = 0; first < boxes.size(); first += kBatch) {
    const size_t count = std::min(kBatch, boxes.size() - first);
    const std::vector<Box> batch(boxes.begin() + static_cast<std::ptrdiff_t>(first),
                                 boxes.begin() + static_cast<std::ptrdiff_t>(first + count));
    scores.middleRows(static_cast<Eigen::Index>(first), static_cast<Eigen::Index>(count)) =
        detector::scoreWindows(extractor, map, batch, models);
  }
  return scores;
}

}  // namespace

WindowShape fhogWindows(const features::TemplateGeometry& geometry) {
  return {static_cast<double>(geometry.cols), static_cast<double>(geometry.rows), 4, 5};
}

WindowShape minifvWindows(double aspect) {
  if (!(aspect > 0) || !std::isfinite(aspect)) {
    throw std::invalid_argument("window aspect must be a positive number, got " + std::to_string(aspect));
  }
  return {kMinifvCellsHigh * aspect, kMinifvCellsHigh, kMinifvMinHeight / kMinifvCellsHigh, 5};
}

std::vector<Box> windowGrid(int width, int height, const WindowShape& shape) {
  std::vector<Box> boxes;
  for (double cell = shape.min_cell;; cell *= std::pow(2.0, 1.0 / shape.per_octave)) {
    const double w = shape.width_cells * cell, h = shape.height_cells * cell;
    if (w > width + cell || h > height + cell) break;
    for (double y = std::min(0.0, (height - h) / 2); y + h <= height + cell / 2; y += cell) {
      for (double x = std::min(0.0, (width - w) / 2); x + w <= width + cell / 2; x += cell) {
        boxes.push_back({x, y, w, h});
      }
    }
  }
  return boxes;
}

cv::Mat readImage(const std::string& path) {
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) throw InputError(path, 0, "cannot read the image");
  return image;
}

namespace {

// The images' feature maps and the candidate negative windows of each,
// computed once for every round.
struct TrainingSet {
  std::vector<FeatureMap> maps;
  std::vector<std::vector<Box>> candidates;
  int positives = 0;
};

// A negative sample: (image, candidate window) indices.
using NegativeSample = std::pair<int, int>;

TrainingSet prepareImages(const features::FeatureExtractor& extractor, const std::vector<TrainingImage>& images,
                          const TrainingParams& params) {
  TrainingSet set;
  for (const TrainingImage& t : images) {
    cv::Mat image = readImage(t.path);
    if (t.flip) cv::flip(image, image, 1);
    set.maps.push_back(extractor.computeMap(image));
    // Negatives come from every window away from labelled objects; a UIUC
    // positive crop (positives but nothing to avoid) gives none.
    std::vector<Box> grid;
    if (t.positives.empty() || !t.avoid.empty()) {
      for (const Box& b : windowGrid(image.cols, image.rows, params.windows)) {
        bool clear = true;
        for (const Box& a : t.avoid) clear = clear && iou(a, b) < 0.3;
        if (clear) grid.push_back(b);
      }
    }
    set.candidates.push_back(std::move(grid));
    set.positives += static_cast<int>(t.positives.size());
  }
  return set;
}

// Up to random_negatives_per_image distinct candidates of every image, from
// one seeded stream per image.
std::vector<NegativeSample> randomNegatives(const TrainingSet& set, const TrainingParams& params,
                                            std::set<NegativeSample>& taken) {
  std::vector<NegativeSample> negatives;
  for (size_t i = 0; i < set.candidates.size(); ++i) {
    Rng rng = Rng::forStream(params.seed, i, 0);
    for (int k = 0; k < params.random_negatives_per_image && !set.candidates[i].empty(); ++k) {
      const NegativeSample pick{static_cast<int>(i), static_cast<int>(rng.below(set.candidates[i].size()))};
      if (taken.insert(pick).second) negatives.push_back(pick);
    }
  }
  return negatives;
}

DescriptorMatrix poolPositives(const features::FeatureExtractor& extractor, const std::vector<TrainingImage>& images,
                               const TrainingSet& set, const TrainingParams& params) {
  DescriptorMatrix descriptors(set.positives, extractor.dimension(params.geometry));
  int row = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    if (images[i].positives.empty()) continue;
    const DescriptorMatrix d = extractor.pool(set.maps[i], images[i].positives, params.geometry);
    descriptors.middleRows(row, d.rows()) = d;
    row += static_cast<int>(d.rows());
  }
  return descriptors;
}

// Hard-negative mining: adds the highest-scoring windows of every image that
// `model` gets wrong by more than the margin, and not taken yet. Returns how
// many it added.
size_t mineHardNegatives(const features::FeatureExtractor& extractor, const TrainingSet& set,
                         const detector::LinearModel& model, const TrainingParams& params,
                         std::set<NegativeSample>& taken, std::vector<NegativeSample>& negatives) {
  size_t added = 0;
  for (size_t i = 0; i < set.candidates.size(); ++i) {
    if (set.candidates[i].empty()) continue;
    const detector::ScoreMatrix s = scoreInBatches(extractor, set.maps[i], set.candidates[i], {&model});
    std::vector<std::pair<float, int>> hard;
    for (Eigen::Index k = 0; k < s.rows(); ++k) {
      if (s(k, 0) > params.hard_margin && !taken.count({static_cast<int>(i), static_cast<int>(k)})) {
        hard.emplace_back(-s(k, 0), static_cast<int>(k));
      }
    }
    std::sort(hard.begin(), hard.end());
    for (size_t h = 0; h < hard.size() && h < static_cast<size_t>(params.hard_negatives_per_image); ++h) {
      taken.insert({static_cast<int>(i), hard[h].second});
      negatives.emplace_back(static_cast<int>(i), hard[h].second);
      ++added;
    }
  }
  return added;
}

// The design matrix of one round: the positives' rows, then the negatives',
// pooled image by image.
DescriptorMatrix sampleMatrix(const features::FeatureExtractor& extractor, const TrainingSet& set,
                              const DescriptorMatrix& positives, const std::vector<NegativeSample>& negatives,
                              const TrainingParams& params) {
  const int first_negative = static_cast<int>(positives.rows());
  DescriptorMatrix x(first_negative + static_cast<int>(negatives.size()), positives.cols());
  x.topRows(first_negative) = positives;
  std::map<int, std::vector<std::pair<int, int>>> by_image;  // image -> (candidate, row)
  for (size_t n = 0; n < negatives.size(); ++n) {
    by_image[negatives[n].first].emplace_back(negatives[n].second, first_negative + static_cast<int>(n));
  }
  for (const auto& [image, list] : by_image) {
    std::vector<Box> boxes;
    for (const auto& [candidate, row] : list) {
      boxes.push_back(set.candidates[static_cast<size_t>(image)][static_cast<size_t>(candidate)]);
    }
    const DescriptorMatrix d = extractor.pool(set.maps[static_cast<size_t>(image)], boxes, params.geometry);
    for (size_t k = 0; k < list.size(); ++k) x.row(list[k].second) = d.row(static_cast<Eigen::Index>(k));
  }
  return x;
}

}  // namespace

detector::LinearModel trainLinearModel(const features::FeatureExtractor& extractor,
                                       const std::vector<TrainingImage>& images, const TrainingParams& params) {
  const TrainingSet set = prepareImages(extractor, images, params);
  if (set.positives == 0) throw std::invalid_argument("training: no positive boxes");

  // Samples: positives, then random negatives, then mined ones.
  std::set<NegativeSample> taken;
  std::vector<NegativeSample> negatives = randomNegatives(set, params, taken);
  const DescriptorMatrix positive_descriptors = poolPositives(extractor, images, set, params);
  detector::LinearModel model;
  model.feature_kind = extractor.kind();
  model.geometry = params.geometry;
  for (int round = 0; round <= params.rounds; ++round) {
    if (round > 0) {
      const size_t added = mineHardNegatives(extractor, set, model, params, taken, negatives);
      std::printf("round %d: %zu hard negatives added\n", round, added);
      if (added == 0) break;
    }
    const DescriptorMatrix x = sampleMatrix(extractor, set, positive_descriptors, negatives, params);
    std::vector<bool> labels(static_cast<size_t>(x.rows()), false);
    std::fill(labels.begin(), labels.begin() + set.positives, true);
    const auto start = std::chrono::steady_clock::now();
    const detector::LogisticRegressionResult r = detector::trainLogisticRegression(
        x, labels, params.regression, round > 0 ? &model.weights : nullptr, round > 0 ? model.bias : 0.0);
    model.weights = r.weights;
    model.bias = r.bias;
    std::printf("round %d: %d positives, %zu negatives, %d L-BFGS iterations, objective %.3f, %.1f s\n", round,
                set.positives, negatives.size(), r.iterations, r.objective,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return model;
}

std::string windowAspectText(double aspect) {
  std::ostringstream text;
  text.precision(17);
  text << kAspectKey << aspect;
  return text.str();
}

double windowAspect(const CategoryModel& model, std::optional<double> override) {
  if (override) return *override;
  const size_t at = model.source.rfind(kAspectKey);
  if (at != std::string::npos) {
    std::istringstream text(model.source.substr(at + kAspectKey.size()));
    double aspect = 0;
    if (text >> aspect && aspect > 0 && std::isfinite(aspect)) return aspect;
  }
  throw std::invalid_argument("model '" + model.category + "' (" + model.feature_kind + "): its source text has no '" +
                              kAspectKey + "<width/height>' for the detection windows; give --window-aspect");
}

std::vector<Detection> detect(const features::FeatureExtractor& extractor, const FeatureMap& map,
                              const CategoryModel& model, const WindowShape& windows, double max_outside_fraction) {
  detector::SlidingWindowParams params;
  params.max_outside_fraction = max_outside_fraction;
  params.score_threshold = -1e9;  // AP needs the whole ranking
  params.max_detections = 300;
  if (model.feature_kind == "fhog") return detector::detectSlidingWindow(map, model, params);
  const std::vector<Box> grid = windowGrid(map.image_width, map.image_height, windows);
  std::vector<const detector::LinearModel*> components;
  for (const detector::LinearModel& m : model.components) components.push_back(&m);
  const detector::ScoreMatrix s = scoreInBatches(extractor, map, grid, components);
  std::vector<Box> boxes;
  std::vector<double> scores, log_odds;
  std::vector<int> component_of;
  for (size_t c = 0; c < components.size(); ++c) {
    const detector::LinearModel& m = *components[c];
    for (size_t i = 0; i < grid.size(); ++i) {
      boxes.push_back(clip(grid[i], map.image_width, map.image_height));
      scores.push_back(s(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)));
      log_odds.push_back(m.calibration ? m.calibration->a * scores.back() + m.calibration->b : scores.back());
      component_of.push_back(static_cast<int>(c));
    }
  }
  std::vector<Detection> out;
  for (const int k : nonMaximumSuppression(boxes, log_odds, params.nms_iou, params.max_detections)) {
    out.push_back({boxes[k], scores[k], log_odds[k], component_of[k]});
  }
  return out;
}

}  // namespace odamot::pretrain
