#include "odamot/tracking/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "odamot/common/assignment.hpp"
#include "odamot/common/random.hpp"
#include "random_streams.hpp"

namespace odamot::tracking {
namespace {

double centreDistance(const Box& a, const Box& b) { return std::hypot(a.cx() - b.cx(), a.cy() - b.cy()); }

// Paper §4.3's re-finding window: a candidate within reacquire_radius box
// sizes of the lost target's last box, of a height between the scale bounds
// (exclusive) times its last height.
bool inReacquireWindow(const Box& candidate, const Box& last, const TrackerParams& p) {
  const double scale = candidate.h / last.h;
  return centreDistance(candidate, last) <= p.reacquire_radius * std::max(last.w, last.h) &&
         scale > p.reacquire_min_scale && scale < p.reacquire_max_scale;
}

// The category scores of the proposals, with those the generic detector's own
// score rejects (below generic_detection_threshold) set to 0: no detection.
std::vector<CategoryScore> scoresAsDetections(std::vector<CategoryScore> scores, const FrameInput& in,
                                              const TrackerParams& p) {
  if (p.generic_detection_threshold <= 0 || in.proposal_generic_scores.empty()) return scores;
  if (in.proposal_generic_scores.size() != scores.size()) {
    throw std::invalid_argument("Tracker: " + std::to_string(in.proposal_generic_scores.size()) +
                                " generic scores for " + std::to_string(scores.size()) + " proposals");
  }
  for (std::size_t j = 0; j < scores.size(); ++j) {
    if (in.proposal_generic_scores[j] < p.generic_detection_threshold) scores[j].probability = 0;
  }
  return scores;
}

// TrackerParams::lost_leaving_image: past the left or right edge.
bool reachesOutsideImage(const Box& b, const FrameInput& in) { return b.x < 0 || b.x2() > in.image_width; }

void saveBox(CheckpointWriter& out, const Box& b) {
  const double values[4] = {b.x, b.y, b.w, b.h};
  out.f64s(values, 4);
}

Box restoreBox(CheckpointReader& in, const char* field) {
  const std::vector<double> v = in.f64s(field);
  if (v.size() != 4) in.fail(field, "expected the 4 numbers of a box, got " + std::to_string(v.size()));
  const Box b{v[0], v[1], v[2], v[3]};
  if (!std::isfinite(b.x) || !std::isfinite(b.y) || !std::isfinite(b.w) || !std::isfinite(b.h)) {
    in.fail(field, "a box with a non-finite coordinate");
  }
  return b;
}

}  // namespace

TrackerParams TrackerParams::fromConfig(const ConfigSection& s) {
  TrackerParams p;
  p.particle_filter = ParticleFilterParams::fromConfig(s.section("particle_filter", true));
  s.read("detection_threshold", p.detection_threshold, Range<double>{0.0, 1.0});
  s.read("detection_nms_iou", p.detection_nms_iou, Range<double>{0.0, 1.0});
  s.read("new_target_max_iou", p.new_target_max_iou, Range<double>{0.0, 1.0});
  s.read("lost_threshold", p.lost_threshold, Range<double>{0.0, 1.0});
  s.read("lost_category_threshold", p.lost_category_threshold, Range<double>{0.0, 1.0});
  s.read("reacquire_threshold", p.reacquire_threshold, Range<double>{0.0, 1.0});
  s.read("reacquire_radius", p.reacquire_radius, Range<double>{0.0, 100.0});
  s.read("reacquire_min_scale", p.reacquire_min_scale, Range<double>{0.0, 1.0});
  s.read("reacquire_max_scale", p.reacquire_max_scale, Range<double>{1.0, 100.0});
  s.read("max_lost_frames", p.max_lost_frames, Range<int>{0, 1000});
  s.read("max_unsupported_frames", p.max_unsupported_frames, Range<int>{-1, 1000});
  s.read("min_supported_frames", p.min_supported_frames, Range<int>{0, 1000});
  s.read("lost_leaving_image", p.lost_leaving_image);
  s.read("merge_iou", p.merge_iou, Range<double>{0.0, 1.0});
  s.read("merge_frames", p.merge_frames, Range<int>{0, 1000});
  s.read("negatives_near", p.negatives_near, Range<int>{0, 10000});
  s.read("negatives_far", p.negatives_far, Range<int>{0, 10000});
  s.read("negative_max_iou", p.negative_max_iou, Range<double>{0.0, 1.0});
  s.read("negative_min_inside", p.negative_min_inside, Range<double>{0.0, 1.0});
  s.read("near_negative_log_scale_range", p.near_negative_log_scale_range, Range<double>{0.0, 10.0});
  s.read("near_negative_max_dx", p.near_negative_max_dx, Range<double>{0.0, 100.0});
  s.read("near_negative_max_dy", p.near_negative_max_dy, Range<double>{0.0, 100.0});
  s.read("near_negative_attempts", p.near_negative_attempts, Range<int>{1, 1000});
  s.read("hard_negative_fraction", p.hard_negative_fraction, Range<double>{0.0, 1.0});
  s.read("box_agreement_floor", p.box_agreement_floor, Range<double>{0.0, 1.0});
  s.read("head_box_floor", p.head_box_floor, Range<double>{0.0, 1.0});
  s.read("support_threshold", p.support_threshold, Range<double>{0.0, 1.0});
  s.read("support_iou", p.support_iou, Range<double>{0.0, 1.0});
  s.read("support_box_weight", p.support_box_weight, Range<double>{0.0, 1.0});
  s.read("generic_detection_threshold", p.generic_detection_threshold, Range<double>{0.0, 1.0});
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
  // Tracked frames in a row without a detection (TrackerParams::max_unsupported_frames).
  int unsupported_frames = 0;
  // Frames a detection supported it since it started (up to min_supported_frames).
  int supported_frames = 0;
  bool is_new = true;
  // Of this frame only: matched to a detection, or re-found on one.
  bool supported = false;

  // Re-found on `at` (paper §4.3): tracked again, its particles scattered
  // around the new box as at a target's start (§4.2).
  void refind(const Box& at, double new_score, int frame) {
    box = at;
    filter.reset(box, frame);
    state = TrackState::kTracked;
    score = new_score;
    lost_frames = 0;
    unsupported_frames = 0;
  }
};

Tracker::Tracker(TrackerParams params) : params_(std::move(params)) {}
Tracker::~Tracker() = default;
Tracker::Tracker(Tracker&&) noexcept = default;
Tracker& Tracker::operator=(Tracker&&) noexcept = default;

FrameOutput Tracker::update(const FrameInput& in, const AppearanceScorer& scorer) {
  targets_.erase(
      std::remove_if(targets_.begin(), targets_.end(), [](const auto& t) { return t->state == TrackState::kEnded; }),
      targets_.end());
  for (auto& t : targets_) {
    t->is_new = false;
    t->supported = false;
  }
  const std::vector<CategoryScore> proposal_scores = scorer.scoreCategory(in.proposals, in.proposal_components);
  moveTargets(in, scorer, proposal_scores);
  const std::vector<CategoryScore> detection_scores = scoresAsDetections(proposal_scores, in, params_);
  if (params_.support_iou > 0) {
    reacquireOnDetections(scorer, supportWithDetections(in, detection_scores), in.frame);
  } else {
    reacquireLost(in, scorer);
  }
  detectNewTargets(in, detection_scores);
  mergeOverlapping();
  verifyWithOwnModels(in, scorer);
  FrameOutput out;
  out.tracks = currentTracks();
  out.samples = mineSamples(in, proposal_scores);
  return out;
}

double boxAgreement(const Box& box, const std::vector<Box>& proposals, const std::vector<double>& probabilities,
                    double floor) {
  double best = floor;
  for (std::size_t j = 0; j < proposals.size(); ++j) {
    if (probabilities[j] > best) best = std::max(best, probabilities[j] * iou(box, proposals[j]));
  }
  return best;
}

double headBoxAgreement(const Box& box, const Box& decoded, double floor) {
  return decoded.isValid() ? std::max(floor, iou(box, decoded)) : 1.0;
}

// One Sequential Importance Sampling step per tracked target (paper §4.2):
// predict with the flow, weigh by the observation likelihood, estimate, and
// resample when degenerate. The step is split into these calls so that the
// particles of every target are scored in one batch between predict and weigh.
void Tracker::moveTargets(const FrameInput& in, const AppearanceScorer& scorer,
                          const std::vector<CategoryScore>& proposal_scores) {
  // Only proposals above the floor can raise a particle's box term.
  std::vector<Box> agreeing;
  std::vector<double> agreeing_probability;
  for (std::size_t j = 0; j < in.proposals.size(); ++j) {
    if (proposal_scores[j].probability > params_.box_agreement_floor) {
      agreeing.push_back(in.proposals[j]);
      agreeing_probability.push_back(proposal_scores[j].probability);
    }
  }
  std::vector<Target*> moving;
  std::vector<ScoringRequest> requests;
  for (auto& t : targets_) {
    if (t->state != TrackState::kTracked) continue;
    if (in.flow) t->filter.predict(*in.flow, in.frame);
    moving.push_back(t.get());
    requests.push_back({t->id, t->component, t->filter.particles()});
  }
  if (requests.empty()) return;
  // All particles of all targets in one batch.
  const std::vector<TargetScores> scores = scorer.scoreTargets(requests);
  for (std::size_t k = 0; k < moving.size(); ++k) {
    Target& t = *moving[k];
    const std::vector<Box>& particles = t.filter.particles();
    const std::vector<Box> decoded =
        params_.head_box_floor < 1 ? scorer.decodedBoxes(particles, t.component) : std::vector<Box>();
    std::vector<double> likelihood(scores[k].target.size());
    for (std::size_t p = 0; p < likelihood.size(); ++p) {
      likelihood[p] = observationLikelihood(scores[k].target[p], scores[k].category[p]) *
                      boxAgreement(particles[p], agreeing, agreeing_probability, params_.box_agreement_floor);
      if (!decoded.empty()) likelihood[p] *= headBoxAgreement(particles[p], decoded[p], params_.head_box_floor);
    }
    t.filter.weigh(likelihood);
    t.box = t.filter.estimate();
    t.filter.resampleIfDegenerate(in.frame);
  }
}

// Returns the detections no tracked target took.
std::vector<Detection> Tracker::supportWithDetections(const FrameInput& in,
                                                      const std::vector<CategoryScore>& proposal_scores) {
  std::vector<Target*> tracked;
  for (auto& t : targets_) {
    if (t->state == TrackState::kTracked) tracked.push_back(t.get());
  }
  const std::vector<Detection> detections =
      detectionsAbove(in.proposals, proposal_scores, params_.support_threshold, params_.detection_nms_iou);
  if (tracked.empty() || detections.empty()) return detections;
  Eigen::MatrixXd cost(static_cast<Eigen::Index>(tracked.size()), static_cast<Eigen::Index>(detections.size()));
  for (std::size_t i = 0; i < tracked.size(); ++i) {
    for (std::size_t j = 0; j < detections.size(); ++j) {
      cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = 1.0 - iou(tracked[i]->box, detections[j].box);
    }
  }
  std::vector<char> taken(detections.size(), 0);
  for (const auto& [i, j] : matchWithGate(cost, 1.0 - params_.support_iou)) {
    Target& t = *tracked[i];
    const Box& d = detections[j].box;
    const double a = params_.support_box_weight;
    t.box = {a * d.x + (1 - a) * t.box.x, a * d.y + (1 - a) * t.box.y, a * d.w + (1 - a) * t.box.w,
             a * d.h + (1 - a) * t.box.h};
    t.filter.reset(t.box, in.frame);
    t.supported = true;
    taken[j] = 1;
  }
  std::vector<Detection> left;
  for (std::size_t j = 0; j < detections.size(); ++j) {
    if (!taken[j]) left.push_back(detections[j]);
  }
  return left;
}

// Lost targets and the detections left are matched one to one on the own
// models (paper §4.3's re-initialisation by the target's own detector): a pair
// is allowed within reacquire_radius box sizes and the height bounds, with
// an own probability above reacquire_threshold, and the matching maximises
// the pairs, then their summed probability.
void Tracker::reacquireOnDetections(const AppearanceScorer& scorer, const std::vector<Detection>& detections,
                                    int frame) {
  std::vector<Target*> lost;
  std::vector<ScoringRequest> requests;
  for (auto& t : targets_) {
    if (t->state != TrackState::kLost) continue;
    lost.push_back(t.get());
    ScoringRequest r{t->id, t->component, {}};
    for (const Detection& d : detections) r.boxes.push_back(d.box);
    requests.push_back(std::move(r));
  }
  if (lost.empty()) return;
  std::vector<char> refound(lost.size(), 0);
  if (!detections.empty()) {
    const std::vector<TargetScores> scores = scorer.scoreTargets(requests);
    // Forbidden pairs cost more than any gate.
    Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(lost.size()),
                                                     static_cast<Eigen::Index>(detections.size()), 2.0);
    for (std::size_t k = 0; k < lost.size(); ++k) {
      const Target& t = *lost[k];
      for (std::size_t j = 0; j < detections.size(); ++j) {
        if (inReacquireWindow(detections[j].box, t.box, params_) && scores[k].target[j] > params_.reacquire_threshold) {
          cost(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) = 1.0 - scores[k].target[j];
        }
      }
    }
    for (const auto& [k, j] : matchWithGate(cost, 1.0 - params_.reacquire_threshold)) {
      Target& t = *lost[k];
      t.refind(detections[j].box, observationLikelihood(scores[k].target[j], scores[k].category[j]), frame);
      t.supported = true;
      refound[k] = 1;
    }
  }
  for (std::size_t k = 0; k < lost.size(); ++k) {
    if (!refound[k] && ++lost[k]->lost_frames > params_.max_lost_frames) lost[k]->state = TrackState::kEnded;
  }
}

