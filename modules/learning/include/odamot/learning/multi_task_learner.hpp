#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include <Eigen/Core>

#include "odamot/common/checkpoint.hpp"
#include "odamot/common/config.hpp"
#include "odamot/detector/linear_model.hpp"
#include "odamot/features/extractor.hpp"

namespace odamot::learning {

using detector::LinearModel;

struct LearnerParams {
  // The three switches of the paper's variants (Table 2) are set by the
  // profile's `mode` (pipeline::PipelineParams::setMode), never by config
  // keys: fromConfig rejects them with a message saying so.
  //
  // Paper §3.2: a new target starts from the category model (CIT, ODAMOT) or
  // from zero (CFT).
  bool warm_start = true;
  // Paper Eq. (2): the term lambda * Omega_t that pulls each target towards
  // w_bar(t-1) (ODAMOT). Off: Eq. (1) without it, L_t alone, so each target
  // is an independent logistic regression (CIT, CFT) whose only
  // regularisation is the few SGD steps per frame.
  bool multi_task = true;
  // Paper Eq. (3): w_bar(t) becomes the running mean of the target models
  // (ODAMOT). Off: the category model stays the pre-trained one.
  bool adapt_category = true;
  // lambda of Eq. (1) (unused without the multi-task term).
  double lambda = 1.0;
  // Constant SGD step. The paper's 1e-5 suits its L2-normalised Fisher
  // vectors and many steps; fhog descriptors with 5 epochs per frame need
  // 1e-3 (tuned on synthetic validation seeds, docs/results.md).
  double learning_rate = 1e-3;
  // Passes over the frame's samples per update.
  int epochs = 5;
  // Weight the positive and negative samples of each target so both classes
  // contribute equally to its loss (one positive meets many negatives).
  bool balance_classes = true;
  // Count given to the pre-trained category model in Eq. (3) (N_bar(t0)); 0
  // is the paper's choice: w_bar(t) is the mean of the instance models only.
  double category_prior_count = 0;
  // What Eq. (3) averages (a departure from the paper when on). Off: the
  // target models w_i themselves, as the paper writes it. On: each target's
  // category share c_i, a second model trained like w_i (the same warm start,
  // anchor w_bar(t-1), steps and sample order) on its positives and only the
  // negatives the pre-trained category model rejects (P < 0.5: its
  // background). The negatives it accepts (the other targets, people nobody
  // tracks, windows on the target itself) tell this person from other
  // people: w_i learns to reject them, but a mean of models that reject them
  // rejects people in general (docs/results.md, "what TUD-Campus's false
  // positives are"). Eq. (3) then adapts the category towards the scene's
  // people (paper §3.3: to lower the miss rate) and leaves rejecting
  // what the generic detector accepts to the target models.
  bool category_background_negatives_only = false;
  // Also category shares (a departure from the paper when > 0): each share
  // learns without the negatives the proposal method's own score accepts,
  // at or above this (the heads: YOLO's sigmoid(objectness) * sigmoid(class
  // logit), TargetSamples::negative_proposal_scores); the other negatives
  // (near windows, other targets, the proposals it doubts) stay. On these
  // sequences the hard negatives are mostly people nobody tracks, which YOLO
  // accepts; the category should not learn to reject them, the target
  // models still do. 0: off. With category_background_negatives_only too, a
  // negative either rule leaves out is left out.
  double category_share_detection_threshold = 0;
  // The largest step Eq. (3) takes per frame (a departure from the paper
  // when below 1): w_bar(t) = w_bar(t-1) + s (m_t - w_bar(t-1)), m_t the
  // mean of the N_t models averaged, s = min(N_t / (N_bar(t-1) + N_t),
  // category_max_step). The running mean's own step is largest in the first
  // frames (few models, small N_bar: 3 targets against the prior count 10
  // move w_bar 23 % of the way), where the instance models have seen only a
  // few windows; bounded, the first frames cannot pull w_bar far, and once
  // N_bar is large the step is the running mean's again. N_bar still counts
  // every model averaged. 1: Eq. (3) itself.
  double category_max_step = 1;
  // Seed of the SGD sample order.
  uint64_t seed = 1;
  // Samples of a target never announced as new: an error (false), or the
  // target is taken up as if new (true). Not a config key: the learner node
  // sets it at real rate, where it may have skipped the frame in which the
  // tracker announced the target (or was restarted meanwhile).
  bool adopt_unannounced_targets = false;

