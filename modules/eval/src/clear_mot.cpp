#include "odamot/eval/clear_mot.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "odamot/common/assignment.hpp"

namespace odamot::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEps = std::numeric_limits<double>::epsilon();

double ratio(double num, double den) { return den != 0 ? num / den : kNaN; }

// One ground truth id over the frames it appears in: the matched result id
// (-1 when unmatched), whether it is ignored there, and the frame's index.
struct Trajectory {
  std::vector<int> matched;
  std::vector<char> ignored;
  std::vector<std::size_t> frame;
};

// KITTI_EVAL.md "Per ground-truth trajectory", literally as the devkit walks it.
void walkTrajectory(const Trajectory& tr, ClearMotCounts& c, std::vector<FrameCounts>* per_frame) {
  const std::vector<int>& g = tr.matched;
  const std::vector<char>& ign = tr.ignored;
  const int n = static_cast<int>(g.size());
  int ignored_frames = 0;
  for (char i : ign) ignored_frames += i ? 1 : 0;
  if (ignored_frames == n) return;  // fully ignored: not a trajectory that counts
  bool ever_matched = false;
  for (int id : g) ever_matched = ever_matched || id != -1;
  if (!ever_matched) {
    ++c.mostly_lost;
    return;
  }
  int last_id = g[0];
  int tracked = g[0] >= 0 ? 1 : 0;  // the devkit counts a matched first frame even when it is ignored
  int f = 1;
  for (; f < n; ++f) {
    if (ign[f]) {
      last_id = -1;
      continue;
    }
    if (last_id != g[f] && last_id != -1 && g[f] != -1 && g[f - 1] != -1) {
      ++c.id_switches;
      if (per_frame) ++(*per_frame)[tr.frame[f]].id_switches;
    }
    if (f < n - 1 && g[f - 1] != g[f] && last_id != -1 && g[f] != -1 && g[f + 1] != -1) ++c.fragmentations;
    if (g[f] != -1) {
      ++tracked;
      last_id = g[f];
    }
  }
  f = n - 1;  // the devkit's loop variable after the loop: the last frame
  if (n > 1 && g[f - 1] != g[f] && last_id != -1 && g[f] != -1 && !ign[f]) ++c.fragmentations;
  const double tracking_ratio = static_cast<double>(tracked) / static_cast<double>(n - ignored_frames);
  if (tracking_ratio > 0.8) {
    ++c.mostly_tracked;
  } else if (tracking_ratio < 0.2) {
    ++c.mostly_lost;
  } else {
    ++c.partly_tracked;
  }
}

}  // namespace

ClearMotCounts& ClearMotCounts::operator+=(const ClearMotCounts& o) {
  tp += o.tp;
  fp += o.fp;
  fn += o.fn;
  id_switches += o.id_switches;
  fragmentations += o.fragmentations;
  gt += o.gt;
  ignored_tp += o.ignored_tp;
  ignored_fn += o.ignored_fn;
  ignored_results += o.ignored_results;
  mostly_tracked += o.mostly_tracked;
  partly_tracked += o.partly_tracked;
  mostly_lost += o.mostly_lost;
  frames += o.frames;
  iou_sum += o.iou_sum;
  return *this;
}

ClearMotFigures clearMotFigures(const ClearMotCounts& c) {
  ClearMotFigures f;
  const double gt = static_cast<double>(c.gt);
  const double ids = static_cast<double>(c.id_switches);
  f.mota = 1 - ratio(static_cast<double>(c.fn + c.fp) + ids, gt);
  f.moda = 1 - ratio(static_cast<double>(c.fn + c.fp), gt);
  f.motal = 1 - ratio(static_cast<double>(c.fn + c.fp) + (c.id_switches > 0 ? std::log10(ids) : 0.0), gt);
  f.motp = ratio(c.iou_sum, static_cast<double>(c.tp));
  f.recall = ratio(static_cast<double>(c.tp), static_cast<double>(c.tp + c.fn));
  f.precision = ratio(static_cast<double>(c.tp), static_cast<double>(c.tp + c.fp));
  f.f1 = ratio(2 * f.precision * f.recall, f.precision + f.recall);
  f.far = ratio(static_cast<double>(c.fp), static_cast<double>(c.frames));
  const double trajectories = static_cast<double>(c.mostly_tracked + c.partly_tracked + c.mostly_lost);
  f.mt = ratio(static_cast<double>(c.mostly_tracked), trajectories);
  f.pt = ratio(static_cast<double>(c.partly_tracked), trajectories);
  f.ml = ratio(static_cast<double>(c.mostly_lost), trajectories);
  return f;
}

