#include "odamot/eval/match_frames.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "odamot/common/assignment.hpp"

namespace odamot::eval {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();  // numpy's finfo('float').eps

// Maps the ids present in some frame to 0 .. n - 1 in increasing order.
class IdRelabel {
 public:
  void note(int id) { ids_.push_back(id); }
  void finish() {
    std::sort(ids_.begin(), ids_.end());
    ids_.erase(std::unique(ids_.begin(), ids_.end()), ids_.end());
  }
  int operator()(int id) const {
    return static_cast<int>(std::lower_bound(ids_.begin(), ids_.end(), id) - ids_.begin());
  }
  int size() const { return static_cast<int>(ids_.size()); }

 private:
  std::vector<int> ids_;
};

// Frames with original ids and boxes, before relabelling.
struct RawFrame {
  std::vector<int> gt_ids, tracker_ids;
  std::vector<Box> gt_boxes, tracker_boxes;
};

MatchSequence relabel(std::vector<RawFrame>& raw) {
  IdRelabel gt_map, tracker_map;
  for (const RawFrame& f : raw) {
    for (int id : f.gt_ids) gt_map.note(id);
    for (int id : f.tracker_ids) tracker_map.note(id);
  }
  gt_map.finish();
  tracker_map.finish();
  MatchSequence seq;
  seq.num_gt_ids = gt_map.size();
  seq.num_tracker_ids = tracker_map.size();
  seq.frames.resize(raw.size());
  for (std::size_t t = 0; t < raw.size(); ++t) {
    MatchFrame& out = seq.frames[t];
    for (int id : raw[t].gt_ids) out.gt_ids.push_back(gt_map(id));
    for (int id : raw[t].tracker_ids) out.tracker_ids.push_back(tracker_map(id));
    out.similarity = iouMatrix(raw[t].gt_boxes, raw[t].tracker_boxes);
  }
  return seq;
}

}  // namespace

long MatchSequence::numGtBoxes() const {
  long n = 0;
  for (const auto& f : frames) n += static_cast<long>(f.gt_ids.size());
  return n;
}

long MatchSequence::numTrackerBoxes() const {
  long n = 0;
  for (const auto& f : frames) n += static_cast<long>(f.tracker_ids.size());
  return n;
}

Eigen::MatrixXd iouMatrix(const std::vector<Box>& gt, const std::vector<Box>& tracker) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(gt.size()), static_cast<Eigen::Index>(tracker.size()));
  for (std::size_t i = 0; i < gt.size(); ++i) {
    for (std::size_t j = 0; j < tracker.size(); ++j) m(i, j) = iou(gt[i], tracker[j]);
  }
  return m;
}

std::vector<std::pair<int, int>> maxScoreMatches(const Eigen::MatrixXd& score, double min_score) {
  std::vector<std::pair<int, int>> pairs;
  if (score.size() == 0) return pairs;
  const Assignment a = solveAssignment(-score);
  for (int r = 0; r < static_cast<int>(a.row_to_col.size()); ++r) {
    const int c = a.row_to_col[r];
    if (c >= 0 && score(r, c) > min_score) pairs.emplace_back(r, c);
  }
  return pairs;
}

MatchSequence motChallengeFrames(const SequenceBoxes& gt, const SequenceBoxes& results, Convention convention) {
  if (!isMotChallenge(convention)) {
    throw std::invalid_argument("motChallengeFrames: " + conventionName(convention) +
                                " is not a MOTChallenge convention");
  }
  const std::vector<int> distractors = motDistractorClasses(convention);
  const bool classes = convention != Convention::Mot15;
  std::vector<RawFrame> raw(gt.frames.size());
  for (std::size_t t = 0; t < raw.size(); ++t) {
    const std::vector<TrackBox>& g = gt.frames[t];
    const std::vector<TrackBox>& r = results.frames[t];
    std::vector<char> removed(r.size(), 0);
    if (classes && !g.empty() && !r.empty()) {
      Eigen::MatrixXd score(static_cast<Eigen::Index>(g.size()), static_cast<Eigen::Index>(r.size()));
      for (std::size_t i = 0; i < g.size(); ++i) {
        for (std::size_t j = 0; j < r.size(); ++j) {
          const double s = iou(g[i].box, r[j].box);
          score(i, j) = s < 0.5 - kEps ? 0.0 : s;
        }
      }
      for (const auto& [i, j] : maxScoreMatches(score, kEps)) {
        const int cls = g[i].mot_class;
        if (std::find(distractors.begin(), distractors.end(), cls) != distractors.end()) removed[j] = 1;
      }
    }
    for (const TrackBox& b : g) {
      if (b.zero_marked || (classes && b.mot_class != mot_class::kPedestrian)) continue;
      raw[t].gt_ids.push_back(b.id);
      raw[t].gt_boxes.push_back(b.box);
    }
    for (std::size_t j = 0; j < r.size(); ++j) {
      if (removed[j]) continue;
      raw[t].tracker_ids.push_back(r[j].id);
      raw[t].tracker_boxes.push_back(r[j].box);
    }
  }
  return relabel(raw);
}