void Tracker::reacquireLost(const FrameInput& in, const AppearanceScorer& scorer) {
  std::vector<Target*> lost;
  std::vector<ScoringRequest> requests;
  for (auto& t : targets_) {
    if (t->state != TrackState::kLost) continue;
    ScoringRequest r{t->id, t->component, {}};
    for (const Box& p : in.proposals) {
      if (inReacquireWindow(p, t->box, params_)) r.boxes.push_back(p);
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
      t.refind(requests[k].boxes[best], observationLikelihood(scores[k].target[best], scores[k].category[best]),
               in.frame);
    } else if (++t.lost_frames > params_.max_lost_frames) {
      t.state = TrackState::kEnded;
    }
  }
}

void Tracker::detectNewTargets(const FrameInput& in, const std::vector<CategoryScore>& proposal_scores) {
  for (const Detection& d :
       detectionsAbove(in.proposals, proposal_scores, params_.detection_threshold, params_.detection_nms_iou)) {
    const Box& box = d.box;
    const bool overlaps = std::any_of(targets_.begin(), targets_.end(), [&](const auto& t) {
      return t->state != TrackState::kEnded && iou(t->box, box) > params_.new_target_max_iou;
    });
    if (overlaps) continue;
    const int id = next_id_++;
    auto t = std::unique_ptr<Target>(
        new Target{id, d.component,
                   ParticleFilter(params_.particle_filter, box, static_cast<uint64_t>(params_.seed), id, in.frame),
                   TrackState::kTracked, box, d.score, 0, 0, 0, true});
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

void Tracker::verifyWithOwnModels(const FrameInput& in, const AppearanceScorer& scorer) {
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
    t.score = observationLikelihood(own, scores[k].category[0]);
    t.unsupported_frames = t.supported ? 0 : t.unsupported_frames + 1;
    if (t.supported) t.supported_frames = std::min(t.supported_frames + 1, params_.min_supported_frames);
    const bool unconfirmed =
        (params_.max_unsupported_frames >= 0 && t.unsupported_frames > params_.max_unsupported_frames) ||
        (!t.supported && t.supported_frames < params_.min_supported_frames) ||
        (params_.lost_leaving_image && reachesOutsideImage(t.box, in));
    const bool rejected =
        own < params_.lost_threshold || scores[k].category[0] < params_.lost_category_threshold || unconfirmed;
    // The detector's word outweighs the models' in a frame it finds the
    // target (only detection support marks a tracked target supported).
    if (rejected && !t.supported) {
      t.state = TrackState::kLost;
      t.lost_frames = 0;
    } else {
      t.filter.markSuccessfulUpdate();
    }
  }
}

std::vector<TrackedObject> Tracker::currentTracks() const {
  std::vector<TrackedObject> tracks;
  for (const auto& t : targets_) tracks.push_back({t->id, t->box, t->score, t->state});
  return tracks;
}

// Training windows of every target that is not lost (paper §3.2): its
// estimate is the positive of a tracked target; an ended one only tells the
// learner to drop its model.
std::vector<SampleBoxes> Tracker::mineSamples(const FrameInput& in,
                                              const std::vector<CategoryScore>& proposal_scores) const {
  std::vector<Box> positives;
  for (const auto& t : targets_) {
    if (t->state == TrackState::kTracked) positives.push_back(t->box);
  }
  std::vector<SampleBoxes> samples;
  for (const auto& t : targets_) {
    if (t->state == TrackState::kLost) continue;
    SampleBoxes s;
    s.target_id = t->id;
    s.is_new = t->is_new;
    s.has_ended = t->state == TrackState::kEnded;
    s.component = t->component;
    if (t->state == TrackState::kTracked) {
      s.positives.push_back(t->box);
      s.negatives = mineNegatives(*t, in, positives, proposal_scores);
    }
    samples.push_back(std::move(s));
  }
  return samples;
}

// "No teleportation, no cloning" (paper §3.2, after P-N learning): windows
// around the target, windows elsewhere among the proposals (the category
// model's best first, then random ones), and the other targets' positives.
std::vector<Box> Tracker::mineNegatives(const Target& target, const FrameInput& in, const std::vector<Box>& positives,
                                        const std::vector<CategoryScore>& proposal_scores) const {
  std::vector<Box> negatives;
  const Box& box = target.box;
  Rng rng = Rng::forStream(static_cast<uint64_t>(params_.seed), static_cast<uint64_t>(target.id),
                           streamOf(in.frame, RngStream::kNegatives));
  const Box frame_box{0, 0, static_cast<double>(in.image_width), static_cast<double>(in.image_height)};
  auto acceptable = [&](const Box& b) {
    return b.isValid() && intersectionOverOwnArea(b, frame_box) > params_.negative_min_inside &&
           iou(b, box) < params_.negative_max_iou;
  };
  // No teleportation: windows around the target that do not cover it.
  const double dx = params_.near_negative_max_dx, dy = params_.near_negative_max_dy;
  for (int attempt = 0; attempt < params_.near_negative_attempts * params_.negatives_near &&
                        static_cast<int>(negatives.size()) < params_.negatives_near;
       ++attempt) {
    const double scale = std::exp((rng.uniform() - 0.5) * params_.near_negative_log_scale_range);
    const double w = box.w * scale, h = box.h * scale;
    const Box b{box.cx() + (rng.uniform() * 2 * dx - dx) * box.w - w / 2,
                box.cy() + (rng.uniform() * 2 * dy - dy) * box.h - h / 2, w, h};
    if (acceptable(b)) negatives.push_back(b);
  }
  // Windows elsewhere in the frame, from the proposals: first the ones the
  // category model likes most away from every target, then random ones.
  std::vector<int> far;
  for (std::size_t i = 0; i < in.proposals.size(); ++i) {
    const Box& p = in.proposals[i];
    const bool on_target = std::any_of(positives.begin(), positives.end(),
                                       [&](const Box& b) { return iou(p, b) >= params_.negative_max_iou; });
    if (acceptable(p) && !on_target) far.push_back(static_cast<int>(i));
  }
  std::stable_sort(far.begin(), far.end(),
                   [&](int a, int b) { return proposal_scores[a].probability > proposal_scores[b].probability; });
  const int hard = static_cast<int>(std::lround(params_.hard_negative_fraction * params_.negatives_far));
  for (int k = 0; k < hard && !far.empty(); ++k) {
    negatives.push_back(in.proposals[far.front()]);
    far.erase(far.begin());
  }
  for (int k = hard; k < params_.negatives_far && !far.empty(); ++k) {
    const std::size_t pick = rng.below(far.size());
    negatives.push_back(in.proposals[far[pick]]);
    far.erase(far.begin() + static_cast<std::ptrdiff_t>(pick));
  }
  // No cloning: the other targets' positives.
  for (const Box& other : positives) {
    if (other != box && iou(other, box) < params_.negative_max_iou) negatives.push_back(other);
  }
  return negatives;
}

void Tracker::saveState(CheckpointWriter& out) const {
  out.str("tracking::Tracker");
  out.i32(next_id_);
  out.u64(overlap_frames_.size());
  for (const auto& [pair, frames] : overlap_frames_) {
    out.i32(pair.first);
    out.i32(pair.second);
    out.i32(frames);
  }
  out.u64(targets_.size());
  for (const auto& t : targets_) {
    out.i32(t->id);
    out.i32(t->component);
    out.u8(static_cast<uint8_t>(t->state));
    saveBox(out, t->box);
    out.f64(t->score);
    out.i32(t->lost_frames);
    out.i32(t->unsupported_frames);
    out.i32(t->supported_frames);
    out.u8(t->is_new ? 1 : 0);
    t->filter.saveState(out);
  }
}

void Tracker::restoreState(CheckpointReader& in) {
  if (in.str("section") != "tracking::Tracker") in.fail("section", "expected the tracker's state");
  const int next_id = in.i32("next target id", 1, 1 << 30);
  std::map<std::pair<int, int>, int> overlaps;
  const uint64_t overlap_count = in.u64("overlapping pairs");
  for (uint64_t k = 0; k < overlap_count; ++k) {
    const int a = in.i32("overlapping target", 1, next_id - 1);
    const int b = in.i32("overlapping target", 1, next_id - 1);
    overlaps[{a, b}] = in.i32("overlap frames", 0, 1 << 30);
  }
  std::vector<std::unique_ptr<Target>> targets;
  const uint64_t target_count = in.u64("targets");
  for (uint64_t k = 0; k < target_count; ++k) {
    const int id = in.i32("target id", targets.empty() ? 1 : targets.back()->id + 1, next_id - 1);
    const int component = in.i32("target component", 0, 1 << 20);
    const uint8_t state = in.u8("target state");
    if (state > static_cast<uint8_t>(TrackState::kEnded))
      in.fail("target state", "unknown state " + std::to_string(state));
    const Box box = restoreBox(in, "target box");
    const double score = in.f64("target score");
    const int lost_frames = in.i32("target lost frames", 0, 1 << 30);
    const int unsupported_frames = in.i32("target unsupported frames", 0, 1 << 30);
    const int supported_frames = in.i32("target supported frames", 0, 1 << 30);
    const bool is_new = in.u8("target is new") != 0;
    ParticleFilter filter = ParticleFilter::restoreState(params_.particle_filter, in);
    targets.push_back(
        std::unique_ptr<Target>(new Target{id, component, std::move(filter), static_cast<TrackState>(state), box, score,
                                           lost_frames, unsupported_frames, supported_frames, is_new}));
  }
  next_id_ = next_id;
  overlap_frames_ = std::move(overlaps);
  targets_ = std::move(targets);
}

}  // namespace odamot::tracking
