#pragma once

// Platt scaling (Platt 1999, with Lin, Lin & Weng's 2007 numerically stable
// Newton iterations): fits (a, b) so that sigmoid(a * score + b) estimates
// P(object | score), with Platt's smoothed targets against over-confidence.

#include <vector>

#include "odamot/detector/linear_model.hpp"

namespace odamot::detector {

// Throws std::invalid_argument unless both classes are present and the sizes
// agree; the result has a > 0 whenever positives score higher on average.
Calibration fitPlatt(const std::vector<double>& scores, const std::vector<bool>& labels);

}  // namespace odamot::detector
