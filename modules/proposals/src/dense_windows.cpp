#include "odamot/proposals/dense_windows.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include <opencv2/core/utility.hpp>

#include "odamot/common/random.hpp"
#include "odamot/features/fhog.hpp"

namespace odamot::proposals {

DenseWindowParams DenseWindowParams::fromConfig(const ConfigSection& s) {
  DenseWindowParams p;
  s.read("top_k", p.top_k, Range<int>{1, 100000});
  s.read("nms_iou", p.nms_iou, Range<double>{0.0, 1.0});
  s.read("sample_ratio", p.sample_ratio, Range<double>{0.0, 100.0});
  s.read("seed", p.seed, Range<int>{0, 2147483647});
  s.read("max_outside_fraction", p.max_outside_fraction, Range<double>{0.0, 1.0});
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
  require(max_outside_fraction >= 0 && max_outside_fraction <= 1, "max_outside_fraction must be in [0, 1]");
}

namespace {

void validateFilters(const std::vector<features::GridFilter>& filters) {
  if (filters.empty()) throw std::invalid_argument("dense windows: no filters (the category model's are needed)");
  for (size_t i = 0; i < filters.size(); ++i) {
    const features::GridFilter& f = filters[i];
    const auto expected =
        static_cast<size_t>(std::max(f.geometry.rows, 0)) * std::max(f.geometry.cols, 0) * features::kFhogChannels;
    if (f.geometry.rows < 1 || f.geometry.cols < 1 || f.weights.size() != expected) {
      throw std::invalid_argument("dense windows: filter " + std::to_string(i) + " of " +
                                  std::to_string(f.geometry.rows) + "x" + std::to_string(f.geometry.cols) +
                                  " fhog cells needs " + std::to_string(expected) + " weights, got " +
                                  std::to_string(f.weights.size()));
    }
    if (!std::isfinite(f.bias) ||
        !std::all_of(f.weights.begin(), f.weights.end(), [](float w) { return std::isfinite(w); })) {
      throw std::invalid_argument("dense windows: filter " + std::to_string(i) + " has a non-finite weight or bias");
    }
  }
}

int cellsOutside(int first, int length, int grid) { return std::max(0, -first) + std::max(0, first + length - grid); }

// One placement of one filter on one level, in enumeration order.
struct Placement {
  float score;
  int level;
  int filter;
  int row;
  int col;
};

uint64_t placementKey(int level, int filter, int row, int col) {
  return (static_cast<uint64_t>(level) << 48) ^ (static_cast<uint64_t>(filter) << 40) ^
         (static_cast<uint64_t>(row) << 20) ^ static_cast<uint64_t>(col);
}

// Greedy NMS that compares a candidate only with kept boxes that could
// overlap it by more than the threshold. IoU > t needs an area ratio above t,
// so kept boxes are binned by log-area with bins log(1/t) wide and only the
// candidate's bin and its two neighbours can hold such boxes. Within a bin,
// boxes have similar sizes, so each bin files its boxes in a grid of cells
// about one box wide: a box is listed in every cell it touches, and two boxes
// that intersect share a cell. The result is the same greedy NMS as comparing
// with every kept box (common's nonMaximumSuppression), in time about linear
// in the number of candidates even for thousands of kept windows.
class BinnedSuppressor {
 public:
  explicit BinnedSuppressor(double iou_threshold)
      : threshold_(iou_threshold), bin_width_(std::max(std::log(1.0 / std::max(iou_threshold, 1e-6)), 1e-3)) {}

  // Keeps `box` unless a kept box overlaps it by more than the threshold.
  bool tryKeep(const Box& box) {
    const int bin = static_cast<int>(std::floor(std::log(std::max(box.area(), 1e-9)) / bin_width_));
    if (bins_.empty()) {
      base_ = bin - kBins / 2;
      bins_.resize(kBins);
      for (int b = 0; b < kBins; ++b) {
        bins_[b].cell = std::max(1.0, std::sqrt(std::exp((b + base_ + 0.5) * bin_width_)));
      }
    }
    const int index = std::clamp(bin - base_, 1, kBins - 2);
    const Corners c{box.x, box.y, box.x2(), box.y2(), box.area()};
    for (int b = index - 1; b <= index + 1; ++b) {
      const Bin& grid = bins_[b];
      if (grid.cells.empty()) continue;
      bool suppressed = false;
      grid.forEachCell(c, [&](uint64_t key) {
        const auto it = grid.cells.find(key);
        if (it == grid.cells.end()) return false;
        for (const Corners& k : it->second) {
          if (overlapsMore(c, k)) return suppressed = true;
        }
        return false;
      });
      if (suppressed) return false;
    }
    Bin& home = bins_[index];
    home.forEachCell(c, [&](uint64_t key) {
      home.cells[key].push_back(c);
      return false;
    });
    return true;
  }

