#include "odamot/features/minifv_descriptors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "odamot/common/integer_math.hpp"

namespace odamot::features {
namespace {

constexpr int kBins = DenseDescriptorParams::kSpatialBins;
constexpr int kOrient = DenseDescriptorParams::kOrientations;
// SIFT's clamp of normalised histogram entries (Lowe 2004).
constexpr float kSiftClamp = 0.2f;

// Per orientation, the gradient magnitude soft-assigned to its two nearest
// orientation bins, then spread over space with a tent of half-width
// bin_size: sampling the result at a bin centre is SIFT's bilinear spatial
// binning.
std::vector<cv::Mat> orientationEnergy(const cv::Mat& grey, int bin_size) {
  cv::Mat smooth, dx, dy, magnitude, angle;
  // Smoothing as in VLFeat's dense SIFT (sigma = bin size / magnification 6).
  cv::GaussianBlur(grey, smooth, cv::Size(), bin_size / 6.0, 0, cv::BORDER_REPLICATE);
  cv::Sobel(smooth, dx, CV_32F, 1, 0, 1, 0.5, 0, cv::BORDER_REPLICATE);
  cv::Sobel(smooth, dy, CV_32F, 0, 1, 1, 0.5, 0, cv::BORDER_REPLICATE);
  cv::cartToPolar(dx, dy, magnitude, angle);
  std::vector<cv::Mat> energy(kOrient);
  for (auto& e : energy) e = cv::Mat::zeros(grey.size(), CV_32F);
  std::vector<float*> out(kOrient);
  const float bins_per_radian = static_cast<float>(kOrient / (2 * CV_PI));
  for (int r = 0; r < grey.rows; ++r) {
    for (int k = 0; k < kOrient; ++k) out[k] = energy[k].ptr<float>(r);
    const float* m = magnitude.ptr<float>(r);
    const float* a = angle.ptr<float>(r);
    for (int c = 0; c < grey.cols; ++c) {
      const float t = a[c] * bins_per_radian;
      const int lower = static_cast<int>(t);
      const float upper_weight = t - lower;
      out[lower % kOrient][c] += m[c] * (1 - upper_weight);
      out[(lower + 1) % kOrient][c] += m[c] * upper_weight;
    }
  }
  cv::Mat tent(1, 2 * bin_size - 1, CV_32F);
  for (int i = 0; i < tent.cols; ++i)
    tent.at<float>(i) = static_cast<float>(bin_size - std::abs(i - (bin_size - 1))) / bin_size;
  for (auto& e : energy) cv::sepFilter2D(e, e, CV_32F, tent, tent, cv::Point(-1, -1), 0, cv::BORDER_CONSTANT);
  return energy;
}

// Mean and standard deviation of each colour channel over bin_size x bin_size
// boxes: planes B mean, G mean, R mean, B std, G std, R std.
std::vector<cv::Mat> colourStatistics(const cv::Mat& image, int bin_size) {
  cv::Mat bgr;
  if (image.channels() == 1) {
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  } else {
    bgr = image;
  }
  cv::Mat unit, square;
  bgr.convertTo(unit, CV_32FC3, 1.0 / 255);
  cv::multiply(unit, unit, square);
  cv::Mat mean, mean_square;
  const cv::Size box(bin_size, bin_size);
  cv::boxFilter(unit, mean, CV_32F, box, cv::Point(-1, -1), true, cv::BORDER_CONSTANT);
  cv::boxFilter(square, mean_square, CV_32F, box, cv::Point(-1, -1), true, cv::BORDER_CONSTANT);
  cv::Mat variance = mean_square - mean.mul(mean);
  cv::max(variance, 0, variance);
  cv::Mat deviation;
  cv::sqrt(variance, deviation);
  std::vector<cv::Mat> planes(6);
  cv::split(mean, planes.data());
  cv::split(deviation, planes.data() + 3);
  return planes;
}

float sampleOrZero(const cv::Mat& plane, int x, int y) {
  return x >= 0 && y >= 0 && x < plane.cols && y < plane.rows ? plane.at<float>(y, x) : 0.0f;
}

// L2 normalisation, SIFT clamp, renormalisation, then the low-contrast fade.
void normaliseGradientPart(float* h, float mean_gradient, float min_gradient) {
  Eigen::Map<Eigen::VectorXf> v(h, DenseDescriptorParams::kGradientDimension);
  const float norm = v.norm();
  if (norm <= 0) return;
  v /= norm;
  v = v.cwiseMin(kSiftClamp);
  const float clamped_norm = v.norm();
  v *= std::min(1.0f, mean_gradient / min_gradient) / clamped_norm;
}

}  // namespace

DenseDescriptorParams DenseDescriptorParams::fromConfig(const ConfigSection& section) {
  DenseDescriptorParams p;
  section.read("bin_size", p.bin_size, Range<int>{2, 32});
  if (p.bin_size % 2 != 0)
    throw ConfigError(section.where("bin_size") + ": must be even, got " + std::to_string(p.bin_size));
  section.read("colour", p.colour);
  section.read("min_gradient", p.min_gradient, Range<double>{1e-6, 1.0});
  section.finish();
  return p;
}

DenseDescriptors computeDenseDescriptors(const cv::Mat& image, int step, const DenseDescriptorParams& params) {
  if (image.empty()) throw std::invalid_argument("minifv descriptors: the image is empty");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw std::invalid_argument("minifv descriptors: expected an 8-bit grey or BGR image, got type " +
                                cv::typeToString(image.type()));
  }
  if (step < 1) throw std::invalid_argument("minifv descriptors: step must be >= 1, got " + std::to_string(step));
  if (params.bin_size < 2 || params.bin_size % 2 != 0) {
    throw std::invalid_argument("minifv descriptors: bin_size must be even and >= 2, got " +
                                std::to_string(params.bin_size));
  }
  cv::Mat grey8, grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey8, cv::COLOR_BGR2GRAY);
  } else {
    grey8 = image;
  }
  grey8.convertTo(grey, CV_32F, 1.0 / 255);
  const std::vector<cv::Mat> energy = orientationEnergy(grey, params.bin_size);
  const std::vector<cv::Mat> colour = params.colour ? colourStatistics(image, params.bin_size) : std::vector<cv::Mat>{};

  DenseDescriptors d;
  d.step = step;
  d.rows = ceilDiv(image.rows, step);
  d.cols = ceilDiv(image.cols, step);
  d.values.setZero(static_cast<Eigen::Index>(d.rows) * d.cols, params.dimension());
  const int b = params.bin_size;
  // Bin j's centre is 1.5 bins before the patch centre plus j bins.
  const int first_bin_offset = -3 * b / 2;
  const float patch_area = static_cast<float>(kBins * b * kBins * b);
  const float min_gradient = static_cast<float>(params.min_gradient);
  for (int r = 0; r < d.rows; ++r) {
    for (int c = 0; c < d.cols; ++c) {
      float* h = d.values.row(static_cast<Eigen::Index>(r) * d.cols + c).data();
      const int x0 = c * step + step / 2 + first_bin_offset;
      const int y0 = r * step + step / 2 + first_bin_offset;
      float total = 0;
      for (int by = 0; by < kBins; ++by) {
        for (int bx = 0; bx < kBins; ++bx) {
          const int x = x0 + bx * b, y = y0 + by * b;
          float* bin = h + (by * kBins + bx) * kOrient;
          for (int k = 0; k < kOrient; ++k) total += bin[k] = sampleOrZero(energy[k], x, y);
          if (!colour.empty()) {
            float* stats = h + DenseDescriptorParams::kGradientDimension + (by * kBins + bx) * 6;
            for (int k = 0; k < 6; ++k) stats[k] = sampleOrZero(colour[k], x, y);
          }
        }
      }
      // The tent weights of a pixel sum to one over the bins, so `total` is the
      // gradient magnitude summed over the patch.
      normaliseGradientPart(h, total / patch_area, min_gradient);
    }
  }
  return d;
}

}  // namespace odamot::features