ClearMotCounts kittiClearMot(const SequenceBoxes& gt, const SequenceBoxes& results, KittiClass cls,
                             std::vector<FrameCounts>* per_frame) {
  const std::string neighbour = kittiNeighbourType(cls);
  ClearMotCounts c;
  c.frames = static_cast<long>(gt.frames.size());
  if (per_frame) per_frame->assign(gt.frames.size(), {});
  std::map<int, Trajectory> trajectories;
  for (std::size_t t = 0; t < gt.frames.size(); ++t) {
    std::vector<const TrackBox*> g;
    std::vector<Box> dont_care;
    for (const TrackBox& b : gt.frames[t]) {
      if (!devkitKeepsType(b.type, cls)) continue;
      if (b.type == "dontcare") {
        dont_care.push_back(b.box);
      } else {
        g.push_back(&b);
      }
    }
    const std::vector<TrackBox>& r = results.frames[t];

    // 1. Fresh Hungarian matching on 1 - IoU; pairs with cost above 0.5 are forbidden.
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(g.size()), static_cast<Eigen::Index>(r.size()));
    for (std::size_t i = 0; i < g.size(); ++i) {
      for (std::size_t j = 0; j < r.size(); ++j) cost(i, j) = 1 - iou(g[i]->box, r[j].box);
    }
    std::vector<int> gt_match(g.size(), -1);
    std::vector<char> result_matched(r.size(), 0);
    for (const auto& [i, j] : matchWithGate(cost, 0.5)) {
      gt_match[i] = j;
      result_matched[j] = 1;
      ++c.tp;                       // 2. global TP, ignored TPs included (the devkit's quirk)
      c.iou_sum += 1 - cost(i, j);  // the devkit sums 1 - cost, not the IoU itself
    }

    // 3. Unmatched results of the neighbour class, at most 25 px high or more
    // than half inside a DontCare region are ignored. Matched results never
    // are, so the devkit's "ignored pairs" correction is always zero.
    long ignored_results = 0;
    for (std::size_t j = 0; j < r.size(); ++j) {
      if (result_matched[j]) continue;
      const Box& b = r[j].box;
      const bool in_dont_care = std::any_of(dont_care.begin(), dont_care.end(),
                                            [&](const Box& d) { return intersectionOverOwnArea(b, d) > 0.5; });
      if (r[j].type == neighbour || std::abs(b.h) <= 25 || in_dont_care) ++ignored_results;
    }

    // 4. Occluded, truncated and neighbour-class ground truth is ignored.
    long ignored_tp = 0, ignored_fn = 0, fn = 0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const bool ignored = g[i]->occlusion > 2 || g[i]->truncation > 0 || g[i]->type == neighbour;
      const bool matched = gt_match[i] >= 0;
      if (ignored) {
        (matched ? ignored_tp : ignored_fn) += 1;
      } else if (!matched) {
        ++fn;
      }
      Trajectory& tr = trajectories[g[i]->id];
      tr.matched.push_back(matched ? r[static_cast<std::size_t>(gt_match[i])].id : -1);
      tr.ignored.push_back(ignored ? 1 : 0);
      tr.frame.push_back(t);
    }

    // 5. Frame totals.
    const long matched = static_cast<long>(std::count(result_matched.begin(), result_matched.end(), 1));
    const long frame_tp = matched - ignored_tp;
    const long frame_fp = static_cast<long>(r.size()) - frame_tp - ignored_results - ignored_tp;
    c.fp += frame_fp;
    c.fn += fn;
    if (per_frame) {
      (*per_frame)[t].tp = frame_tp;
      (*per_frame)[t].fp = frame_fp;
      (*per_frame)[t].fn = fn;
    }
    c.gt += static_cast<long>(g.size()) - ignored_fn - ignored_tp;
    c.ignored_tp += ignored_tp;
    c.ignored_fn += ignored_fn;
    c.ignored_results += ignored_results;
  }
  for (const auto& [id, tr] : trajectories) walkTrajectory(tr, c, per_frame);
  return c;
}

