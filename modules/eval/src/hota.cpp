#include "odamot/eval/hota.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <unordered_map>

#include "odamot/common/assignment.hpp"

namespace odamot::eval {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// A (gt id, tracker id) pair as one hash key.
std::uint64_t pairKey(int gt, int tracker) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(gt)) << 32) | static_cast<std::uint32_t>(tracker);
}
int keyGt(std::uint64_t key) { return static_cast<int>(key >> 32); }
int keyTracker(std::uint64_t key) { return static_cast<int>(key & 0xffffffffu); }

HotaCounts::PerAlpha& operator+=(HotaCounts::PerAlpha& a, const HotaCounts::PerAlpha& b) {
  for (int k = 0; k < kNumHotaAlphas; ++k) a[k] += b[k];
  return a;
}

double mean(const HotaCounts::PerAlpha& a) { return std::accumulate(a.begin(), a.end(), 0.0) / kNumHotaAlphas; }

}  // namespace

std::array<double, kNumHotaAlphas> hotaAlphas() {
  std::array<double, kNumHotaAlphas> alphas{};
  for (int k = 0; k < kNumHotaAlphas; ++k) alphas[k] = 0.05 + k * 0.05;
  return alphas;
}

HotaCounts& HotaCounts::operator+=(const HotaCounts& o) {
  tp += o.tp;
  fn += o.fn;
  fp += o.fp;
  localisation_sum += o.localisation_sum;
  association_sum += o.association_sum;
  association_recall_sum += o.association_recall_sum;
  association_precision_sum += o.association_precision_sum;
  return *this;
}

HotaCounts hotaCounts(const MatchSequence& seq) {
  HotaCounts c;
  const auto alphas = hotaAlphas();
  std::vector<double> gt_count(static_cast<std::size_t>(seq.num_gt_ids), 0.0);
  std::vector<double> tracker_count(static_cast<std::size_t>(seq.num_tracker_ids), 0.0);

  // First pass: the soft co-occurrence of every id pair, each frame's IoU
  // normalised by the other boxes competing for the same two boxes.
  std::unordered_map<std::uint64_t, double> potential;
  for (const MatchFrame& f : seq.frames) {
    const Eigen::MatrixXd& sim = f.similarity;
    const Eigen::VectorXd row_sum = sim.rowwise().sum();
    const Eigen::RowVectorXd col_sum = sim.colwise().sum();
    for (Eigen::Index i = 0; i < sim.rows(); ++i) {
      for (Eigen::Index j = 0; j < sim.cols(); ++j) {
        const double denom = col_sum(j) + row_sum(i) - sim(i, j);
        if (denom > kEps && sim(i, j) != 0) potential[pairKey(f.gt_ids[i], f.tracker_ids[j])] += sim(i, j) / denom;
      }
    }
    for (int g : f.gt_ids) gt_count[g] += 1;
    for (int t : f.tracker_ids) tracker_count[t] += 1;
  }

  // Second pass: per frame, the assignment maximising global alignment x IoU,
  // then the matches that pass each alpha.
  std::unordered_map<std::uint64_t, HotaCounts::PerAlpha> matches;
  for (const MatchFrame& f : seq.frames) {
    const auto n_gt = static_cast<double>(f.gt_ids.size()), n_tr = static_cast<double>(f.tracker_ids.size());
    if (f.gt_ids.empty() || f.tracker_ids.empty()) {
      for (int a = 0; a < kNumHotaAlphas; ++a) {
        c.fn[a] += n_gt;
        c.fp[a] += n_tr;
      }
      continue;
    }
    const Eigen::MatrixXd& sim = f.similarity;
    Eigen::MatrixXd score = Eigen::MatrixXd::Zero(sim.rows(), sim.cols());
    for (Eigen::Index i = 0; i < sim.rows(); ++i) {
      for (Eigen::Index j = 0; j < sim.cols(); ++j) {
        const int g = f.gt_ids[i], t = f.tracker_ids[j];
        const auto it = potential.find(pairKey(g, t));
        if (it == potential.end()) continue;
        const double alignment = it->second / (gt_count[g] + tracker_count[t] - it->second);
        score(i, j) = alignment * sim(i, j);
      }
    }
    const Assignment assignment = solveAssignment(-score);
    for (int a = 0; a < kNumHotaAlphas; ++a) {
      double num_matches = 0;
      for (int i = 0; i < static_cast<int>(assignment.row_to_col.size()); ++i) {
        const int j = assignment.row_to_col[i];
        if (j < 0 || sim(i, j) < alphas[a] - kEps) continue;
        num_matches += 1;
        c.localisation_sum[a] += sim(i, j);
        matches[pairKey(f.gt_ids[i], f.tracker_ids[j])][a] += 1;
      }
      c.tp[a] += num_matches;
      c.fn[a] += n_gt - num_matches;
      c.fp[a] += n_tr - num_matches;
    }
  }

  // Summed in (gt, tracker) id order, as TrackEval sums its dense matrix, so
  // the result does not depend on the hash map's iteration order.
  std::vector<std::pair<std::uint64_t, HotaCounts::PerAlpha>> ordered(matches.begin(), matches.end());
  std::sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [key, per_alpha] : ordered) {
    const double gc = gt_count[keyGt(key)], tc = tracker_count[keyTracker(key)];
    for (int a = 0; a < kNumHotaAlphas; ++a) {
      const double m = per_alpha[a];
      c.association_sum[a] += m * m / std::max(1.0, gc + tc - m);
      c.association_recall_sum[a] += m * m / std::max(1.0, gc);
      c.association_precision_sum[a] += m * m / std::max(1.0, tc);
    }
  }
  return c;
}

