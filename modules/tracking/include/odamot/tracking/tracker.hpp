#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "odamot/common/checkpoint.hpp"
#include "odamot/common/config.hpp"
#include "odamot/flow/flow_field.hpp"
#include "odamot/tracking/appearance_scorer.hpp"
#include "odamot/tracking/detections.hpp"
#include "odamot/tracking/particle_filter.hpp"
#include "odamot/tracking/tracked_object.hpp"

namespace odamot::tracking {

struct TrackerParams {
  ParticleFilterParams particle_filter;
  // New targets: proposals whose category probability under w_bar(t-1)
  // exceeds this, after NMS, ...
  double detection_threshold = 0.6;
  double detection_nms_iou = 0.3;
  // ... and that overlap no live or lost target by more than this IoU.
  double new_target_max_iou = 0.3;
  // A tracked target whose own probability at its estimate falls below this
  // is lost (paper §4.3): 0.5 is where its logistic model rejects the window.
  double lost_threshold = 0.5;
  // ... or whose category probability there falls below this: an instance
  // model adapted for a few frames can still accept the background a person
  // has left, the category model does not (0: the paper's test alone).
  double lost_category_threshold = 0.0;
  // A lost target is re-found by the best proposal within this distance of
  // its last box (in box sizes), of a height between reacquire_min_scale and
  // reacquire_max_scale times its last height (exclusive), whose own
  // probability exceeds the threshold; with detection support on
  // (support_iou > 0), only the detections no tracked target took are
  // candidates (below), since the own model alone, like the head it starts
  // from, cannot tell box sizes apart.
  double reacquire_threshold = 0.5;
  double reacquire_radius = 1.0;
  double reacquire_min_scale = 0.5;
  double reacquire_max_scale = 2.0;
  // T (paper §4.3): a lost target ends after more than T failed frames; two
  // tracks overlapping by more than `merge_iou` for more than T frames merge.
  int max_lost_frames = 3;
  // With detection support on, a tracked target that no detection supported
  // for more than this many frames in a row is lost, as one its models reject
  // (negative: off). The particles and the own model bridge the detector's
  // gaps, but a target the detector never confirms again is not followed on
  // the own model alone.
  int max_unsupported_frames = -1;
  // ... and a target supported in fewer than this many frames since it
  // started is lost in its first frame without one (0: off): a new target
  // rests on one detection, and its own model, warm-started from the
  // category model that fired, cannot yet vouch for it (as SORT's min_hits).
  int min_supported_frames = 0;
  // ... and a target no detection supports whose box reaches past the
  // image's left or right edge is lost (false: off): it is leaving the view,
  // where the detector falls silent first, while its own model, scoring the
  // cells of the part still inside, goes on accepting it. Not the top and
  // bottom edges: the bottom one cuts people close to the camera who are
  // still in view (checked on KITTI 0017, docs/results.md).
  bool lost_leaving_image = false;
  double merge_iou = 0.3;
  int merge_frames = 3;
  // Negatives per target and frame (paper §3.2, "no teleportation, no
  // cloning"): windows around the target, windows elsewhere, and the other
  // targets' positives. Negative windows overlap the target by < negative_max_iou
  // and lie inside the image by more than negative_min_inside of their area.
  int negatives_near = 8;
  int negatives_far = 8;
  double negative_max_iou = 0.3;
  double negative_min_inside = 0.5;
  // A near negative is the target's box scaled by exp(U(-s/2, s/2)) with s =
  // near_negative_log_scale_range, its centre moved by U(-dx, dx) box widths
  // and U(-dy, dy) box heights (dx = near_negative_max_dx, dy = near_negative_max_dy).
  // A window that overlaps the target too much is drawn again, up to
  // near_negative_attempts times negatives_near draws in all.
  double near_negative_log_scale_range = 0.8;
  double near_negative_max_dx = 1.5;
  double near_negative_max_dy = 1.0;
  int near_negative_attempts = 10;
  // Share of the far negatives that are the proposals the category model
  // scores highest away from every tracked target (its would-be false
  // alarms, as in P-N learning); the rest are drawn at random.
  double hard_negative_fraction = 0.5;
  // The particle likelihood's box term (a departure from paper §4.1, which
  // scores a window by the linear models alone): a linear head that scores a
  // box by its centre cell cannot tell box sizes apart, so each particle is
  // also weighed by how well it agrees with the frame's proposals, the boxes
  // the detector itself decoded: A(x) = max(box_agreement_floor,
  // max_j P(x_j | z; w_bar) IoU(x, x_j)). The floor keeps a target whose
  // detector is silent (occlusion) on its own models; 1 switches the term off.
  double box_agreement_floor = 1.0;
  // The particle likelihood's scale term (a departure from paper §4.1, as
  // the box term): a ConvNet head scores a box by its centre cell alone, but
  // it also regresses the box of its anchor at that cell. Each particle is
  // weighed by H(x) = max(head_box_floor, IoU(x, b(x))), b(x) the box the
  // target's component decodes at the cell of x's centre
  // (AppearanceScorer::decodedBoxes): particles of the size the detector
  // reads at their centre weigh more. 1 switches the term off; detectors
  // without box regression decode nothing and leave H = 1.
  double head_box_floor = 1.0;
  // Detection support (a departure from the paper): after the particle
  // step, tracked targets and the frame's detections (proposals whose
  // category probability exceeds support_threshold, after NMS) are matched
  // one to one (Hungarian on IoU, pairs below support_iou forbidden), and a
  // matched target takes the detection's box (support_box_weight) and
  // re-centres its particles on it. The detector localises better than the particle mean; targets
  // without a detection go on with their particles and their own models.
  // With it on, the detections lead the association: a supported target is
  // not lost in that frame (the detector has just found it there), and a
  // lost target is re-found only on a detection no tracked target took, one
  // target per detection (reacquireOnDetections), before new targets start
  // from the detections left. support_iou 0 switches it off.
  double support_threshold = 0.3;
  double support_iou = 0.0;
  // A supported target's box is support_box_weight times the detection's
  // plus the rest times its particle estimate, which carries the previous
  // frames' boxes forward: a one-frame smoothing of the detector's boxes,
  // whose size jitters from frame to frame (1: the detection's box).
  double support_box_weight = 1.0;
  // A proposal counts as a detection (new targets, support, re-finding on
  // detections) only if the generic detector's own score for it
  // (FrameInput::proposal_generic_scores) also reaches this (0: off).
  double generic_detection_threshold = 0.0;
  // Seed of every random draw (particles, negatives).
  int seed = 1;

