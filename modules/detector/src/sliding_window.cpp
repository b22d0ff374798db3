#include "odamot/detector/sliding_window.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "odamot/features/dense_scoring.hpp"
#include "odamot/features/fhog.hpp"

namespace odamot::detector {
namespace {

struct Candidate {
  float score;
  float log_odds;
  int component;
  Box box;
};

int cellsOutside(int first, int length, int grid) { return std::max(0, -first) + std::max(0, first + length - grid); }

}  // namespace

SlidingWindowParams SlidingWindowParams::fromConfig(const ConfigSection& section) {
  SlidingWindowParams p;
  section.read("score_threshold", p.score_threshold, Range<double>{-1e6, 1e6});
  section.read("nms_iou", p.nms_iou, Range<double>{0.0, 1.0});
  section.read("max_detections", p.max_detections, Range<int>{1, 1000000});
  section.read("max_candidates_per_level", p.max_candidates_per_level, Range<int>{1, 10000000});
  section.read("max_outside_fraction", p.max_outside_fraction, Range<double>{0.0, 1.0});
  section.finish();
  return p;
}

std::vector<Detection> detectSlidingWindow(const features::FeatureMap& map, const CategoryModel& model,
                                           const SlidingWindowParams& params) {
  if (model.feature_kind != "fhog" || map.kind != "fhog") {
    throw std::invalid_argument("detectSlidingWindow: needs an fhog model and map, got model '" + model.feature_kind +
                                "' and map '" + map.kind + "'");
  }
  const std::vector<features::GridFilter> filters = gridFilters(model);
  int max_rows = 0, max_cols = 0;
  for (const LinearModel& c : model.components) {
    max_rows = std::max(max_rows, c.geometry.rows);
    max_cols = std::max(max_cols, c.geometry.cols);
  }
  const int pad_rows = static_cast<int>(std::floor(params.max_outside_fraction * max_rows));
  const int pad_cols = static_cast<int>(std::floor(params.max_outside_fraction * max_cols));

  std::vector<Candidate> candidates;
  for (const features::FeatureLevel& level : map.levels) {
    const std::vector<features::DenseScores> dense = features::scoreDense(level, filters, pad_rows, pad_cols);
    std::vector<Candidate> here;
    for (size_t c = 0; c < dense.size(); ++c) {
      const features::DenseScores& s = dense[c];
      const features::TemplateGeometry& g = filters[c].geometry;
      for (int i = 0; i < s.scores.rows; ++i) {
        if (cellsOutside(i - pad_rows, g.rows, level.rows) > params.max_outside_fraction * g.rows) continue;
        const float* row = s.scores.ptr<float>(i);
        for (int j = 0; j < s.scores.cols; ++j) {
          if (row[j] < params.score_threshold) continue;
          if (cellsOutside(j - pad_cols, g.cols, level.cols) > params.max_outside_fraction * g.cols) continue;
          const std::optional<Calibration>& cal = model.components[c].calibration;
          const float log_odds = cal ? static_cast<float>(cal->a * row[j] + cal->b) : row[j];
          here.push_back({row[j], log_odds, static_cast<int>(c), s.placementBox(i, j)});
        }
      }
    }
    const auto better = [](const Candidate& a, const Candidate& b) {
      return a.log_odds != b.log_odds ? a.log_odds > b.log_odds : a.component < b.component;
    };
    if (static_cast<int>(here.size()) > params.max_candidates_per_level) {
      std::nth_element(here.begin(), here.begin() + params.max_candidates_per_level, here.end(), better);
      here.resize(static_cast<size_t>(params.max_candidates_per_level));
    }
    candidates.insert(candidates.end(), here.begin(), here.end());
  }

  std::vector<Box> boxes;
  std::vector<double> scores;
  boxes.reserve(candidates.size());
  scores.reserve(candidates.size());
  for (const Candidate& c : candidates) {
    boxes.push_back(clip(c.box, map.image_width, map.image_height));
    scores.push_back(c.log_odds);
  }
  std::vector<Detection> out;
  for (const int k : nonMaximumSuppression(boxes, scores, params.nms_iou, params.max_detections)) {
    if (boxes[k].area() <= 0) continue;
    out.push_back({boxes[k], candidates[k].score, scores[k], candidates[k].component});
  }
  return out;
}

}  // namespace odamot::detector
