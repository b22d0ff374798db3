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
};

// Paper Eq. (3), the category adapter: the running mean of all instance models,
//   w_bar(t) = (N_bar(t-1) w_bar(t-1) + sum_i w_i(t)) / (N_bar(t-1) + N_t),
// with `targets` the N_t models updated in frame t (weights and bias alike).
// Returns `previous` when there are none.
// (With LearnerParams::category_background_negatives_only the N_t models are
// the targets' category shares, categoryShareSamples.)
LinearModel updateCategoryMean(const LinearModel& previous, double previous_count,
                               const std::vector<const LinearModel*>& targets);

// The samples a target's category share learns from
// (LearnerParams::category_background_negatives_only): its positives and the
// negatives `generic` (the pre-trained category component) rejects, P < 0.5.
TargetSamples categoryShareSamples(const TargetSamples& samples, const LinearModel& generic);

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
  // The targets' category shares (empty unless
  // category_background_negatives_only and adapt_category).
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
  bool keepsCategoryShares() const { return params_.adapt_category && params_.category_background_negatives_only; }

  std::vector<LinearModel> zero_models_;  // per component: CFT's initial models
  int frames_ = 0;                        // frames updated so far: the SGD order's stream
};

}  // namespace odamot::learning
