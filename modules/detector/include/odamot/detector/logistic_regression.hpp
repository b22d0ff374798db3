#pragma once

// L2-regularised logistic regression, the offline detector of paper §5.2
// (which used liblinear). Written on Eigen rather than liblinear because the
// window descriptors are dense float rows (DescriptorMatrix): liblinear's
// sparse feature_node format would copy them at 16 bytes per value, and this
// solver works on the pooled matrix in place, in the same float layout the
// tracker scores, with deterministic results. Minimises
//   lambda/2 |w|^2 + sum_i c_i log(1 + exp(-y_i (w . x_i + b)))
// (bias not regularised; c_i balances the classes) by L-BFGS.

#include <vector>

#include "odamot/detector/linear_model.hpp"
#include "odamot/features/extractor.hpp"

namespace odamot::detector {

struct LogisticRegressionParams {
  double lambda = 1.0;          // L2 weight
  bool balance_classes = true;  // c_i = N / (2 N_class)
  int max_iterations = 300;
  double gradient_tolerance = 1e-4;  // stop when |grad| <= tol * |grad at 0|
  int memory = 10;                   // L-BFGS history
};

struct LogisticRegressionResult {
  Eigen::VectorXd weights;
  double bias = 0;
  int iterations = 0;
  double objective = 0;
};

// Rows of `x` are samples, labels true for positives. Throws
// std::invalid_argument unless both classes are present and sizes agree.
LogisticRegressionResult trainLogisticRegression(const features::DescriptorMatrix& x, const std::vector<bool>& labels,
                                                 const LogisticRegressionParams& params,
                                                 const Eigen::VectorXd* initial_weights = nullptr,
                                                 double initial_bias = 0);

}  // namespace odamot::detector