ClearMotCounts motChallengeClearMot(const MatchSequence& seq, std::vector<FrameCounts>* per_frame) {
  ClearMotCounts c;
  c.frames = static_cast<long>(seq.frames.size());
  std::vector<FrameCounts> counts(seq.frames.size());
  const auto n = static_cast<std::size_t>(seq.num_gt_ids);
  std::vector<long> gt_count(n, 0), matched_count(n, 0), tracked_starts(n, 0);
  std::vector<int> last_match(n, -1);      // for ID switches: the last match, however long ago
  std::vector<int> previous_frame(n, -1);  // for matching: the match in the previous frame
  for (std::size_t t = 0; t < seq.frames.size(); ++t) {
    const MatchFrame& frame = seq.frames[t];
    const auto& gt_ids = frame.gt_ids;
    const auto& tr_ids = frame.tracker_ids;
    FrameCounts& here = counts[t];
    if (gt_ids.empty()) {
      here.fp = static_cast<long>(tr_ids.size());
      c.fp += here.fp;
      continue;
    }
    if (tr_ids.empty()) {
      // TrackEval keeps previous_frame across such a frame.
      here.fn = static_cast<long>(gt_ids.size());
      c.fn += here.fn;
      for (int g : gt_ids) ++gt_count[g];
      continue;
    }
    const Eigen::MatrixXd& sim = frame.similarity;
    Eigen::MatrixXd score(sim.rows(), sim.cols());
    for (Eigen::Index i = 0; i < sim.rows(); ++i) {
      for (Eigen::Index j = 0; j < sim.cols(); ++j) {
        const bool continues = tr_ids[j] == previous_frame[gt_ids[i]];
        score(i, j) = sim(i, j) < 0.5 - kEps ? 0.0 : 1000.0 * (continues ? 1 : 0) + sim(i, j);
      }
    }
    const auto matches = maxScoreMatches(score, kEps);
    for (int g : gt_ids) ++gt_count[g];
    std::vector<char> was_tracked(n);
    for (std::size_t k = 0; k < n; ++k) was_tracked[k] = previous_frame[k] != -1;
    std::fill(previous_frame.begin(), previous_frame.end(), -1);
    for (const auto& [i, j] : matches) {
      const int g = gt_ids[i], tr = tr_ids[j];
      if (last_match[g] != -1 && last_match[g] != tr) ++here.id_switches;
      last_match[g] = tr;
      previous_frame[g] = tr;
      ++matched_count[g];
      if (!was_tracked[g]) ++tracked_starts[g];
      c.iou_sum += sim(i, j);
    }
    here.tp = static_cast<long>(matches.size());
    here.fn = static_cast<long>(gt_ids.size()) - here.tp;
    here.fp = static_cast<long>(tr_ids.size()) - here.tp;
    c.tp += here.tp;
    c.fn += here.fn;
    c.fp += here.fp;
    c.id_switches += here.id_switches;
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (tracked_starts[k] > 0) c.fragmentations += tracked_starts[k] - 1;
    if (gt_count[k] == 0) {
      ++c.mostly_lost;  // TrackEval: ML = ids - MT - PT
      continue;
    }
    const double tracked_ratio = static_cast<double>(matched_count[k]) / static_cast<double>(gt_count[k]);
    if (tracked_ratio > 0.8) {
      ++c.mostly_tracked;
    } else if (tracked_ratio >= 0.2) {
      ++c.partly_tracked;
    } else {
      ++c.mostly_lost;
    }
  }
  c.gt = c.tp + c.fn;
  if (per_frame) *per_frame = std::move(counts);
  return c;
}

}  // namespace odamot::eval
