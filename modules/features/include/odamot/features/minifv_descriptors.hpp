#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "odamot/common/config.hpp"

namespace odamot::features {

// Dense local descriptors of the mini Fisher Vector (paper §3.1, following
// Cinbis et al. 2013): SIFT-like gradient-orientation histograms over a patch
// of 4 x 4 spatial bins x 8 orientations (128 values), optionally followed by
// local colour statistics, the mean and standard deviation of B, G and R in
// each spatial bin (96 values).
struct DenseDescriptorParams {
  // Pixels per spatial bin side (even); the patch is 4 bin_size pixels wide.
  int bin_size = 4;
  // Append the local colour statistics.
  bool colour = false;
  // Mean gradient magnitude (intensities in [0, 1] per pixel) below which a
  // patch's gradient histogram fades linearly to zero, so that flat regions
  // (sky, road) do not turn noise into unit-norm descriptors.
  double min_gradient = 0.01;

  static constexpr int kSpatialBins = 4;
  static constexpr int kOrientations = 8;
  static constexpr int kGradientDimension = kSpatialBins * kSpatialBins * kOrientations;
  static constexpr int kColourDimension = kSpatialBins * kSpatialBins * 3 * 2;

  int dimension() const { return kGradientDimension + (colour ? kColourDimension : 0); }
  bool operator==(const DenseDescriptorParams& o) const {
    return bin_size == o.bin_size && colour == o.colour && min_gradient == o.min_gradient;
  }

  // Keys: bin_size, colour, min_gradient.
  static DenseDescriptorParams fromConfig(const ConfigSection& section);
};

using DescriptorRows = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Descriptors on a grid of `step` pixels: row r * cols + c describes the patch
// centred on pixel (c * step + step / 2, r * step + step / 2), the centre of
// the image block [c * step, (c + 1) * step) x [r * step, (r + 1) * step).
// The grid covers the whole image (ceil(size / step) cells per axis); the
// image is zero-gradient and black outside its border.
struct DenseDescriptors {
  int rows = 0;
  int cols = 0;
  int step = 0;
  DescriptorRows values;  // (rows * cols) x params.dimension()
};

// For an 8-bit grey or BGR image. Throws std::invalid_argument for an empty
// or unsupported image, step < 1 or an odd bin_size.
DenseDescriptors computeDenseDescriptors(const cv::Mat& image, int step, const DenseDescriptorParams& params);

}  // namespace odamot::features
