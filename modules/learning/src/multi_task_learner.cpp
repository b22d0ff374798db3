#include "odamot/learning/multi_task_learner.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "odamot/common/random.hpp"

namespace odamot::learning {
namespace {

// d/ds log(1 + exp(-y s)) = -y sigma(-y s), computed without overflow.
double logisticLossDerivative(double score, double label) {
  const double m = -label * score;
  const double sig = m >= 0 ? 1.0 / (1.0 + std::exp(-m)) : std::exp(m) / (1.0 + std::exp(m));
  return -label * sig;
}

double logisticLoss(double score, double label) {
  const double m = -label * score;
  return m > 0 ? m + std::log1p(std::exp(-m)) : std::log1p(std::exp(m));
}

void checkDescriptors(const features::DescriptorMatrix& m, int dim, int target_id, const char* what) {
  if (m.rows() > 0 && m.cols() != dim) {
    throw std::invalid_argument("MultiTaskLearner: target " + std::to_string(target_id) + ": " + what + " have " +
                                std::to_string(m.cols()) + " dimensions, the models have " + std::to_string(dim));
  }
  if (!m.allFinite()) {
    throw std::invalid_argument("MultiTaskLearner: target " + std::to_string(target_id) + ": " + what +
                                " contain non-finite values");
  }
}

// A model of `like`'s kind and geometry with the weights and bias read from `in`.
LinearModel restoreModel(CheckpointReader& in, const LinearModel& like, const char* what) {
  const std::vector<double> weights = in.f64s(what);
  if (weights.size() != static_cast<std::size_t>(like.weights.size())) {
    in.fail(what, std::to_string(weights.size()) + " weights, the profile's models have " +
                      std::to_string(like.weights.size()));
  }
  LinearModel model = like;
  model.weights = Eigen::Map<const Eigen::VectorXd>(weights.data(), static_cast<Eigen::Index>(weights.size()));
  model.bias = in.f64("bias");
  if (!model.weights.allFinite() || !std::isfinite(model.bias)) in.fail(what, "non-finite weights");
  return model;
}

// The sum of the weights and of the biases of `models`, each of `dim` weights.
struct ModelSum {
  Eigen::VectorXd weights;
  double bias = 0;
};

ModelSum sumOfModels(Eigen::Index dim, const std::vector<const LinearModel*>& models) {
  ModelSum sum{Eigen::VectorXd::Zero(dim)};
  for (const LinearModel* w : models) {
    sum.weights += w->weights;
    sum.bias += w->bias;
  }
  return sum;
}

}  // namespace

LinearModel updateCategoryMean(const LinearModel& previous, double previous_count,
                               const std::vector<const LinearModel*>& targets) {
  if (targets.empty()) return previous;
  const ModelSum sum = sumOfModels(previous.weights.size(), targets);
  const double total = previous_count + static_cast<double>(targets.size());
  LinearModel mean = previous;
  mean.weights = (previous_count * previous.weights + sum.weights) / total;
  mean.bias = (previous_count * previous.bias + sum.bias) / total;
  return mean;
}

LinearModel updateCategoryBoundedStep(const LinearModel& previous, double previous_count,
                                      const std::vector<const LinearModel*>& targets, double max_step) {
  if (targets.empty()) return previous;
  const double n = static_cast<double>(targets.size());
  if (n / (previous_count + n) <= max_step) return updateCategoryMean(previous, previous_count, targets);
  const ModelSum sum = sumOfModels(previous.weights.size(), targets);
  LinearModel moved = previous;
  moved.weights = previous.weights + max_step * (sum.weights / n - previous.weights);
  moved.bias = previous.bias + max_step * (sum.bias / n - previous.bias);
  return moved;
}

namespace {

// `samples` with only the negatives `keep` accepts (by row), their proposal
// scores alongside.
template <typename Keep>
TargetSamples withNegativesWhere(const TargetSamples& samples, Keep keep) {
  const bool scored = !samples.negative_proposal_scores.empty();
  std::vector<Eigen::Index> kept;
  for (Eigen::Index r = 0; r < samples.negatives.rows(); ++r) {
    if (keep(r)) kept.push_back(r);
  }
  TargetSamples out = samples;  // every field as the target's, but the negatives
  out.negatives.resize(static_cast<Eigen::Index>(kept.size()), samples.negatives.cols());
  out.negative_proposal_scores.clear();
  for (std::size_t k = 0; k < kept.size(); ++k) {
    out.negatives.row(static_cast<Eigen::Index>(k)) = samples.negatives.row(kept[k]);
    if (scored) out.negative_proposal_scores.push_back(samples.negative_proposal_scores[kept[k]]);
  }
  return out;
}

void checkProposalScores(const TargetSamples& s) {
  if (!s.negative_proposal_scores.empty() &&
      s.negative_proposal_scores.size() != static_cast<std::size_t>(s.negatives.rows())) {
    throw std::invalid_argument("MultiTaskLearner: target " + std::to_string(s.target_id) + ": " +
                                std::to_string(s.negative_proposal_scores.size()) + " proposal scores for " +
                                std::to_string(s.negatives.rows()) + " negatives");
  }
}

}  // namespace

TargetSamples categoryShareSamples(const TargetSamples& samples, const LinearModel& generic) {
  return withNegativesWhere(samples, [&](Eigen::Index r) {
    return generic.probability(generic.score(samples.negatives.row(r))) < 0.5;
  });
}

TargetSamples withoutDetectedNegatives(const TargetSamples& samples, double threshold) {
  checkProposalScores(samples);
  if (samples.negative_proposal_scores.empty()) return samples;
  // A NaN score (not a proposal) compares false: the window stays.
  return withNegativesWhere(samples,
                            [&](Eigen::Index r) { return !(samples.negative_proposal_scores[r] >= threshold); });
}

LearnerParams LearnerParams::fromConfig(const ConfigSection& s) {
  LearnerParams p;
  // The variant switches are not keys: a profile's `mode` sets all three, so
  // a key here could only contradict it.
  for (const char* key : {"warm_start", "multi_task", "adapt_category"}) {
    if (s.has(key)) {
      throw ConfigError(s.where(key) +
                        ": the tracker variant is chosen by `mode` (odamot|cit|cft|sort), which sets "
                        "warm_start, multi_task and adapt_category; remove this key and set `mode` instead");
    }
  }
  s.read("lambda", p.lambda, Range<double>{0.0, 1e6});
  s.read("learning_rate", p.learning_rate, Range<double>{0.0, 10.0});
  s.read("epochs", p.epochs, Range<int>{0, 1000});
  s.read("balance_classes", p.balance_classes);
  s.read("category_prior_count", p.category_prior_count, Range<double>{0.0, 1e9});
  s.read("category_background_negatives_only", p.category_background_negatives_only);
  s.read("category_share_detection_threshold", p.category_share_detection_threshold, Range<double>{0.0, 1e9});
  s.read("category_max_step", p.category_max_step, Range<double>{0.0, 1.0});
  int seed = static_cast<int>(p.seed);
  s.read("seed", seed, Range<int>{0, 2147483647});
  p.seed = static_cast<uint64_t>(seed);
  s.finish();
  return p;
}

MultiTaskLearner::MultiTaskLearner(LearnerParams params, std::vector<LinearModel> category_components)
    : params_(params), category_(std::move(category_components)) {
  if (category_.empty()) throw std::invalid_argument("MultiTaskLearner: the category model has no component");
  category_count_.assign(category_.size(), params_.category_prior_count);
  for (LinearModel& c : category_) {
    if (c.calibration) {
      c.weights *= c.calibration->a;
      c.bias = c.calibration->a * c.bias + c.calibration->b;
      c.calibration.reset();
    }
    LinearModel zero = c;
    zero.weights.setZero();
    zero.bias = 0;
    zero_models_.push_back(std::move(zero));
  }
  generic_ = category_;
}

std::vector<MultiTaskLearner::WeightedSample> MultiTaskLearner::weightedSamples(const TargetSamples& s) const {
  const double n_pos = static_cast<double>(s.positives.rows()), n_neg = static_cast<double>(s.negatives.rows());
  const double n = n_pos + n_neg;
  const bool balance = params_.balance_classes && n_pos > 0 && n_neg > 0;
  const double w_pos = balance ? n / (2 * n_pos) : 1.0, w_neg = balance ? n / (2 * n_neg) : 1.0;
  std::vector<WeightedSample> out;
  out.reserve(static_cast<std::size_t>(n));
  for (Eigen::Index r = 0; r < s.positives.rows(); ++r) out.push_back({s.positives.row(r).data(), 1.0, w_pos});
  for (Eigen::Index r = 0; r < s.negatives.rows(); ++r) out.push_back({s.negatives.row(r).data(), -1.0, w_neg});
  return out;
}

double MultiTaskLearner::targetObjective(const LinearModel& model, const TargetSamples& samples,
                                         const LinearModel& anchor) const {
  const auto data = weightedSamples(samples);
  const int dim = static_cast<int>(model.weights.size());
  double loss = 0;
  for (const auto& d : data)
    loss += d.weight * logisticLoss(model.score(Eigen::Map<const Eigen::RowVectorXf>(d.x, dim)), d.label);
  if (!data.empty()) loss /= static_cast<double>(data.size());
  return loss + 0.5 * regularisation() * (model.weights - anchor.weights).squaredNorm();
}

void MultiTaskLearner::sampleGradient(const LinearModel& model, const WeightedSample& sample, const LinearModel& anchor,
                                      LinearModel& gradient) const {
  const Eigen::Map<const Eigen::RowVectorXf> x(sample.x, model.weights.size());
  const double dl = sample.weight * logisticLossDerivative(model.score(x), sample.label);
  gradient.weights = dl * x.cast<double>().transpose() + regularisation() * (model.weights - anchor.weights);
  gradient.bias = dl;
}

LinearModel MultiTaskLearner::targetGradient(const LinearModel& model, const TargetSamples& samples,
                                             const LinearModel& anchor) const {
  const auto data = weightedSamples(samples);
  LinearModel mean;
  mean.weights = Eigen::VectorXd::Zero(model.weights.size());
  LinearModel g = mean;
  for (const auto& d : data) {
    sampleGradient(model, d, anchor, g);
    mean.weights += g.weights;
    mean.bias += g.bias;
  }
  if (!data.empty()) {
    mean.weights /= static_cast<double>(data.size());
    mean.bias /= static_cast<double>(data.size());
  } else {
    mean.weights = regularisation() * (model.weights - anchor.weights);
  }
  return mean;
}

void MultiTaskLearner::runSgd(LinearModel& model, const TargetSamples& samples, const LinearModel& anchor,
                              uint64_t stream) const {
  const auto data = weightedSamples(samples);
  if (data.empty()) return;
  const double eta = params_.learning_rate;
  Rng rng = Rng::forStream(params_.seed, static_cast<uint64_t>(samples.target_id), stream);
  std::vector<std::size_t> order(data.size());
  LinearModel g;
  g.weights = Eigen::VectorXd::Zero(model.weights.size());
  for (int epoch = 0; epoch < params_.epochs; ++epoch) {
    std::iota(order.begin(), order.end(), 0);
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
    for (std::size_t k : order) {
      sampleGradient(model, data[k], anchor, g);
      model.weights -= eta * g.weights;
      model.bias -= eta * g.bias;
    }
  }
}

LinearModel MultiTaskLearner::initialTargetModel(int component) const {
  return params_.warm_start ? category_.at(component) : zero_models_.at(component);
}

void MultiTaskLearner::update(const std::vector<TargetSamples>& frame_samples) {
  const int components = static_cast<int>(category_.size());
  for (const auto& s : frame_samples) {
    if (s.component < 0 || s.component >= components) {
      throw std::invalid_argument("MultiTaskLearner: target " + std::to_string(s.target_id) + " has component " +
                                  std::to_string(s.component) + ", the category model has " +
                                  std::to_string(components));
    }
    const int dim = static_cast<int>(category_[s.component].weights.size());
    checkDescriptors(s.positives, dim, s.target_id, "positives");
    checkDescriptors(s.negatives, dim, s.target_id, "negatives");
    checkProposalScores(s);
    if (s.is_new && targets_.count(s.target_id)) {
      throw std::invalid_argument("MultiTaskLearner: target " + std::to_string(s.target_id) +
                                  " is announced as new but already exists");
    }
    if (s.is_new || (params_.adopt_unannounced_targets && !targets_.count(s.target_id))) {
      targets_.emplace(s.target_id, initialTargetModel(s.component));
      if (keepsCategoryShares()) category_shares_.emplace(s.target_id, initialTargetModel(s.component));
      target_component_[s.target_id] = s.component;
    } else if (!targets_.count(s.target_id)) {
      throw std::invalid_argument("MultiTaskLearner: samples for target " + std::to_string(s.target_id) +
                                  ", which was never announced as new");
    } else if (target_component_.at(s.target_id) != s.component) {
      throw std::invalid_argument("MultiTaskLearner: target " + std::to_string(s.target_id) + " changed component");
    }
  }

  // w_bar(t-1) stays fixed while the targets move (Eq. (2)).
  const std::vector<LinearModel> previous_category = category_;
  std::vector<std::vector<const LinearModel*>> updated(components);
  for (const auto& s : frame_samples) {
    if (s.positives.rows() + s.negatives.rows() == 0) continue;
    LinearModel& model = targets_.at(s.target_id);
    runSgd(model, s, previous_category[s.component], static_cast<uint64_t>(frames_));
    if (keepsCategoryShares()) {
      LinearModel& share = category_shares_.at(s.target_id);
      runSgd(share, shareSamples(s), previous_category[s.component], static_cast<uint64_t>(frames_));
      updated[s.component].push_back(&share);
    } else {
      updated[s.component].push_back(&model);
    }
  }

  if (params_.adapt_category) {
    for (int c = 0; c < components; ++c) {
      category_[c] =
          updateCategoryBoundedStep(previous_category[c], category_count_[c], updated[c], params_.category_max_step);
      category_count_[c] += static_cast<double>(updated[c].size());
    }
  }

  for (const auto& s : frame_samples) {
    if (s.has_ended) {
      targets_.erase(s.target_id);
      category_shares_.erase(s.target_id);
      target_component_.erase(s.target_id);
    }
  }
  ++frames_;
}

TargetSamples MultiTaskLearner::shareSamples(const TargetSamples& samples) const {
  TargetSamples share = params_.category_background_negatives_only
                            ? categoryShareSamples(samples, generic_[samples.component])
                            : samples;
  if (params_.category_share_detection_threshold > 0) {
    share = withoutDetectedNegatives(share, params_.category_share_detection_threshold);
  }
  return share;
}

void MultiTaskLearner::saveState(CheckpointWriter& out) const {
  out.str("learning::MultiTaskLearner");
  out.i32(frames_);
  out.u64(category_.size());
  for (std::size_t c = 0; c < category_.size(); ++c) {
    out.f64s(category_[c].weights.data(), static_cast<std::size_t>(category_[c].weights.size()));
    out.f64(category_[c].bias);
    out.f64(category_count_[c]);
  }
  out.u64(targets_.size());
  for (const auto& [id, model] : targets_) {
    out.i32(id);
    out.i32(target_component_.at(id));
    out.f64s(model.weights.data(), static_cast<std::size_t>(model.weights.size()));
    out.f64(model.bias);
    if (keepsCategoryShares()) {
      const LinearModel& share = category_shares_.at(id);
      out.f64s(share.weights.data(), static_cast<std::size_t>(share.weights.size()));
      out.f64(share.bias);
    }
  }
}

void MultiTaskLearner::restoreState(CheckpointReader& in) {
  if (in.str("section") != "learning::MultiTaskLearner") in.fail("section", "expected the learner's state");
  const int frames = in.i32("frames updated", 0, 1 << 30);
  if (in.u64("category components") != category_.size()) {
    in.fail("category components", "the profile's category model has " + std::to_string(category_.size()));
  }
  std::vector<LinearModel> category;
  std::vector<double> counts;
  for (const LinearModel& c : category_) {
    category.push_back(restoreModel(in, c, "category weights"));
    counts.push_back(in.f64("category count"));
    if (!(counts.back() >= 0) || !std::isfinite(counts.back())) in.fail("category count", "not a finite count >= 0");
  }
  std::map<int, LinearModel> targets;
  std::map<int, LinearModel> shares;
  std::map<int, int> components;
  const uint64_t target_count = in.u64("targets");
  for (uint64_t k = 0; k < target_count; ++k) {
    const int id = in.i32("target id", targets.empty() ? 0 : targets.rbegin()->first + 1, 1 << 30);
    const int component = in.i32("target component", 0, static_cast<int>(category_.size()) - 1);
    targets.emplace(id, restoreModel(in, category_[component], "target weights"));
    if (keepsCategoryShares()) shares.emplace(id, restoreModel(in, category_[component], "category share weights"));
    components[id] = component;
  }
  frames_ = frames;
  category_ = std::move(category);
  category_count_ = std::move(counts);
  targets_ = std::move(targets);
  category_shares_ = std::move(shares);
  target_component_ = std::move(components);
}

}  // namespace odamot::learning