  static LearnerParams fromConfig(const ConfigSection& section);
};

// One target's training windows in one frame, already pooled (paper §3.2:
// the estimate is the positive, negatives follow "no teleportation, no cloning").
struct TargetSamples {
  int target_id = -1;
  // The target appeared in this frame: its model is initialised first.
  bool is_new = false;
  // The target ended in this frame: its model is dropped after the update
  // (its past contributions to w_bar stay).
  bool has_ended = false;
  // Category component that detected the target; a target keeps it for life.
  int component = 0;
  features::DescriptorMatrix positives;
  features::DescriptorMatrix negatives;
  // Per negative, the proposal method's own score when the window is one of
  // the frame's proposals, NaN when it is not (near windows, other targets);
  // empty: not known (no negative is then a detection for
  // LearnerParams::category_share_detection_threshold).
  std::vector<double> negative_proposal_scores;
};

// Paper Eq. (3), the category adapter: the running mean of all instance models,
//   w_bar(t) = (N_bar(t-1) w_bar(t-1) + sum_i w_i(t)) / (N_bar(t-1) + N_t),
// with `targets` the N_t models updated in frame t (weights and bias alike).
// Returns `previous` when there are none.
// (With LearnerParams::category_background_negatives_only the N_t models are
// the targets' category shares, categoryShareSamples.)
LinearModel updateCategoryMean(const LinearModel& previous, double previous_count,
                               const std::vector<const LinearModel*>& targets);

// Eq. (3) with its step bounded (LearnerParams::category_max_step): the
// running mean's step s = N_t / (N_bar(t-1) + N_t), at most max_step:
// w_bar(t) = w_bar(t-1) + s (m_t - w_bar(t-1)), m_t the mean of `targets`.
// Where the bound does not bite it is updateCategoryMean, to the bit. Returns
// `previous` when there are none.
LinearModel updateCategoryBoundedStep(const LinearModel& previous, double previous_count,
                                      const std::vector<const LinearModel*>& targets, double max_step);

// The samples a target's category share learns from
// (LearnerParams::category_background_negatives_only): its positives and the
// negatives `generic` (the pre-trained category component) rejects, P < 0.5.
TargetSamples categoryShareSamples(const TargetSamples& samples, const LinearModel& generic);

// The samples without the negatives the proposal method itself detects
// (LearnerParams::category_share_detection_threshold): those whose
// negative_proposal_scores entry is >= `threshold`. Throws
// std::invalid_argument when the scores do not match the negatives.
TargetSamples withoutDetectedNegatives(const TargetSamples& samples, double threshold);

// Joint on-line learning of all target models with mean regularisation, and
// the category adapter (paper §3.2-3.3).
//
// Per frame t, with w_bar(t-1) fixed, the objective of Eq. (1)-(2) separates into
// one term per target i:
//   (1/N_t) [ (1/n_i) sum_k l(x_ik, y_ik, w_i) + (lambda/2) ||w_i - w_bar_c(t-1)||^2 ]
// so plain SGD on each target's term, in a seeded sample order, minimises the
// joint objective (the constant 1/N_t is folded into the step). The coupling
// between targets is w_bar, recomputed after the update by Eq. (3)
// (updateCategoryMean).
//
// Biases: each target's bias is learned by SGD on the loss only and is not
// pulled towards the category bias (a target's operating point is its own);
// the category bias is the running mean of the target biases, like the weights.
//
// Models are logistic: P = sigma(w . x + b). A calibrated component
// (P = sigma(a s + b'), e.g. an imported DPM root filter) is folded on
// construction, w <- a w and b <- a b + b', which keeps its probabilities.
//
// Multi-component category models (e.g. DPM components of different aspect
// ratios and sizes) keep one running mean and count per component; a target
// is warm-started from, regularised towards and averaged into its own.
class MultiTaskLearner {
 public:
  MultiTaskLearner(LearnerParams params, std::vector<LinearModel> category_components);