 private:
  struct Corners {
    double x1, y1, x2, y2, area;
  };
  struct Bin {
    double cell = 1;  // grid cell side, pixels
    std::unordered_map<uint64_t, std::vector<Corners>> cells;

    // Calls visit(key) for every cell `c` touches until visit returns true.
    template <class Visit>
    void forEachCell(const Corners& c, Visit visit) const {
      const auto first_col = static_cast<int64_t>(std::floor(c.x1 / cell));
      const auto last_col = static_cast<int64_t>(std::floor(c.x2 / cell));
      const auto first_row = static_cast<int64_t>(std::floor(c.y1 / cell));
      const auto last_row = static_cast<int64_t>(std::floor(c.y2 / cell));
      for (int64_t r = first_row; r <= last_row; ++r) {
        for (int64_t col = first_col; col <= last_col; ++col) {
          if (visit((static_cast<uint64_t>(r) << 32) ^ static_cast<uint32_t>(col))) return;
        }
      }
    }
  };

  // iou(a, b) > threshold, with an early exit on disjoint boxes.
  bool overlapsMore(const Corners& a, const Corners& b) const {
    const double w = std::min(a.x2, b.x2) - std::max(a.x1, b.x1);
    if (w <= 0) return false;
    const double h = std::min(a.y2, b.y2) - std::max(a.y1, b.y1);
    if (h <= 0) return false;
    const double inter = w * h;
    return inter > threshold_ * (a.area + b.area - inter);
  }

  static constexpr int kBins = 256;
  double threshold_;
  double bin_width_;
  int base_ = 0;
  std::vector<Bin> bins_;
};

// Every allowed placement of every filter on every level of a map, in
// (level, filter, row, col) order, with the dense scores it comes from.
struct Placements {
  std::vector<std::vector<features::DenseScores>> dense;  // by level, then filter
  std::vector<Placement> all;
  int image_width = 0;
  int image_height = 0;

