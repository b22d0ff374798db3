#include "odamot/proposals/dense_windows.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include <opencv2/imgproc.hpp>

#include "odamot/common/random.hpp"

namespace odamot::proposals {

void LinearFilter::validate() const {
  if (rows < 1 || cols < 1 || channels < 1) {
    throw std::invalid_argument("linear filter: size must be positive, got " + std::to_string(rows) + "x" +
                                std::to_string(cols) + "x" + std::to_string(channels));
  }
  const size_t expected = static_cast<size_t>(rows) * cols * channels;
  if (weights.size() != expected) {
    throw std::invalid_argument("linear filter: " + std::to_string(rows) + "x" + std::to_string(cols) + "x" +
                                std::to_string(channels) + " needs " + std::to_string(expected) + " weights, got " +
                                std::to_string(weights.size()));
  }
  if (!std::isfinite(bias)) throw std::invalid_argument("linear filter: bias is not finite");
  for (size_t i = 0; i < weights.size(); ++i) {
    if (!std::isfinite(weights[i])) {
      throw std::invalid_argument("linear filter: weight " + std::to_string(i) + " is not finite");
    }
  }
}

std::vector<cv::Mat> correlateFilters(const features::FeatureLevel& level, const std::vector<LinearFilter>& filters) {
  const size_t cells = static_cast<size_t>(level.rows) * level.cols;
  if (level.rows < 0 || level.cols < 0 || level.channels < 1 || level.data.size() != cells * level.channels) {
    throw std::invalid_argument("correlateFilters: level of " + std::to_string(level.rows) + "x" +
                                std::to_string(level.cols) + "x" + std::to_string(level.channels) + " holds " +
                                std::to_string(level.data.size()) + " values");
  }
  for (size_t f = 0; f < filters.size(); ++f) {
    if (filters[f].channels != level.channels) {
      throw std::invalid_argument("correlateFilters: filter " + std::to_string(f) + " has " +
                                  std::to_string(filters[f].channels) + " channels, the feature level " +
                                  std::to_string(level.channels));
    }
  }
  std::vector<cv::Mat> scores(filters.size());
  const bool any_fits = std::any_of(filters.begin(), filters.end(), [&](const LinearFilter& f) {
    return f.rows <= level.rows && f.cols <= level.cols;
  });
  if (!any_fits) return scores;

  // Channel planes once per level; filter2D correlates (no kernel flip) and
  // with anchor (0, 0) its output at (r, c) is the placement at (r, c).
  const cv::Mat interleaved(level.rows, level.cols, CV_32FC(level.channels), const_cast<float*>(level.data.data()));
  std::vector<cv::Mat> planes;
  cv::split(interleaved, planes);
  cv::Mat response, kernel;
  for (size_t f = 0; f < filters.size(); ++f) {
    const LinearFilter& filter = filters[f];
    if (filter.rows > level.rows || filter.cols > level.cols) continue;
    const cv::Rect valid(0, 0, level.cols - filter.cols + 1, level.rows - filter.rows + 1);
    cv::Mat sum(valid.size(), CV_32F, cv::Scalar(filter.bias));
    kernel.create(filter.rows, filter.cols, CV_32F);
    for (int k = 0; k < level.channels; ++k) {
      float* kp = kernel.ptr<float>();
      for (int i = 0; i < filter.rows * filter.cols; ++i) kp[i] = filter.weights[static_cast<size_t>(i) * level.channels + k];
      cv::filter2D(planes[k], response, CV_32F, kernel, cv::Point(0, 0), 0, cv::BORDER_CONSTANT);
      sum += response(valid);
    }
    scores[f] = sum;
  }
  return scores;
}

Box placementBox(const features::FeatureLevel& level, int row, int col, int filter_rows, int filter_cols) {
  const double s = level.cell_size;
  return Box{col * s, row * s, filter_cols * s, filter_rows * s};
}

DenseWindowParams DenseWindowParams::fromConfig(const ConfigSection& s) {
  DenseWindowParams p;
  s.read("top_k", p.top_k, Range<int>{1, 100000});
  s.read("nms_iou", p.nms_iou, Range<double>{0.0, 1.0});
  s.read("sample_ratio", p.sample_ratio, Range<double>{0.0, 100.0});
  s.read("seed", p.seed, Range<int>{0, 2147483647});
  s.finish();
  return p;
}

void DenseWindowParams::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw ConfigError("dense windows: " + what);
  };
  require(top_k >= 1, "top_k must be >= 1, got " + std::to_string(top_k));
  require(nms_iou >= 0 && nms_iou <= 1, "nms_iou must be in [0, 1], got " + std::to_string(nms_iou));
  require(sample_ratio >= 0 && std::isfinite(sample_ratio), "sample_ratio must be >= 0");
  require(seed >= 0, "seed must be >= 0");
}

namespace {

void validateFilters(const std::vector<LinearFilter>& filters) {
  if (filters.empty()) throw std::invalid_argument("dense windows: no filters (the category model's are needed)");
  for (size_t i = 0; i < filters.size(); ++i) {
    try {
      filters[i].validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("dense windows: filter " + std::to_string(i) + ": " + e.what());
    }
  }
}

// One placement of one filter on one level.
struct Placement {
  float score;
  int level;
  int filter;
  int row;
  int col;
};

uint64_t placementKey(const Placement& p) {
  return (static_cast<uint64_t>(p.level) << 48) ^ (static_cast<uint64_t>(p.filter) << 40) ^
         (static_cast<uint64_t>(p.row) << 20) ^ static_cast<uint64_t>(p.col);
}

}  // namespace

