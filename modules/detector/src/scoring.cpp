#include "odamot/detector/scoring.hpp"

#include <map>
#include <stdexcept>
#include <utility>

namespace odamot::detector {
namespace {

std::string geometryText(const features::TemplateGeometry& g) {
  return std::to_string(g.rows) + "x" + std::to_string(g.cols);
}

}  // namespace

ModelStack::ModelStack(std::string feature_kind, features::TemplateGeometry geometry, int dimension)
    : feature_kind_(std::move(feature_kind)), geometry_(geometry), dimension_(dimension), weights_(dimension, 0) {
  if (dimension <= 0) throw std::invalid_argument("ModelStack: dimension must be positive");
}

void ModelStack::check(const LinearModel& model) const {
  if (model.feature_kind != feature_kind_ || !(model.geometry == geometry_) || model.weights.size() != dimension_) {
    throw std::invalid_argument("ModelStack: a '" + model.feature_kind + "' model of geometry " +
                                geometryText(model.geometry) + " and " + std::to_string(model.weights.size()) +
                                " weights does not fit a stack of '" + feature_kind_ + "' " + geometryText(geometry_) +
                                " with " + std::to_string(dimension_));
  }
}

int ModelStack::add(const LinearModel& model) {
  check(model);
  const int index = size();
  weights_.conservativeResize(Eigen::NoChange, index + 1);
  bias_.conservativeResize(index + 1);
  set(index, model);
  return index;
}

void ModelStack::set(int index, const LinearModel& model) {
  check(model);
  if (index < 0 || index >= size()) throw std::out_of_range("ModelStack::set: no column " + std::to_string(index));
  weights_.col(index) = model.weights.cast<float>();
  bias_(index) = static_cast<float>(model.bias);
}

ScoreMatrix ModelStack::score(const features::DescriptorMatrix& descriptors) const {
  if (descriptors.cols() != dimension_) {
    throw std::invalid_argument("ModelStack::score: descriptors have " + std::to_string(descriptors.cols()) +
                                " columns, the models " + std::to_string(dimension_));
  }
  ScoreMatrix scores = descriptors * weights_;
  scores.rowwise() += bias_;
  return scores;
}

ScoreMatrix scoreWindows(const features::FeaturePooler& pooler, const features::FeatureMap& map,
                         const std::vector<Box>& boxes, const std::vector<const LinearModel*>& models) {
  // Group models by geometry, in order of first appearance (deterministic).
  std::vector<features::TemplateGeometry> geometries;
  std::vector<std::vector<int>> members;
  for (size_t m = 0; m < models.size(); ++m) {
    size_t g = 0;
    while (g < geometries.size() && !(geometries[g] == models[m]->geometry)) ++g;
    if (g == geometries.size()) {
      geometries.push_back(models[m]->geometry);
      members.emplace_back();
    }
    members[g].push_back(static_cast<int>(m));
  }
  ScoreMatrix scores(static_cast<Eigen::Index>(boxes.size()), static_cast<Eigen::Index>(models.size()));
  for (size_t g = 0; g < geometries.size(); ++g) {
    ModelStack stack(models[members[g].front()]->feature_kind, geometries[g], pooler.dimension(geometries[g]));
    for (const int m : members[g]) stack.add(*models[m]);
    const ScoreMatrix part = stack.score(pooler.pool(map, boxes, geometries[g]));
    for (size_t k = 0; k < members[g].size(); ++k) scores.col(members[g][k]) = part.col(static_cast<Eigen::Index>(k));
  }
  return scores;
}

}  // namespace odamot::detector
