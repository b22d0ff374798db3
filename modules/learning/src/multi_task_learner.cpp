#include "odamot/learning/multi_task_learner.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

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

}  // namespace

LearnerParams LearnerParams::fromConfig(const ConfigSection& s) {
  LearnerParams p;
  s.read("warm_start", p.warm_start);
  s.read("multi_task", p.multi_task);
  s.read("adapt_category", p.adapt_category);
  s.read("lambda", p.lambda, Range<double>{0.0, 1e6});
  s.read("learning_rate", p.learning_rate, Range<double>{0.0, 10.0});
  s.read("epochs", p.epochs, Range<int>{0, 1000});
  s.read("balance_classes", p.balance_classes);
  s.read("category_prior_count", p.category_prior_count, Range<double>{0.0, 1e9});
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

LinearModel MultiTaskLearner::targetGradient(const LinearModel& model, const TargetSamples& samples,
                                             const LinearModel& anchor) const {
  const auto data = weightedSamples(samples);
  const int dim = static_cast<int>(model.weights.size());
  LinearModel g;
  g.weights = Eigen::VectorXd::Zero(dim);
  for (const auto& d : data) {
    const Eigen::Map<const Eigen::RowVectorXf> x(d.x, dim);
    const double dl = d.weight * logisticLossDerivative(model.score(x), d.label);
    g.weights += dl * x.cast<double>().transpose();
    g.bias += dl;
  }
  if (!data.empty()) {
    g.weights /= static_cast<double>(data.size());
    g.bias /= static_cast<double>(data.size());
  }
  g.weights += regularisation() * (model.weights - anchor.weights);
  return g;
}

void MultiTaskLearner::runSgd(LinearModel& model, const TargetSamples& samples, const LinearModel& anchor,
                              uint64_t stream) const {
  const auto data = weightedSamples(samples);
  if (data.empty()) return;
  const int dim = static_cast<int>(model.weights.size());
  const double eta = params_.learning_rate, lambda = regularisation();
  Rng rng = Rng::forStream(params_.seed, static_cast<uint64_t>(samples.target_id), stream);
  std::vector<std::size_t> order(data.size());
  for (int epoch = 0; epoch < params_.epochs; ++epoch) {
    std::iota(order.begin(), order.end(), 0);
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
    for (std::size_t k : order) {
      const Eigen::Map<const Eigen::RowVectorXf> x(data[k].x, dim);
      const double dl = data[k].weight * logisticLossDerivative(model.score(x), data[k].label);
      // Gradient of w_k l_k + (lambda/2)||w - anchor||^2, whose mean over k is the target's term.
      model.weights -= eta * (dl * x.cast<double>().transpose() + lambda * (model.weights - anchor.weights));
      model.bias -= eta * dl;
    }
  }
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
    if (s.is_new) {
      if (targets_.count(s.target_id)) {
        throw std::invalid_argument("MultiTaskLearner: target " + std::to_string(s.target_id) +
                                    " is announced as new but already exists");
      }
      LinearModel init;
      if (params_.warm_start) {
        init = category_[s.component];
      } else {
        init = zero_models_[s.component];
      }
      targets_.emplace(s.target_id, std::move(init));
      target_component_[s.target_id] = s.component;
    } else if (!targets_.count(s.target_id)) {
      throw std::invalid_argument("MultiTaskLearner: samples for target " + std::to_string(s.target_id) +
                                  ", which was never announced as new");
    } else if (target_component_.at(s.target_id) != s.component) {
      throw std::invalid_argument("MultiTaskLearner: target " + std::to_string(s.target_id) + " changed component");
    }
  }

  // w_bar(t-1) stays fixed while the targets move (Eq. 2).
  const std::vector<LinearModel> previous_category = category_;
  std::vector<Eigen::VectorXd> weight_sums;
  for (const auto& c : category_) weight_sums.push_back(Eigen::VectorXd::Zero(c.weights.size()));
  std::vector<double> bias_sums(components, 0.0);
  std::vector<int> updated(components, 0);
  for (const auto& s : frame_samples) {
    if (s.positives.rows() + s.negatives.rows() == 0) continue;
    LinearModel& model = targets_.at(s.target_id);
    const LinearModel& anchor = previous_category[s.component];
    runSgd(model, s, anchor, static_cast<uint64_t>(frames_));
    weight_sums[s.component] += model.weights;
    bias_sums[s.component] += model.bias;
    ++updated[s.component];
  }

  if (params_.adapt_category) {
    // Eq. 4: w_bar(t) = (N_bar(t-1) w_bar(t-1) + sum_i w_i(t)) / (N_bar(t-1) + N_t).
    for (int c = 0; c < components; ++c) {
      if (updated[c] == 0) continue;
      const double n_prev = category_count_[c], total = n_prev + updated[c];
      category_[c].weights = (n_prev * previous_category[c].weights + weight_sums[c]) / total;
      category_[c].bias = (n_prev * previous_category[c].bias + bias_sums[c]) / total;
      category_count_[c] = total;
    }
  }

  for (const auto& s : frame_samples) {
    if (s.has_ended) {
      targets_.erase(s.target_id);
      target_component_.erase(s.target_id);
    }
  }
  ++frames_;
}

}  // namespace odamot::learning
