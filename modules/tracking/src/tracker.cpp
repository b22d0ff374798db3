#include "odamot/tracking/tracker.hpp"

#include <algorithm>
#include <cmath>

#include "odamot/common/random.hpp"
#include "odamot/tracking/detections.hpp"

namespace odamot::tracking {
namespace {

// Random-stream purposes of the tracker (the particle filter uses 0-2).
constexpr uint64_t kNegatives = 3;

double centreDistance(const Box& a, const Box& b) { return std::hypot(a.cx() - b.cx(), a.cy() - b.cy()); }

}  // namespace

TrackerParams TrackerParams::fromConfig(const ConfigSection& s) {
  TrackerParams p;
  p.particle_filter = ParticleFilterParams::fromConfig(s.section("particle_filter", true));
  s.read("detection_threshold", p.detection_threshold, Range<double>{0.0, 1.0});
  s.read("detection_nms_iou", p.detection_nms_iou, Range<double>{0.0, 1.0});
  s.read("new_target_max_iou", p.new_target_max_iou, Range<double>{0.0, 1.0});
  s.read("lost_threshold", p.lost_threshold, Range<double>{0.0, 1.0});
  s.read("reacquire_threshold", p.reacquire_threshold, Range<double>{0.0, 1.0});
  s.read("reacquire_radius", p.reacquire_radius, Range<double>{0.0, 100.0});
  s.read("max_lost_frames", p.max_lost_frames, Range<int>{0, 1000});
  s.read("merge_iou", p.merge_iou, Range<double>{0.0, 1.0});
  s.read("merge_frames", p.merge_frames, Range<int>{0, 1000});
  s.read("negatives_near", p.negatives_near, Range<int>{0, 10000});
  s.read("negatives_far", p.negatives_far, Range<int>{0, 10000});
  s.read("negative_max_iou", p.negative_max_iou, Range<double>{0.0, 1.0});
  s.read("hard_negative_fraction", p.hard_negative_fraction, Range<double>{0.0, 1.0});
  s.read("seed", p.seed, Range<int>{0, 2147483647});
  s.finish();
  return p;
}

struct Tracker::Target {
  int id;
  int component;
  ParticleFilter filter;
  TrackState state = TrackState::kTracked;
  Box box;
  double score = 0;
  int lost_frames = 0;
  bool is_new = true;
};

Tracker::Tracker(TrackerParams params) : params_(std::move(params)) {}
Tracker::~Tracker() = default;
Tracker::Tracker(Tracker&&) noexcept = default;
Tracker& Tracker::operator=(Tracker&&) noexcept = default;

int Tracker::liveTargets() const {
  return static_cast<int>(
      std::count_if(targets_.begin(), targets_.end(), [](const auto& t) { return t->state != TrackState::kEnded; }));
}

FrameOutput Tracker::update(const FrameInput& in, const AppearanceScorer& scorer) {
  targets_.erase(
      std::remove_if(targets_.begin(), targets_.end(), [](const auto& t) { return t->state == TrackState::kEnded; }),
      targets_.end());
  for (auto& t : targets_) t->is_new = false;
  moveTargets(in, scorer);
  reacquireLost(in, scorer);
  detectNewTargets(in, scorer);
  mergeOverlapping();
  verifyWithOwnModels(scorer);
  return collectOutput(in);
}

void Tracker::moveTargets(const FrameInput& in, const AppearanceScorer& scorer) {
  std::vector<Target*> moving;
  std::vector<ScoringRequest> requests;
  for (auto& t : targets_) {
    if (t->state != TrackState::kTracked) continue;
    if (in.flow) t->filter.predict(*in.flow, in.frame);
    moving.push_back(t.get());
    requests.push_back({t->id, t->component, t->filter.particles()});
  }
  if (requests.empty()) return;
  // All particles of all targets in one batch (paper §4.1 likelihood).
  const std::vector<TargetScores> scores = scorer.scoreTargets(requests);
  for (std::size_t k = 0; k < moving.size(); ++k) {
    Target& t = *moving[k];
    std::vector<double> likelihood(scores[k].target.size());
    for (std::size_t p = 0; p < likelihood.size(); ++p) likelihood[p] = scores[k].target[p] * scores[k].category[p];
    t.filter.weigh(likelihood);
    t.box = t.filter.estimate();
    t.filter.resampleIfDegenerate(in.frame);
  }
}

void Tracker::reacquireLost(const FrameInput& in, const AppearanceScorer& scorer) {
  std::vector<Target*> lost;
  std::vector<ScoringRequest> requests;
  for (auto& t : targets_) {
    if (t->state != TrackState::kLost) continue;
    ScoringRequest r{t->id, t->component, {}};
    const double radius = params_.reacquire_radius * std::max(t->box.w, t->box.h);
    for (const Box& p : in.proposals) {
      const double scale = p.h / t->box.h;
      if (centreDistance(p, t->box) <= radius && scale > 0.5 && scale < 2.0) r.boxes.push_back(p);
    }
    lost.push_back(t.get());
    requests.push_back(std::move(r));
  }
  if (lost.empty()) return;
  const std::vector<TargetScores> scores = scorer.scoreTargets(requests);
  for (std::size_t k = 0; k < lost.size(); ++k) {
    Target& t = *lost[k];
    int best = -1;
    for (std::size_t i = 0; i < scores[k].target.size(); ++i) {
      if (scores[k].target[i] > params_.reacquire_threshold &&
          (best < 0 || scores[k].target[i] > scores[k].target[best])) {
        best = static_cast<int>(i);
      }
    }
    if (best >= 0) {
      t.box = requests[k].boxes[best];
      t.filter.reset(t.box, in.frame);
      t.state = TrackState::kTracked;
      t.score = scores[k].target[best] * scores[k].category[best];
      t.lost_frames = 0;
    } else if (++t.lost_frames > params_.max_lost_frames) {
      t.state = TrackState::kEnded;
    }
  }
}

void Tracker::detectNewTargets(const FrameInput& in, const AppearanceScorer& scorer) {
  const std::vector<CategoryScore> scores = scorer.scoreCategory(in.proposals);
  proposal_scores_.clear();
  for (const auto& c : scores) proposal_scores_.push_back(c.probability);
  for (const Detection& d :
       detectionsAbove(in.proposals, scores, params_.detection_threshold, params_.detection_nms_iou)) {
    const Box& box = d.box;
    const bool overlaps = std::any_of(targets_.begin(), targets_.end(), [&](const auto& t) {
      return t->state != TrackState::kEnded && iou(t->box, box) > params_.new_target_max_iou;
    });
    if (overlaps) continue;
    const int id = next_id_++;
    auto t = std::unique_ptr<Target>(
        new Target{id, d.component,
                   ParticleFilter(params_.particle_filter, box, static_cast<uint64_t>(params_.seed), id, in.frame),
                   TrackState::kTracked, box, d.score, 0, true});
    targets_.push_back(std::move(t));
  }
}

void Tracker::mergeOverlapping() {
  std::map<std::pair<int, int>, int> next;
  for (std::size_t a = 0; a < targets_.size(); ++a) {
    for (std::size_t b = a + 1; b < targets_.size(); ++b) {
      Target& ta = *targets_[a];
      Target& tb = *targets_[b];
      if (ta.state != TrackState::kTracked || tb.state != TrackState::kTracked) continue;
      if (iou(ta.box, tb.box) <= params_.merge_iou) continue;
      const std::pair<int, int> key{ta.id, tb.id};
      const int frames = (overlap_frames_.count(key) ? overlap_frames_.at(key) : 0) + 1;
      if (frames > params_.merge_frames) {
        // The lower-scoring track ends; ties end the younger one.
        (tb.score <= ta.score ? tb : ta).state = TrackState::kEnded;
      } else {
        next[key] = frames;
      }
    }
  }
  overlap_frames_ = std::move(next);
}

void Tracker::verifyWithOwnModels(const AppearanceScorer& scorer) {
  std::vector<Target*> checked;
  std::vector<ScoringRequest> requests;
  for (auto& t : targets_) {
    if (t->state != TrackState::kTracked || t->is_new) continue;
    checked.push_back(t.get());
    requests.push_back({t->id, t->component, {t->box}});
  }
  if (checked.empty()) return;
  const std::vector<TargetScores> scores = scorer.scoreTargets(requests);
  for (std::size_t k = 0; k < checked.size(); ++k) {
    Target& t = *checked[k];
    const double own = scores[k].target[0];
    t.score = own * scores[k].category[0];
    if (own < params_.lost_threshold) {
      t.state = TrackState::kLost;
      t.lost_frames = 0;
    } else {
      t.filter.markSuccessfulUpdate();
    }
  }
}

FrameOutput Tracker::collectOutput(const FrameInput& in) {
  FrameOutput out;
  std::vector<Box> positives;
  for (const auto& t : targets_) {
    if (t->state == TrackState::kTracked) positives.push_back(t->box);
  }
  for (const auto& t : targets_) {
    out.tracks.push_back({t->id, t->box, t->score, t->state});
    if (t->state == TrackState::kLost) continue;
    SampleBoxes s;
    s.target_id = t->id;
    s.is_new = t->is_new;
    s.has_ended = t->state == TrackState::kEnded;
    s.component = t->component;
    if (t->state == TrackState::kTracked) {
      s.positives.push_back(t->box);
      Rng rng = Rng::forStream(static_cast<uint64_t>(params_.seed), static_cast<uint64_t>(t->id),
                               static_cast<uint64_t>(in.frame) * 4 + kNegatives);
      const Box frame_box{0, 0, static_cast<double>(in.image_width), static_cast<double>(in.image_height)};
      auto acceptable = [&](const Box& b) {
        return b.isValid() && intersectionOverOwnArea(b, frame_box) > 0.5 && iou(b, t->box) < params_.negative_max_iou;
      };
      // No teleportation: windows around the target that do not cover it.
      for (int attempt = 0;
           attempt < 10 * params_.negatives_near && static_cast<int>(s.negatives.size()) < params_.negatives_near;
           ++attempt) {
        const double scale = std::exp((rng.uniform() - 0.5) * 0.8);
        const double w = t->box.w * scale, h = t->box.h * scale;
        const Box b{t->box.cx() + (rng.uniform() * 3 - 1.5) * t->box.w - w / 2,
                    t->box.cy() + (rng.uniform() * 2 - 1.0) * t->box.h - h / 2, w, h};
        if (acceptable(b)) s.negatives.push_back(b);
      }
      // Windows elsewhere in the frame, from the proposals: first the ones
      // the category model likes most away from every target, then random ones.
      std::vector<int> far;
      for (std::size_t i = 0; i < in.proposals.size(); ++i) {
        const Box& p = in.proposals[i];
        const bool on_target = std::any_of(positives.begin(), positives.end(),
                                           [&](const Box& b) { return iou(p, b) >= params_.negative_max_iou; });
        if (acceptable(p) && !on_target) far.push_back(static_cast<int>(i));
      }
      std::stable_sort(far.begin(), far.end(), [&](int a, int b) { return proposal_scores_[a] > proposal_scores_[b]; });
      const int hard = static_cast<int>(std::lround(params_.hard_negative_fraction * params_.negatives_far));
      for (int k = 0; k < hard && !far.empty(); ++k) {
        s.negatives.push_back(in.proposals[far.front()]);
        far.erase(far.begin());
      }
      for (int k = hard; k < params_.negatives_far && !far.empty(); ++k) {
        const std::size_t pick = rng.below(far.size());
        s.negatives.push_back(in.proposals[far[pick]]);
        far.erase(far.begin() + static_cast<std::ptrdiff_t>(pick));
      }
      // No cloning: the other targets' positives.
      for (const Box& other : positives) {
        if (other != t->box && iou(other, t->box) < params_.negative_max_iou) s.negatives.push_back(other);
      }
    }
    out.samples.push_back(std::move(s));
  }
  return out;
}

}  // namespace odamot::tracking
