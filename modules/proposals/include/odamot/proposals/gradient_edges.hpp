#pragma once

#include <opencv2/core.hpp>

#include "odamot/common/config.hpp"

namespace odamot::proposals {

// An edge map as Edge Boxes reads it: magnitude in [0, 1] (CV_32F, zero off
// edges) and the orientation of the edge normal in [0, pi) (CV_32F), both the
// size of the image.
struct EdgeMap {
  cv::Mat magnitude;
  cv::Mat orientation;
};

// The gradient edge map used when no structured-edge model is configured. Its
// steps follow the post-processing that Zitnick & Dollar apply to structured
// edges: thin edges to one pixel along the normal, then drop weak and
// fragmented ones, because Edge Boxes' cost grows with the number of edge
// groups crossing each window boundary. The defaults were chosen on the
// recall/time trade-off measured in docs/benchmarks.md.
struct GradientEdgeParams {
  // Gaussian smoothing of the image before differentiation, pixels.
  double blur_sigma = 2.0;
  // Gradient magnitude (per pixel, on a [0, 1] intensity scale) that maps to
  // edge strength 1; stronger gradients saturate.
  double saturation = 0.1;
  // Smoothing of the gradient structure tensor that gives the orientation, pixels.
  double orientation_sigma = 2.0;
  // Non-maximum suppression compares each pixel with its neighbours up to this
  // many pixels away along the normal.
  int nms_radius = 1;
  // Hysteresis: an edge pixel survives when its strength is >= low_threshold
  // and its 8-connected chain reaches high_threshold and has >= min_pixels pixels.
  double low_threshold = 0.15;
  double high_threshold = 0.3;
  int min_pixels = 15;

  static GradientEdgeParams fromConfig(const ConfigSection& section);
  // Throws ConfigError naming the field for values out of range.
  void validate() const;
};

// The edge map of an 8-bit BGR or grey image: per-pixel colour gradient (the
// channel with the largest magnitude), structure-tensor orientation,
// non-maximum suppression and hysteresis. Throws std::invalid_argument for an
// empty image or an unsupported type.
EdgeMap computeGradientEdges(const cv::Mat& image, const GradientEdgeParams& params);

}  // namespace odamot::proposals
