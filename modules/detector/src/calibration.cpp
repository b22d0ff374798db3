#include "odamot/detector/calibration.hpp"

#include <cmath>
#include <stdexcept>

namespace odamot::detector {

Calibration fitPlatt(const std::vector<double>& scores, const std::vector<bool>& labels) {
  if (scores.size() != labels.size()) {
    throw std::invalid_argument("fitPlatt: " + std::to_string(scores.size()) + " scores but " +
                                std::to_string(labels.size()) + " labels");
  }
  double positives = 0, negatives = 0;
  for (const bool l : labels) (l ? positives : negatives) += 1;
  if (positives == 0 || negatives == 0) {
    throw std::invalid_argument("fitPlatt: needs positives and negatives, got " + std::to_string(positives) + " and " +
                                std::to_string(negatives));
  }
  for (const double s : scores) {
    if (!std::isfinite(s)) throw std::invalid_argument("fitPlatt: a score is not finite");
  }
  // Platt's targets, and his parameterisation p = 1 / (1 + exp(A f + B)).
  const double hi = (positives + 1) / (positives + 2);
  const double lo = 1 / (negatives + 2);
  std::vector<double> t(scores.size());
  for (size_t i = 0; i < t.size(); ++i) t[i] = labels[i] ? hi : lo;
  double A = 0, B = std::log((negatives + 1) / (positives + 1));
  auto objective = [&](double a, double b) {
    double f = 0;
    for (size_t i = 0; i < scores.size(); ++i) {
      const double z = scores[i] * a + b;
      f += z >= 0 ? t[i] * z + std::log1p(std::exp(-z)) : (t[i] - 1) * z + std::log1p(std::exp(z));
    }
    return f;
  };
  constexpr int kMaxIterations = 100;
  constexpr double kMinStep = 1e-10, kSigma = 1e-12, kEpsilon = 1e-5;
  double f = objective(A, B);
  for (int it = 0; it < kMaxIterations; ++it) {
    double h11 = kSigma, h22 = kSigma, h21 = 0, g1 = 0, g2 = 0;
    for (size_t i = 0; i < scores.size(); ++i) {
      const double z = scores[i] * A + B;
      double p, q;
      if (z >= 0) {
        p = std::exp(-z) / (1 + std::exp(-z));
        q = 1 / (1 + std::exp(-z));
      } else {
        p = 1 / (1 + std::exp(z));
        q = std::exp(z) / (1 + std::exp(z));
      }
      const double d2 = p * q;
      h11 += scores[i] * scores[i] * d2;
      h22 += d2;
      h21 += scores[i] * d2;
      const double d1 = t[i] - p;
      g1 += scores[i] * d1;
      g2 += d1;
    }
    if (std::abs(g1) < kEpsilon && std::abs(g2) < kEpsilon) break;
    const double det = h11 * h22 - h21 * h21;
    const double dA = -(h22 * g1 - h21 * g2) / det;
    const double dB = -(-h21 * g1 + h11 * g2) / det;
    const double gd = g1 * dA + g2 * dB;
    double step = 1;
    while (step >= kMinStep) {
      const double nA = A + step * dA, nB = B + step * dB;
      const double nf = objective(nA, nB);
      if (nf < f + 0.0001 * step * gd) {
        A = nA;
        B = nB;
        f = nf;
        break;
      }
      step /= 2;
    }
    if (step < kMinStep) break;
  }
  return Calibration{-A, -B};
}

}  // namespace odamot::detector
