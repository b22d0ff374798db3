#pragma once

// Linear detectors over pooled window descriptors (paper §3.1: a logistic
// regression / linear SVM score w . phi(x) + b per window).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "odamot/features/dense_scoring.hpp"
#include "odamot/features/extractor.hpp"

namespace odamot::detector {

// Platt scaling: probability = sigmoid(a * score + b). DPM scores are SVM
// margins; this maps them to the probabilities the tracker multiplies (the
// paper's detector, §3.1, is P(x | z; w) = sigma(w . phi(x)), unnumbered).
struct Calibration {
  double a = 1;
  double b = 0;
  double probability(double score) const;
};

double sigmoid(double x);

struct LinearModel {
  std::string feature_kind;             // "fhog", "minifv" or "cnn"
  features::TemplateGeometry geometry;  // 0 x 0 for features without a grid
  Eigen::VectorXd weights;              // layout of the feature's pooled descriptor
  double bias = 0;
  // Absent: probability = sigmoid(score) (a logistic-regression model).
  std::optional<Calibration> calibration;

  double score(const Eigen::Ref<const Eigen::RowVectorXf>& descriptor) const;
  double probability(double score) const;
};

// A category detector: one linear model per component (aspect ratio), e.g.
// the 6 root filters of the DPM car or the 2 of INRIA person.
//
// How targets use components: a target starts from the component that
// detected it, keeps that component's geometry for its whole life, and the
// learner warm-starts its model from that component (paper §3.2 warm start).
// The category score of a window for that target is the same component's
// score, so one pooled descriptor per geometry serves the category and all
// its targets (see ModelStack). New detections take the max over components.
struct CategoryModel {
  std::string category;  // "car", "pedestrian", ...
  std::string feature_kind;
  // Fingerprint of the feature extractor's parameters the weights need, or 0
  // when any parameters of the kind fit (fhog cells do not depend on the
  // pyramid settings).
  uint64_t feature_params_hash = 0;
  std::string source;  // provenance, e.g. the imported file
  std::vector<LinearModel> components;

  // Throws std::invalid_argument naming the component for an empty model, a
  // component of another feature kind, a weight count that does not match
  // `dimension(geometry)`, or a non-finite weight.
  void validate(const features::FeaturePooler& pooler) const;
};

// The components as dense-scoring filters (features::scoreDense), in order.
std::vector<features::GridFilter> gridFilters(const CategoryModel& model);

}  // namespace odamot::detector
