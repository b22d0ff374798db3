#include "odamot/detector/head_import.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace odamot::detector {

HeadImportParams HeadImportParams::fromConfig(const ConfigSection& s) {
  HeadImportParams p;
  s.read("coco_class", p.coco_class);
  s.read("score", p.score);
  if (p.score.size() != 3) {
    throw ConfigError(s.where("score") + ": expected [objectness weight, class weight, offset], got " +
                      std::to_string(p.score.size()) + " numbers");
  }
  s.read("rows", p.rows, Range<int>{1, 99});
  s.read("cols", p.cols, Range<int>{1, 99});
  if (p.rows % 2 == 0 || p.cols % 2 == 0) {
    throw ConfigError(s.where("rows") + ": the template needs odd rows and cols (a middle sample), got " +
                      std::to_string(p.rows) + "x" + std::to_string(p.cols));
  }
  s.finish();
  return p;
}

CategoryModel importYoloHeads(const features::DarknetModel& model, uint64_t feature_params_hash,
                              const std::string& category, const HeadImportParams& params) {
  if (params.score.size() != 3 || !std::isfinite(params.score[0]) || !std::isfinite(params.score[1]) ||
      !std::isfinite(params.score[2])) {
    throw std::invalid_argument("importYoloHeads: the score needs 3 finite numbers");
  }
  if (params.rows < 1 || params.cols < 1 || params.rows % 2 == 0 || params.cols % 2 == 0) {
    throw std::invalid_argument("importYoloHeads: the template needs odd rows and cols");
  }
  const int cls = model.classIndex(params.coco_class);
  CategoryModel out;
  out.category = category;
  out.feature_kind = "cnn";
  out.feature_params_hash = feature_params_hash;
  out.source = "Darknet heads of " + model.files.cfg + " (weights SHA-256 " + model.weights_sha256.substr(0, 12) +
               "...), class '" + params.coco_class + "'";
  const int middle = (params.rows / 2) * params.cols + params.cols / 2;
  for (size_t l = 0; l < model.heads.size(); ++l) {
    const features::YoloHead& head = model.heads[l];
    for (size_t a = 0; a < head.anchors.size(); ++a) {
      const int obj = head.row(static_cast<int>(a), features::kYoloObjectness);
      const int logit = head.row(static_cast<int>(a), features::kYoloFirstClass + cls);
      LinearModel c;
      c.feature_kind = "cnn";
      c.geometry = {params.rows, params.cols, static_cast<int>(l)};
      c.weights = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(params.rows) * params.cols * head.channels);
      c.weights.segment(static_cast<Eigen::Index>(middle) * head.channels, head.channels) =
          params.score[0] * head.weights.row(obj).transpose().cast<double>() +
          params.score[1] * head.weights.row(logit).transpose().cast<double>();
      c.bias = params.score[0] * head.bias(obj) + params.score[1] * head.bias(logit) + params.score[2];
      out.components.push_back(std::move(c));
    }
  }
  return out;
}

HeadScoreFit::HeadScoreFit(const features::DarknetModel& model, const std::string& coco_class)
    : model_(model), class_index_(model.classIndex(coco_class)) {}

void HeadScoreFit::add(const features::FeatureMap& map) {
  if (map.kind != "cnn" || map.levels.size() != model_.heads.size()) {
    throw std::invalid_argument("HeadScoreFit: expected a cnn map with " + std::to_string(model_.heads.size()) +
                                " levels");
  }
  for (size_t l = 0; l < map.levels.size(); ++l) {
    const features::YoloHead& head = model_.heads[l];
    const features::FeatureLevel& level = map.levels[l];
    if (level.channels != head.channels) throw std::invalid_argument("HeadScoreFit: a level of another network");
    const size_t cells = static_cast<size_t>(level.rows) * level.cols;
    for (size_t cell = 0; cell < cells; ++cell) {
      const Eigen::Map<const Eigen::VectorXf> x(&level.data[cell * level.channels], level.channels);
      for (int a = 0; a < static_cast<int>(head.anchors.size()); ++a) {
        const int obj = head.row(a, features::kYoloObjectness);
        const int cls = head.row(a, features::kYoloFirstClass + class_index_);
        logits_.push_back(
            {head.weights.row(obj).dot(x) + head.bias(obj), head.weights.row(cls).dot(x) + head.bias(cls)});
      }
    }
  }
}

std::array<double, 3> HeadScoreFit::fit() const {
  if (logits_.empty()) throw std::invalid_argument("HeadScoreFit: no samples");
  Eigen::Vector3d w(1, 1, 0);
  for (int iteration = 0; iteration < 50; ++iteration) {
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
    Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
    for (const auto& [o, c] : logits_) {
      const Eigen::Vector3d x(o, c, 1);
      const double target = sigmoid(o) * sigmoid(c), p = sigmoid(w.dot(x));
      gradient += (p - target) * x;
      hessian += p * (1 - p) * x * x.transpose();
    }
    const Eigen::Vector3d step = hessian.ldlt().solve(gradient);
    w -= step;
    if (step.norm() < 1e-10) break;
  }
  return {w(0), w(1), w(2)};
}

}  // namespace odamot::detector
