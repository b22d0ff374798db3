#include "odamot/proposals/gradient_edges.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace odamot::proposals {

GradientEdgeParams GradientEdgeParams::fromConfig(const ConfigSection& s) {
  GradientEdgeParams p;
  s.read("blur_sigma", p.blur_sigma, Range<double>{0.0, 20.0});
  s.read("saturation", p.saturation, Range<double>{1e-6, 10.0});
  s.read("orientation_sigma", p.orientation_sigma, Range<double>{0.0, 20.0});
  s.read("nms_radius", p.nms_radius, Range<int>{1, 5});
  s.read("low_threshold", p.low_threshold, Range<double>{0.0, 1.0});
  s.read("high_threshold", p.high_threshold, Range<double>{0.0, 1.0});
  s.read("min_pixels", p.min_pixels, Range<int>{1, 100000});
  s.finish();
  try {
    p.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(s.where("high_threshold") + ": " + e.what());
  }
  return p;
}

void GradientEdgeParams::validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw ConfigError("gradient edges: " + what);
  };
  require(blur_sigma >= 0 && orientation_sigma >= 0, "blur_sigma and orientation_sigma must be >= 0");
  require(saturation > 0, "saturation must be > 0");
  require(nms_radius >= 1, "nms_radius must be >= 1");
  require(low_threshold >= 0 && low_threshold <= high_threshold && high_threshold <= 1,
          "thresholds must satisfy 0 <= low_threshold <= high_threshold <= 1, got " + std::to_string(low_threshold) +
              " and " + std::to_string(high_threshold));
  require(min_pixels >= 1, "min_pixels must be >= 1");
}

