#include "odamot/detector/linear_model.hpp"

#include <cmath>
#include <stdexcept>

#include "odamot/common/fingerprint.hpp"

namespace odamot::detector {

double sigmoid(double x) {
  // Written for both signs so that exp never overflows.
  if (x >= 0) return 1.0 / (1.0 + std::exp(-x));
  const double e = std::exp(x);
  return e / (1.0 + e);
}

double Calibration::probability(double score) const { return sigmoid(a * score + b); }

double LinearModel::score(const Eigen::Ref<const Eigen::RowVectorXf>& descriptor) const {
  if (descriptor.size() != weights.size()) {
    throw std::invalid_argument("LinearModel::score: descriptor has " + std::to_string(descriptor.size()) +
                                " values, the model " + std::to_string(weights.size()));
  }
  return descriptor.cast<double>().dot(weights) + bias;
}

double LinearModel::probability(double s) const { return calibration ? calibration->probability(s) : sigmoid(s); }

void CategoryModel::validate(const features::FeaturePooler& pooler) const {
  const std::string name = "model '" + category + "'";
  if (components.empty()) throw std::invalid_argument(name + " has no components");
  if (feature_kind != pooler.kind()) {
    throw std::invalid_argument(name + " is for features '" + feature_kind + "', the extractor computes '" +
                                pooler.kind() + "'");
  }
  if (feature_params_hash != 0 && feature_params_hash != pooler.paramsHash()) {
    throw std::invalid_argument(name + " needs feature parameters with hash " + hashText(feature_params_hash) +
                                ", the extractor has " + hashText(pooler.paramsHash()));
  }
  for (size_t c = 0; c < components.size(); ++c) {
    const LinearModel& m = components[c];
    const std::string where = name + " component " + std::to_string(c);
    if (m.feature_kind != feature_kind) {
      throw std::invalid_argument(where + " is for features '" + m.feature_kind + "', not '" + feature_kind + "'");
    }
    const int dim = pooler.dimension(m.geometry);
    if (m.weights.size() != dim) {
      throw std::invalid_argument(where + " (" + std::to_string(m.geometry.rows) + "x" +
                                  std::to_string(m.geometry.cols) + " cells) has " + std::to_string(m.weights.size()) +
                                  " weights, the features need " + std::to_string(dim));
    }
    if (!m.weights.allFinite() || !std::isfinite(m.bias) ||
        (m.calibration && (!std::isfinite(m.calibration->a) || !std::isfinite(m.calibration->b)))) {
      throw std::invalid_argument(where + " has a non-finite weight, bias or calibration");
    }
  }
}

std::vector<features::GridFilter> gridFilters(const CategoryModel& model) {
  std::vector<features::GridFilter> filters;
  for (const LinearModel& c : model.components) {
    features::GridFilter f;
    f.geometry = c.geometry;
    f.weights.assign(c.weights.data(), c.weights.data() + c.weights.size());
    f.bias = static_cast<float>(c.bias);
    filters.push_back(std::move(f));
  }
  return filters;
}

}  // namespace odamot::detector