  // One frame's update: initialise new targets (initialTargetModel), run SGD
  // on all targets with samples, update the category model (Eq. (3),
  // updateCategoryMean), drop ended targets.
  void update(const std::vector<TargetSamples>& frame_samples);

  // The warm start (paper §3.2): a new target's model w_i(t0) is the current
  // category model of its component (CIT, ODAMOT), or zero (CFT).
  LinearModel initialTargetModel(int component) const;

  const std::vector<LinearModel>& categoryModels() const { return category_; }
  // N_bar(t) of component c: instance models averaged into w_bar so far.
  double categoryCount(int component) const { return category_count_.at(component); }
  const std::map<int, LinearModel>& targetModels() const { return targets_; }
  // The targets' category shares (empty unless adapt_category and
  // category_background_negatives_only or category_share_detection_threshold).
  const std::map<int, LinearModel>& categoryShares() const { return category_shares_; }
  int targetComponent(int target_id) const { return target_component_.at(target_id); }
  const LearnerParams& params() const { return params_; }

  // Everything the next frames depend on, for a restarted learner's
  // checkpoint: w_bar(t) and N_bar(t) per component, every live target's
  // model, category share (if kept) and component, and the frame count that keys the SGD order's
  // stream. The learner that restores must be built from the same profile
  // (the pre-trained components give the models' feature kind and
  // geometry); restoreState() replaces its state and throws CheckpointError
  // for a state that does not fit them.
  void saveState(CheckpointWriter& out) const;
  void restoreState(CheckpointReader& in);

  // The frame objective of one target (Eq. (1)-(2) without the 1/N_t factor),
  // and its gradient w.r.t. (weights, bias), the mean of the sample gradients
  // that SGD steps along; exposed for tests.
  double targetObjective(const LinearModel& model, const TargetSamples& samples, const LinearModel& anchor) const;
  LinearModel targetGradient(const LinearModel& model, const TargetSamples& samples, const LinearModel& anchor) const;

 private:
  struct WeightedSample {
    const float* x;
    double label;
    double weight;
  };
  std::vector<WeightedSample> weightedSamples(const TargetSamples& samples) const;
  // The gradient of sample k's term c_k l(w . x_k + b, y_k) + (lambda/2)
  // ||w - anchor||^2, whose mean over k is the target's objective, into
  // `gradient` (sized like `model`).
  void sampleGradient(const LinearModel& model, const WeightedSample& sample, const LinearModel& anchor,
                      LinearModel& gradient) const;
  void runSgd(LinearModel& model, const TargetSamples& samples, const LinearModel& anchor, uint64_t stream) const;

  LearnerParams params_;
  std::vector<LinearModel> category_;
  std::vector<double> category_count_;
  std::map<int, LinearModel> targets_;
  std::map<int, LinearModel> category_shares_;
  std::map<int, int> target_component_;
  std::vector<LinearModel> generic_;  // per component: the pre-trained model, folded
  double regularisation() const { return params_.multi_task ? params_.lambda : 0.0; }
  bool keepsCategoryShares() const {
    return params_.adapt_category &&
           (params_.category_background_negatives_only || params_.category_share_detection_threshold > 0);
  }
  // What target `samples`' category share learns from.
  TargetSamples shareSamples(const TargetSamples& samples) const;

  std::vector<LinearModel> zero_models_;  // per component: CFT's initial models
  int frames_ = 0;                        // frames updated so far: the SGD order's stream
};

}  // namespace odamot::learning