  Box boxOf(const Placement& p) const {
    return clip(dense[p.level][p.filter].placementBox(p.row, p.col), image_width, image_height);
  }
};

// A placement may hang outside the level by up to `outside` of its filter's
// rows and columns (DPM's padding).
Placements allowedPlacements(const features::FeatureMap& map, const std::vector<features::GridFilter>& filters,
                             double outside) {
  int max_rows = 0, max_cols = 0;
  for (const auto& f : filters) {
    max_rows = std::max(max_rows, f.geometry.rows);
    max_cols = std::max(max_cols, f.geometry.cols);
  }
  const int pad_rows = static_cast<int>(std::floor(outside * max_rows));
  const int pad_cols = static_cast<int>(std::floor(outside * max_cols));
  Placements out;
  out.image_width = map.image_width;
  out.image_height = map.image_height;
  // Each level's scores depend on that level alone: the levels on OpenCV's
  // threads (runtime.opencv_threads), the placements then collected in level
  // order, so they do not depend on the thread count.
  out.dense.resize(map.levels.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(map.levels.size())), [&](const cv::Range& range) {
    for (int l = range.start; l < range.end; ++l) {
      out.dense[l] = features::scoreDense(map.levels[l], filters, pad_rows, pad_cols);
    }
  });
  for (size_t l = 0; l < map.levels.size(); ++l) {
    const features::FeatureLevel& level = map.levels[l];
    for (size_t f = 0; f < filters.size(); ++f) {
      const cv::Mat& s = out.dense[l][f].scores;
      const features::TemplateGeometry& g = filters[f].geometry;
      for (int r = 0; r < s.rows; ++r) {
        if (cellsOutside(r - pad_rows, g.rows, level.rows) > outside * g.rows) continue;
        const float* row = s.ptr<float>(r);
        for (int c = 0; c < s.cols; ++c) {
          if (cellsOutside(c - pad_cols, g.cols, level.cols) > outside * g.cols) continue;
          out.all.push_back({row[c], static_cast<int>(l), static_cast<int>(f), r, c});
        }
      }
    }
  }
  return out;
}

// The top_k best placements after greedy NMS in score order; ties keep
// enumeration order (a total order, so the result does not depend on the sort
// implementation). Only a prefix of the order is sorted at a time: NMS usually
// stops long before the end. The kept placements are added to `taken`.
std::vector<Proposal> bestPlacements(const Placements& placements, const DenseWindowParams& params,
                                     std::unordered_set<uint64_t>& taken) {
  const std::vector<Placement>& all = placements.all;
  std::vector<int> order(all.size());
  std::iota(order.begin(), order.end(), 0);
  const auto better = [&](int a, int b) { return all[a].score != all[b].score ? all[a].score > all[b].score : a < b; };
  BinnedSuppressor suppressor(params.nms_iou);
  std::vector<Proposal> out;
  const size_t chunk = std::max<size_t>(4096, 16 * static_cast<size_t>(params.top_k));
  for (size_t begin = 0; begin < order.size() && static_cast<int>(out.size()) < params.top_k; begin += chunk) {
    const auto first = order.begin() + static_cast<std::ptrdiff_t>(begin);
    const auto last = order.begin() + static_cast<std::ptrdiff_t>(std::min(order.size(), begin + chunk));
    std::nth_element(first, last - 1, order.end(), better);
    std::sort(first, last, better);
    for (auto it = first; it != last && static_cast<int>(out.size()) < params.top_k; ++it) {
      const Placement& p = all[*it];
      const Box box = placements.boxOf(p);
      if (box.area() <= 0 || !suppressor.tryKeep(box)) continue;
      taken.insert(placementKey(p.level, p.filter, p.row, p.col));
      out.push_back({box, p.score, -1, p.filter, false});
    }
  }
  return out;
}

// sample_ratio * top_k placements not yet taken, for the learner's
// low-scoring negatives: uniform over the levels (scales) that hold a
// placement, then over that level's placements, any filter; seeded per frame.
void appendSampledPlacements(const Placements& placements, const DenseWindowParams& params, uint64_t frame,
                             std::unordered_set<uint64_t>& taken, std::vector<Proposal>& out) {
  const std::vector<Placement>& all = placements.all;
  std::vector<std::vector<int>> by_level(placements.dense.size());
  for (size_t i = 0; i < all.size(); ++i) by_level[all[i].level].push_back(static_cast<int>(i));
  std::vector<int> usable;
  for (size_t l = 0; l < by_level.size(); ++l) {
    if (!by_level[l].empty()) usable.push_back(static_cast<int>(l));
  }
  const auto wanted = static_cast<size_t>(std::lround(params.sample_ratio * params.top_k));
  const size_t available = all.size() - taken.size();
  const size_t samples = std::min(wanted, available);
  if (samples == 0) return;
  Rng rng = Rng::forStream(static_cast<uint64_t>(params.seed), frame);
  for (size_t drawn = 0, attempts = 0; drawn < samples && attempts < 20 * samples + 100; ++attempts) {
    const std::vector<int>& level = by_level[usable[rng.below(usable.size())]];
    const Placement& p = all[level[rng.below(level.size())]];
    const Box box = placements.boxOf(p);
    if (box.area() <= 0 || !taken.insert(placementKey(p.level, p.filter, p.row, p.col)).second) continue;
    out.push_back({box, p.score, -1, p.filter, true});
    ++drawn;
  }
}

}  // namespace

DenseWindowProposals::DenseWindowProposals(const DenseWindowParams& params, std::vector<features::GridFilter> filters)
    : params_(params), filters_(std::move(filters)) {
  params_.validate();
  validateFilters(filters_);
}

std::vector<Proposal> DenseWindowProposals::propose(const ProposalInput& input) const {
  if (!input.feature_map) throw std::invalid_argument("dense windows: no feature map in the input");
  const features::FeatureMap& map = *input.feature_map;
  if (map.kind != "fhog") {
    throw std::invalid_argument("dense windows: needs an fhog feature map, got '" + map.kind + "'");
  }
  const Placements placements = allowedPlacements(map, filters_, params_.max_outside_fraction);
  std::unordered_set<uint64_t> taken;
  std::vector<Proposal> out = bestPlacements(placements, params_, taken);
  appendSampledPlacements(placements, params_, input.frame, taken, out);
  return out;
}

}  // namespace odamot::proposals