namespace {

cv::Mat blurred(const cv::Mat& m, double sigma) {
  if (sigma <= 0) return m;
  cv::Mat out;
  cv::GaussianBlur(m, out, cv::Size(), sigma, sigma, cv::BORDER_REFLECT);
  return out;
}

// Bilinear sample with clamping at the borders.
float sampleAt(const cv::Mat& m, float x, float y) {
  x = std::min(std::max(x, 0.f), static_cast<float>(m.cols - 1));
  y = std::min(std::max(y, 0.f), static_cast<float>(m.rows - 1));
  const int x0 = std::min(static_cast<int>(x), std::max(m.cols - 2, 0));
  const int y0 = std::min(static_cast<int>(y), std::max(m.rows - 2, 0));
  const int x1 = std::min(x0 + 1, m.cols - 1), y1 = std::min(y0 + 1, m.rows - 1);
  const float ax = x - x0, ay = y - y0;
  const float* r0 = m.ptr<float>(y0);
  const float* r1 = m.ptr<float>(y1);
  return (1 - ay) * ((1 - ax) * r0[x0] + ax * r0[x1]) + ay * ((1 - ax) * r1[x0] + ax * r1[x1]);
}

// The colour gradient: per pixel, the channel with the largest magnitude (as
// Dollar's gradientMag). Sobel / 8 is the per-pixel derivative.
struct ColourGradient {
  cv::Mat gx, gy, magnitude;
};

ColourGradient colourGradient(const cv::Mat& image, double blur_sigma) {
  cv::Mat intensity;
  image.convertTo(intensity, CV_32F, 1.0 / 255);
  intensity = blurred(intensity, blur_sigma);
  std::vector<cv::Mat> planes;
  cv::split(intensity, planes);
  ColourGradient g;
  cv::Mat best_sq;
  for (const cv::Mat& plane : planes) {
    cv::Mat dx, dy, sq;
    cv::Sobel(plane, dx, CV_32F, 1, 0, 3, 1.0 / 8, 0, cv::BORDER_REFLECT);
    cv::Sobel(plane, dy, CV_32F, 0, 1, 3, 1.0 / 8, 0, cv::BORDER_REFLECT);
    sq = dx.mul(dx) + dy.mul(dy);
    if (best_sq.empty()) {
      g.gx = dx, g.gy = dy, best_sq = sq;
      continue;
    }
    const cv::Mat larger = sq > best_sq;
    dx.copyTo(g.gx, larger);
    dy.copyTo(g.gy, larger);
    sq.copyTo(best_sq, larger);
  }
  cv::sqrt(best_sq, g.magnitude);
  return g;
}

// Orientation of the normal in [0, pi) from the smoothed structure tensor,
// which is stable along an edge where the raw gradient angle is noisy; Edge
// Boxes groups edge pixels by orientation continuity, so noise fragments groups.
cv::Mat normalOrientation(const ColourGradient& g, double sigma) {
  const cv::Mat jxx = blurred(g.gx.mul(g.gx), sigma);
  const cv::Mat jyy = blurred(g.gy.mul(g.gy), sigma);
  const cv::Mat jxy = blurred(g.gx.mul(g.gy), sigma);
  cv::Mat orientation(g.gx.size(), CV_32F);
  for (int y = 0; y < orientation.rows; ++y) {
    const float* a = jxx.ptr<float>(y);
    const float* b = jyy.ptr<float>(y);
    const float* c = jxy.ptr<float>(y);
    float* o = orientation.ptr<float>(y);
    for (int x = 0; x < orientation.cols; ++x) {
      float theta = 0.5f * std::atan2(2 * c[x], a[x] - b[x]);
      if (theta < 0) theta += static_cast<float>(CV_PI);
      o[x] = theta >= static_cast<float>(CV_PI) ? 0.f : theta;
    }
  }
  return orientation;
}

// Non-maximum suppression along the normal: one-pixel-wide edges, each the
// saturated strength min(magnitude / saturation, 1) where it reaches
// low_threshold. It runs on the raw magnitude, before saturation, which would
// create plateaus.
cv::Mat thinEdges(const cv::Mat& magnitude, const cv::Mat& orientation, const GradientEdgeParams& params) {
  cv::Mat thin = cv::Mat::zeros(magnitude.size(), CV_32F);
  const float gain = static_cast<float>(1.0 / params.saturation);
  const float low = static_cast<float>(params.low_threshold);
  for (int y = 0; y < magnitude.rows; ++y) {
    const float* m = magnitude.ptr<float>(y);
    const float* o = orientation.ptr<float>(y);
    float* t = thin.ptr<float>(y);
    for (int x = 0; x < magnitude.cols; ++x) {
      const float v = m[x];
      const float strength = std::min(v * gain, 1.f);
      if (strength < low || v <= 0) continue;
      const float nx = std::cos(o[x]), ny = std::sin(o[x]);
      bool is_max = true;
      for (int d = 1; d <= params.nms_radius && is_max; ++d) {
        is_max = v >= sampleAt(magnitude, x + d * nx, y + d * ny) && v > sampleAt(magnitude, x - d * nx, y - d * ny);
      }
      if (is_max) t[x] = strength;
    }
  }
  return thin;
}

// Hysteresis and minimum chain length: keeps the 8-connected chains of `thin`
// that reach high_threshold and are long enough to form a contour.
void keepStrongChains(cv::Mat& thin, const GradientEdgeParams& params) {
  cv::Mat labels, stats, centroids;
  const cv::Mat on = thin > 0;
  const int count = cv::connectedComponentsWithStats(on, labels, stats, centroids, 8, CV_32S);
  std::vector<float> peak(count, 0.f);
  for (int y = 0; y < thin.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const float* t = thin.ptr<float>(y);
    for (int x = 0; x < thin.cols; ++x) peak[l[x]] = std::max(peak[l[x]], t[x]);
  }
  std::vector<uint8_t> keep(count, 0);
  for (int i = 1; i < count; ++i) {
    keep[i] = peak[i] >= params.high_threshold && stats.at<int>(i, cv::CC_STAT_AREA) >= params.min_pixels;
  }
  for (int y = 0; y < thin.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    float* t = thin.ptr<float>(y);
    for (int x = 0; x < thin.cols; ++x) {
      if (!keep[l[x]]) t[x] = 0;
    }
  }
}

}  // namespace

EdgeMap computeGradientEdges(const cv::Mat& image, const GradientEdgeParams& params) {
  params.validate();
  if (image.empty()) throw std::invalid_argument("computeGradientEdges: empty image");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw std::invalid_argument("computeGradientEdges: expected an 8-bit grey or BGR image, got type " +
                                std::to_string(image.type()));
  }
  const ColourGradient gradient = colourGradient(image, params.blur_sigma);
  const cv::Mat orientation = normalOrientation(gradient, params.orientation_sigma);
  cv::Mat thin = thinEdges(gradient.magnitude, orientation, params);
  keepStrongChains(thin, params);
  return {thin, orientation};
}

}  // namespace odamot::proposals