  static TrackerParams fromConfig(const ConfigSection& section);
};

// Training windows the tracker mined for one target in one frame; the learner
// pools them from the same feature map.
struct SampleBoxes {
  int target_id = -1;
  bool is_new = false;
  bool has_ended = false;
  int component = 0;
  std::vector<Box> positives;
  std::vector<Box> negatives;
};

struct FrameInput {
  int frame = 0;
  int image_width = 0;
  int image_height = 0;
  std::vector<Box> proposals;
  const flow::FlowField* flow = nullptr;  // flow from frame - 1; null on the first frame
  // Empty, or per proposal the category component that alone scores it
  // (proposals::Proposal::component; -1: every component).
  std::vector<int> proposal_components;
  // Empty, or per proposal the proposal method's own score (for the heads:
  // YOLO's sigma(objectness) * sigma(class logit)).
  std::vector<double> proposal_generic_scores;
};

// The particle likelihood of paper §4.1: P(z_t | x_t) is proportional to
// P(x_t | z_t; w_i(t-1)) * P(x_t | z_t; w_bar(t-1)), a window that looks both
// like target i and like the category. It is also a track's output score.
inline double observationLikelihood(double target_probability, double category_probability) {
  return target_probability * category_probability;
}

// The box term of the particle likelihood (TrackerParams::box_agreement_floor):
// max(floor, max_j p_j IoU(box, proposals_j)) over the proposals and their
// category probabilities p_j.
double boxAgreement(const Box& box, const std::vector<Box>& proposals, const std::vector<double>& probabilities,
                    double floor);

// The scale term of the particle likelihood (TrackerParams::head_box_floor):
// max(floor, IoU(box, decoded)) with `decoded` the box the detector decodes
// at box's centre; 1 when it decodes none (an invalid box).
double headBoxAgreement(const Box& box, const Box& decoded, double floor);

struct FrameOutput {
  std::vector<TrackedObject> tracks;  // tracked, lost and (in their last frame) ended targets, by id
  std::vector<SampleBoxes> samples;   // by id
};

// The per-frame algorithm of the paper (Algorithm 1): move targets with their
// particle filters, detect new ones with w_bar(t-1), merge, check each target
// with its own detector (lost / re-found / ended), and mine training samples.
class Tracker {
 public:
  explicit Tracker(TrackerParams params);
  ~Tracker();
  Tracker(Tracker&&) noexcept;
  Tracker& operator=(Tracker&&) noexcept;

  FrameOutput update(const FrameInput& input, const AppearanceScorer& scorer);

  const TrackerParams& params() const { return params_; }

  // Everything the next frames' outputs depend on, for a restarted tracker's
  // checkpoint: every target (its id, component, state, box, score, lost
  // count, particle filter), the overlap counts of merging, the next id. The
  // random draws need nothing: they come from streams keyed by (seed,
  // target, frame). restoreState() replaces the tracker's state with what it
  // reads and throws CheckpointError for anything inconsistent.
  void saveState(CheckpointWriter& out) const;
  void restoreState(CheckpointReader& in);

 private:
  struct Target;
  void moveTargets(const FrameInput& in, const AppearanceScorer& scorer,
                   const std::vector<CategoryScore>& proposal_scores);
  void reacquireLost(const FrameInput& in, const AppearanceScorer& scorer);
  void reacquireOnDetections(const AppearanceScorer& scorer, const std::vector<Detection>& detections, int frame);
  std::vector<Detection> supportWithDetections(const FrameInput& in, const std::vector<CategoryScore>& proposal_scores);
  void detectNewTargets(const FrameInput& in, const std::vector<CategoryScore>& proposal_scores);
  void mergeOverlapping();
  void verifyWithOwnModels(const FrameInput& in, const AppearanceScorer& scorer);
  std::vector<TrackedObject> currentTracks() const;
  std::vector<SampleBoxes> mineSamples(const FrameInput& in, const std::vector<CategoryScore>& proposal_scores) const;
  std::vector<Box> mineNegatives(const Target& target, const FrameInput& in, const std::vector<Box>& positives,
                                 const std::vector<CategoryScore>& proposal_scores) const;

  TrackerParams params_;
  std::vector<std::unique_ptr<Target>> targets_;  // by id
  std::map<std::pair<int, int>, int> overlap_frames_;
  int next_id_ = 1;
};

}  // namespace odamot::tracking
