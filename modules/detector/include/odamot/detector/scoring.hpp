#pragma once

// Batched scoring: all windows times all models in one matrix product.
//
// Each fhog component has its own template geometry, so windows are pooled
// once per geometry. A ModelStack holds every model of one geometry (a
// category component and all target models that came from it), so the
// tracker pools each geometry once and scores the category and all its
// targets in one product: scores = descriptors (N x D) * weights (D x M) + bias.

#include <vector>

#include <Eigen/Core>

#include "odamot/detector/linear_model.hpp"
#include "odamot/features/extractor.hpp"

namespace odamot::detector {

// N windows x M models.
using ScoreMatrix = Eigen::MatrixXf;

class ModelStack {
 public:
  ModelStack(std::string feature_kind, features::TemplateGeometry geometry, int dimension);

  // Appends a model as the next column; throws std::invalid_argument if its
  // kind, geometry or dimension differ from the stack's.
  int add(const LinearModel& model);
  // Replaces the weights of column `index` (e.g. after a learner update).
  void set(int index, const LinearModel& model);

  // descriptors: N x dimension, from pool() with this stack's geometry.
  ScoreMatrix score(const features::DescriptorMatrix& descriptors) const;

  int size() const { return static_cast<int>(bias_.size()); }
  int dimension() const { return dimension_; }
  const features::TemplateGeometry& geometry() const { return geometry_; }

 private:
  void check(const LinearModel& model) const;

  std::string feature_kind_;
  features::TemplateGeometry geometry_;
  int dimension_;
  Eigen::MatrixXf weights_;  // dimension x models
  Eigen::RowVectorXf bias_;  // one per model
};

// Scores of `boxes` under every model: pools once per distinct geometry and
// scores each geometry's models in one product. Column m is models[m].
ScoreMatrix scoreWindows(const features::FeaturePooler& pooler, const features::FeatureMap& map,
                         const std::vector<Box>& boxes, const std::vector<const LinearModel*>& models);

}  // namespace odamot::detector