MatchSequence trackEvalKittiFrames(const SequenceBoxes& gt, const SequenceBoxes& results, KittiClass cls) {
  const std::string target = kittiClassName(cls);
  // TrackEval names KITTI's sitting persons "person", the devkit "person_sitting".
  const std::string distractor = cls == KittiClass::Car ? "van" : "person";
  std::vector<RawFrame> raw(gt.frames.size());
  for (std::size_t t = 0; t < raw.size(); ++t) {
    std::vector<const TrackBox*> gt_boxes;
    std::vector<Box> dont_care;
    for (const TrackBox& b : gt.frames[t]) {
      if (b.type == "dontcare") {
        dont_care.push_back(b.box);
      } else if (b.id >= 0 && (b.type == target || b.type == distractor)) {
        gt_boxes.push_back(&b);
      }
    }
    std::vector<const TrackBox*> tracker_boxes;
    for (const TrackBox& b : results.frames[t]) {
      if (b.id >= 0 && b.type == target) tracker_boxes.push_back(&b);
    }
    auto evaluated = [&](const TrackBox& g) { return g.occlusion <= 2 && g.truncation <= 0 && g.type == target; };

    std::vector<char> removed(tracker_boxes.size(), 0), matched(tracker_boxes.size(), 0);
    if (!gt_boxes.empty() && !tracker_boxes.empty()) {
      Eigen::MatrixXd score(static_cast<Eigen::Index>(gt_boxes.size()),
                            static_cast<Eigen::Index>(tracker_boxes.size()));
      for (std::size_t i = 0; i < gt_boxes.size(); ++i) {
        for (std::size_t j = 0; j < tracker_boxes.size(); ++j) {
          const double s = iou(gt_boxes[i]->box, tracker_boxes[j]->box);
          score(i, j) = s < 0.5 - kEps ? 0.0 : s;
        }
      }
      for (const auto& [i, j] : maxScoreMatches(score, kEps)) {
        matched[j] = 1;
        const TrackBox& g = *gt_boxes[i];
        if (g.type == distractor || g.occlusion > 2 || g.truncation > 0) removed[j] = 1;
      }
    }
    for (std::size_t j = 0; j < tracker_boxes.size(); ++j) {
      if (matched[j]) continue;
      const Box& b = tracker_boxes[j]->box;
      const bool too_small = b.h <= 25 + kEps;  // signed, as TrackEval computes it
      const bool in_dont_care = std::any_of(dont_care.begin(), dont_care.end(),
                                            [&](const Box& d) { return intersectionOverOwnArea(b, d) > 0.5 + kEps; });
      if (too_small || in_dont_care) removed[j] = 1;
    }
    for (std::size_t j = 0; j < tracker_boxes.size(); ++j) {
      if (removed[j]) continue;
      raw[t].tracker_ids.push_back(tracker_boxes[j]->id);
      raw[t].tracker_boxes.push_back(tracker_boxes[j]->box);
    }
    for (const TrackBox* g : gt_boxes) {
      if (!evaluated(*g)) continue;
      raw[t].gt_ids.push_back(g->id);
      raw[t].gt_boxes.push_back(g->box);
    }
  }
  return relabel(raw);
}

}  // namespace odamot::eval