DenseWindowProposals::DenseWindowProposals(const DenseWindowParams& params, std::vector<LinearFilter> filters)
    : params_(params) {
  params_.validate();
  setFilters(std::move(filters));
}

void DenseWindowProposals::setFilters(std::vector<LinearFilter> filters) {
  validateFilters(filters);
  filters_ = std::move(filters);
}

std::vector<Proposal> DenseWindowProposals::propose(const ProposalInput& input) const {
  if (!input.feature_map) throw std::invalid_argument("dense windows: no feature map in the input");
  const features::FeatureMap& map = *input.feature_map;

  std::vector<std::vector<cv::Mat>> score_maps;
  score_maps.reserve(map.levels.size());
  std::vector<Placement> all;
  for (size_t l = 0; l < map.levels.size(); ++l) {
    score_maps.push_back(correlateFilters(map.levels[l], filters_));
    for (size_t f = 0; f < filters_.size(); ++f) {
      const cv::Mat& s = score_maps.back()[f];
      for (int r = 0; r < s.rows; ++r) {
        const float* row = s.ptr<float>(r);
        for (int c = 0; c < s.cols; ++c) {
          all.push_back({row[c], static_cast<int>(l), static_cast<int>(f), r, c});
        }
      }
    }
  }

  // Greedy NMS in score order; ties keep enumeration order (level, filter,
  // row, col) so results do not depend on the sort implementation.
  std::vector<int> order(all.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return all[a].score > all[b].score; });
  auto boxOf = [&](const Placement& p) {
    const LinearFilter& f = filters_[p.filter];
    return placementBox(map.levels[p.level], p.row, p.col, f.rows, f.cols);
  };
  // An IoU above t needs an area ratio in [t, 1/t]: kept boxes are binned by
  // log-area so each candidate is compared only with bins that can overlap it.
  const double t = std::max(params_.nms_iou, 1e-6);
  const double bin_width = std::max(std::log(1.0 / t), 1e-3);
  std::vector<std::vector<Box>> bins;
  auto binOf = [&](const Box& b) { return static_cast<int>(std::floor(std::log(std::max(b.area(), 1e-9)) / bin_width)); };
  int bin_base = 0;
  bool bins_started = false;

  std::vector<Proposal> out;
  std::unordered_set<uint64_t> taken;
  for (int i : order) {
    if (static_cast<int>(out.size()) >= params_.top_k) break;
    const Placement& p = all[i];
    const Box box = boxOf(p);
    const int bin = binOf(box);
    if (!bins_started) {
      bin_base = bin - 64;
      bins.assign(128, {});
      bins_started = true;
    }
    const int index = std::clamp(bin - bin_base, 1, static_cast<int>(bins.size()) - 2);
    bool suppressed = false;
    for (int b = index - 1; b <= index + 1 && !suppressed; ++b) {
      for (const Box& k : bins[b]) {
        if (iou(box, k) > params_.nms_iou) {
          suppressed = true;
          break;
        }
      }
    }
    if (suppressed) continue;
    bins[index].push_back(box);
    taken.insert(placementKey(p));
    out.push_back({box, p.score, p.filter, false});
  }

  // Negatives: uniform over levels (scales) that hold a placement, then over
  // the filters that fit there, then over positions.
  const int samples = static_cast<int>(std::lround(params_.sample_ratio * params_.top_k));
  std::vector<int> usable_levels;
  for (size_t l = 0; l < score_maps.size(); ++l) {
    if (std::any_of(score_maps[l].begin(), score_maps[l].end(), [](const cv::Mat& m) { return !m.empty(); })) {
      usable_levels.push_back(static_cast<int>(l));
    }
  }
  if (samples == 0 || usable_levels.empty()) return out;
  const size_t placements = all.size();
  const int wanted = static_cast<int>(std::min<size_t>(samples, placements - std::min(placements, taken.size())));
  Rng rng = Rng::forStream(static_cast<uint64_t>(params_.seed), input.frame);
  int drawn = 0;
  for (int attempt = 0; drawn < wanted && attempt < 20 * wanted + 100; ++attempt) {
    const int l = usable_levels[rng.below(usable_levels.size())];
    std::vector<int> fitting;
    for (size_t f = 0; f < filters_.size(); ++f) {
      if (!score_maps[l][f].empty()) fitting.push_back(static_cast<int>(f));
    }
    const int f = fitting[rng.below(fitting.size())];
    const cv::Mat& s = score_maps[l][f];
    const int r = static_cast<int>(rng.below(s.rows));
    const int c = static_cast<int>(rng.below(s.cols));
    const Placement p{s.at<float>(r, c), l, f, r, c};
    if (!taken.insert(placementKey(p)).second) continue;
    out.push_back({boxOf(p), p.score, f, true});
    ++drawn;
  }
  return out;
}

}  // namespace odamot::proposals