HotaFigures hotaFigures(const HotaCounts& c) {
  HotaFigures f;
  for (int a = 0; a < kNumHotaAlphas; ++a) {
    const double tp = c.tp[a];
    f.det_re[a] = tp / std::max(1.0, tp + c.fn[a]);
    f.det_pr[a] = tp / std::max(1.0, tp + c.fp[a]);
    f.det_a[a] = tp / std::max(1.0, tp + c.fn[a] + c.fp[a]);
    f.ass_a[a] = c.association_sum[a] / std::max(1.0, tp);
    f.ass_re[a] = c.association_recall_sum[a] / std::max(1.0, tp);
    f.ass_pr[a] = c.association_precision_sum[a] / std::max(1.0, tp);
    f.loc_a[a] = std::max(1e-10, c.localisation_sum[a]) / std::max(1e-10, tp);
    f.hota[a] = std::sqrt(f.det_a[a] * f.ass_a[a]);
  }
  f.mean_hota = mean(f.hota);
  f.mean_det_a = mean(f.det_a);
  f.mean_ass_a = mean(f.ass_a);
  f.mean_det_re = mean(f.det_re);
  f.mean_det_pr = mean(f.det_pr);
  f.mean_ass_re = mean(f.ass_re);
  f.mean_ass_pr = mean(f.ass_pr);
  f.mean_loc_a = mean(f.loc_a);
  return f;
}

IdentityCounts& IdentityCounts::operator+=(const IdentityCounts& o) {
  idtp += o.idtp;
  idfn += o.idfn;
  idfp += o.idfp;
  return *this;
}

IdentityCounts identityCounts(const MatchSequence& seq) {
  // Frames where each id pair overlaps enough (not one-to-one within a frame).
  std::unordered_map<std::uint64_t, double> overlaps;
  for (const MatchFrame& f : seq.frames) {
    for (Eigen::Index i = 0; i < f.similarity.rows(); ++i) {
      for (Eigen::Index j = 0; j < f.similarity.cols(); ++j) {
        if (f.similarity(i, j) >= 0.5) overlaps[pairKey(f.gt_ids[i], f.tracker_ids[j])] += 1;
      }
    }
  }
  // TrackEval solves a (gt + tracker)-square problem with dummy rows and
  // columns; its optimum is the maximum-weight matching of the overlap counts,
  // solved here on the ids that overlap at all.
  std::vector<int> gt_index(static_cast<std::size_t>(seq.num_gt_ids), -1);
  std::vector<int> tracker_index(static_cast<std::size_t>(seq.num_tracker_ids), -1);
  int rows = 0, cols = 0;
  std::vector<std::uint64_t> keys;
  keys.reserve(overlaps.size());
  for (const auto& kv : overlaps) keys.push_back(kv.first);
  std::sort(keys.begin(), keys.end());
  for (std::uint64_t key : keys) {
    if (gt_index[keyGt(key)] < 0) gt_index[keyGt(key)] = rows++;
    if (tracker_index[keyTracker(key)] < 0) tracker_index[keyTracker(key)] = cols++;
  }
  Eigen::MatrixXd weight = Eigen::MatrixXd::Zero(rows, cols);
  for (const auto& [key, count] : overlaps) weight(gt_index[keyGt(key)], tracker_index[keyTracker(key)]) = count;
  const Assignment a = solveAssignment(-weight);
  double idtp = 0;
  for (int r = 0; r < rows; ++r) {
    if (a.row_to_col[r] >= 0) idtp += weight(r, a.row_to_col[r]);
  }
  IdentityCounts c;
  c.idtp = static_cast<long>(idtp);
  c.idfn = seq.numGtBoxes() - c.idtp;
  c.idfp = seq.numTrackerBoxes() - c.idtp;
  return c;
}

IdentityFigures identityFigures(const IdentityCounts& c) {
  const double tp = static_cast<double>(c.idtp), fn = static_cast<double>(c.idfn), fp = static_cast<double>(c.idfp);
  return {tp / std::max(1.0, tp + 0.5 * fp + 0.5 * fn), tp / std::max(1.0, tp + fp), tp / std::max(1.0, tp + fn)};
}

}  // namespace odamot::eval
