#include "odamot/tracking/linear_appearance_scorer.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "odamot/detector/scoring.hpp"

namespace odamot::tracking {

std::vector<Box> AppearanceScorer::decodedBoxes(const std::vector<Box>& boxes, int) const {
  return std::vector<Box>(boxes.size());
}

Box headBoxAt(const features::YoloHead& head, const features::FeatureLevel& level, int anchor, double x, double y) {
  const double col = std::floor(x / level.cell_size), row = std::floor(y / level.cell_size);
  if (!(col >= 0 && col < level.cols && row >= 0 && row < level.rows)) return {};
  const Eigen::Map<const Eigen::VectorXf> cell(
      &level.data[(static_cast<std::size_t>(row) * level.cols + static_cast<std::size_t>(col)) * level.channels],
      level.channels);
  auto entry = [&](int e) {
    const int r = head.row(anchor, e);
    return static_cast<double>(head.weights.row(r).transpose().dot(cell) + head.bias(r));
  };
  return features::decodeYoloBox(head, level, anchor, static_cast<int>(row), static_cast<int>(col),
                                 entry(features::kYoloTx), entry(features::kYoloTy), entry(features::kYoloTw),
                                 entry(features::kYoloTh));
}

LinearAppearanceScorer::LinearAppearanceScorer(const features::FeaturePooler& pooler, const features::FeatureMap& map,
                                               const AppearanceModels& models,
                                               const std::vector<features::YoloHead>* heads)
    : pooler_(pooler), map_(map), models_(models), heads_(heads) {
  if (models_.category.empty()) throw std::invalid_argument("LinearAppearanceScorer: no category model");
}

std::vector<CategoryScore> LinearAppearanceScorer::scoreCategory(const std::vector<Box>& boxes,
                                                                 const std::vector<int>& own) const {
  if (!own.empty() && own.size() != boxes.size()) {
    throw std::invalid_argument("LinearAppearanceScorer: " + std::to_string(own.size()) + " components for " +
                                std::to_string(boxes.size()) + " boxes");
  }
  std::vector<const detector::LinearModel*> components;
  for (const auto& c : models_.category) components.push_back(&c);
  const detector::ScoreMatrix scores = detector::scoreWindows(pooler_, map_, boxes, components);
  std::vector<CategoryScore> out(boxes.size());
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    const auto row = static_cast<Eigen::Index>(b);
    const int c = own.empty() ? -1 : own[b];
    if (c >= static_cast<int>(components.size())) {
      throw std::invalid_argument("LinearAppearanceScorer: box " + std::to_string(b) + " has component " +
                                  std::to_string(c) + " of " + std::to_string(components.size()));
    }
    if (c >= 0) {
      out[b] = {components[c]->probability(scores(row, c)), c};
      continue;
    }
    for (std::size_t k = 0; k < components.size(); ++k) {
      const double p = components[k]->probability(scores(row, static_cast<Eigen::Index>(k)));
      if (k == 0 || p > out[b].probability) out[b] = {p, static_cast<int>(k)};
    }
  }
  return out;
}

std::vector<TargetScores> LinearAppearanceScorer::scoreTargets(const std::vector<ScoringRequest>& requests) const {
  for (std::size_t r = 0; r < requests.size(); ++r) {
    if (requests[r].component < 0 || requests[r].component >= static_cast<int>(models_.category.size())) {
      throw std::invalid_argument("LinearAppearanceScorer: target " + std::to_string(requests[r].target_id) +
                                  " has component " + std::to_string(requests[r].component) + " of " +
                                  std::to_string(models_.category.size()));
    }
  }
  // One batch per component: every box of every target of that component,
  // under the component and all those targets' models.
  std::vector<TargetScores> out(requests.size());
  for (std::size_t c = 0; c < models_.category.size(); ++c) {
    std::vector<Box> boxes;
    std::vector<const detector::LinearModel*> models{&models_.category[c]};
    std::vector<std::size_t> members;
    for (std::size_t r = 0; r < requests.size(); ++r) {
      if (requests[r].component != static_cast<int>(c)) continue;
      const auto it = models_.targets.find(requests[r].target_id);
      if (it == models_.targets.end()) {
        throw std::invalid_argument("LinearAppearanceScorer: no model for target " +
                                    std::to_string(requests[r].target_id));
      }
      members.push_back(r);
      models.push_back(&it->second);
      boxes.insert(boxes.end(), requests[r].boxes.begin(), requests[r].boxes.end());
    }
    if (members.empty()) continue;
    const detector::ScoreMatrix scores = detector::scoreWindows(pooler_, map_, boxes, models);
    Eigen::Index row = 0;
    for (std::size_t k = 0; k < members.size(); ++k) {
      const ScoringRequest& r = requests[members[k]];
      const Eigen::Index column = static_cast<Eigen::Index>(k + 1);
      TargetScores& s = out[members[k]];
      for (std::size_t b = 0; b < r.boxes.size(); ++b, ++row) {
        s.category.push_back(models[0]->probability(scores(row, 0)));
        s.target.push_back(models[k + 1]->probability(scores(row, column)));
      }
    }
  }
  return out;
}

std::vector<Box> LinearAppearanceScorer::decodedBoxes(const std::vector<Box>& boxes, int component) const {
  if (heads_ == nullptr) return AppearanceScorer::decodedBoxes(boxes, component);
  if (map_.levels.size() != heads_->size()) {
    throw std::invalid_argument("LinearAppearanceScorer: a map of " + std::to_string(map_.levels.size()) +
                                " levels for " + std::to_string(heads_->size()) + " heads");
  }
  int first = 0;
  for (std::size_t l = 0; l < heads_->size(); ++l) {
    const features::YoloHead& head = (*heads_)[l];
    const int anchors = static_cast<int>(head.anchors.size());
    if (component >= first && component < first + anchors) {
      const features::FeatureLevel& level = map_.levels[l];
      if (level.channels != head.channels) {
        throw std::invalid_argument("LinearAppearanceScorer: level " + std::to_string(l) + " has " +
                                    std::to_string(level.channels) + " channels, its head reads " +
                                    std::to_string(head.channels));
      }
      std::vector<Box> out;
      out.reserve(boxes.size());
      for (const Box& b : boxes) out.push_back(headBoxAt(head, level, component - first, b.cx(), b.cy()));
      return out;
    }
    first += anchors;
  }
  throw std::invalid_argument("LinearAppearanceScorer: component " + std::to_string(component) + " of " +
                              std::to_string(first) + " head anchors");
}

}  // namespace odamot::tracking
