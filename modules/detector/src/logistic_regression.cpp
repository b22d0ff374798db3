#include "odamot/detector/logistic_regression.hpp"

#include <cmath>
#include <deque>
#include <stdexcept>

namespace odamot::detector {
namespace {

// The objective and its gradient at theta = (w, b).
class Objective {
 public:
  Objective(const features::DescriptorMatrix& x, const std::vector<bool>& labels, const LogisticRegressionParams& p)
      : x_(x), y_(x.rows()), c_(x.rows()), lambda_(p.lambda) {
    double positives = 0;
    for (const bool l : labels) positives += l ? 1 : 0;
    const double n = static_cast<double>(labels.size());
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      y_(i) = labels[static_cast<size_t>(i)] ? 1.0 : -1.0;
      c_(i) = p.balance_classes ? n / (2 * (labels[static_cast<size_t>(i)] ? positives : n - positives)) : 1.0;
    }
  }

  double operator()(const Eigen::VectorXd& theta, Eigen::VectorXd& gradient) const {
    const Eigen::Index d = x_.cols();
    const Eigen::VectorXf w = theta.head(d).cast<float>();
    const Eigen::VectorXd margin = (x_ * w).cast<double>().array() + theta(d);
    double f = 0.5 * lambda_ * theta.head(d).squaredNorm();
    Eigen::VectorXd coefficient(x_.rows());
    for (Eigen::Index i = 0; i < x_.rows(); ++i) {
      const double z = y_(i) * margin(i);
      f += c_(i) * (z > 0 ? std::log1p(std::exp(-z)) : -z + std::log1p(std::exp(z)));
      // d/dmargin of the loss: -y c sigmoid(-z).
      coefficient(i) = -y_(i) * c_(i) * sigmoid(-z);
    }
    gradient.resize(d + 1);
    gradient.head(d) = (x_.transpose() * coefficient.cast<float>()).cast<double>() + lambda_ * theta.head(d);
    gradient(d) = coefficient.sum();
    return f;
  }

 private:
  const features::DescriptorMatrix& x_;
  Eigen::VectorXd y_, c_;
  double lambda_;
};

}  // namespace

LogisticRegressionResult trainLogisticRegression(const features::DescriptorMatrix& x, const std::vector<bool>& labels,
                                                 const LogisticRegressionParams& params,
                                                 const Eigen::VectorXd* initial_weights, double initial_bias) {
  if (static_cast<size_t>(x.rows()) != labels.size()) {
    throw std::invalid_argument("trainLogisticRegression: " + std::to_string(x.rows()) + " samples but " +
                                std::to_string(labels.size()) + " labels");
  }
  size_t positives = 0;
  for (const bool l : labels) positives += l ? 1 : 0;
  if (positives == 0 || positives == labels.size()) {
    throw std::invalid_argument("trainLogisticRegression: needs both classes, got " + std::to_string(positives) +
                                " positives of " + std::to_string(labels.size()));
  }
  const Eigen::Index d = x.cols();
  if (initial_weights && initial_weights->size() != d) {
    throw std::invalid_argument("trainLogisticRegression: initial weights have the wrong size");
  }
  const Objective objective(x, labels, params);
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(d + 1);
  if (initial_weights) theta.head(d) = *initial_weights;
  theta(d) = initial_bias;
  Eigen::VectorXd gradient;
  double f = objective(theta, gradient);
  const double tolerance = params.gradient_tolerance * std::max(1.0, gradient.norm());
  std::deque<std::pair<Eigen::VectorXd, Eigen::VectorXd>> history;  // (s, y) pairs
  LogisticRegressionResult result;
  for (int it = 0; it < params.max_iterations && gradient.norm() > tolerance; ++it) {
    // Two-loop recursion for the L-BFGS direction.
    Eigen::VectorXd q = gradient;
    std::vector<double> alpha(history.size());
    for (int k = static_cast<int>(history.size()) - 1; k >= 0; --k) {
      const auto& [s, y] = history[static_cast<size_t>(k)];
      alpha[static_cast<size_t>(k)] = s.dot(q) / y.dot(s);
      q -= alpha[static_cast<size_t>(k)] * y;
    }
    if (!history.empty()) {
      const auto& [s, y] = history.back();
      q *= s.dot(y) / y.squaredNorm();
    } else {
      q /= std::max(1.0, gradient.norm());
    }
    for (size_t k = 0; k < history.size(); ++k) {
      const auto& [s, y] = history[k];
      q += s * (alpha[k] - y.dot(q) / y.dot(s));
    }
    Eigen::VectorXd direction = -q;
    double slope = gradient.dot(direction);
    if (slope >= 0) {
      direction = -gradient;
      slope = -gradient.squaredNorm();
      history.clear();
    }
    // Backtracking line search (Armijo).
    double step = 1;
    Eigen::VectorXd next, next_gradient;
    double next_f = f;
    for (int tries = 0; tries < 40; ++tries, step /= 2) {
      next = theta + step * direction;
      next_f = objective(next, next_gradient);
      if (next_f <= f + 1e-4 * step * slope) break;
    }
    if (next_f > f) break;
    Eigen::VectorXd s = next - theta, y = next_gradient - gradient;
    if (s.dot(y) > 1e-12) {
      history.emplace_back(std::move(s), std::move(y));
      if (static_cast<int>(history.size()) > params.memory) history.pop_front();
    }
    theta = std::move(next);
    gradient = std::move(next_gradient);
    f = next_f;
    result.iterations = it + 1;
  }
  result.weights = theta.head(d);
  result.bias = theta(d);
  result.objective = f;
  return result;
}

}  // namespace odamot::detector
