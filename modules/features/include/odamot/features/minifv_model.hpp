#pragma once

#include <string>

#include <Eigen/Core>

#include "odamot/features/minifv_descriptors.hpp"

namespace odamot::features {

// The offline part of the mini Fisher Vector (paper §3.1): a PCA of the dense
// local descriptors and one diagonal Gaussian in the PCA space, estimated
// from source-domain images by odamot-minifv-train.
struct MiniFvModel {
  // The descriptors the model was estimated on; the extractor computes the same.
  DenseDescriptorParams descriptor;
  // Input descriptor mean (D).
  Eigen::VectorXf mean;
  // K x D: PCA projection, y = projection * (x - mean). Its rows are the
  // principal axes of the descriptors scaled to unit variance per dimension
  // (so SIFT and colour values weigh by their count, not their units),
  // composed with that scaling.
  Eigen::MatrixXf projection;
  // The Gaussian in the PCA space (K each); variances are > 0.
  Eigen::VectorXf gaussian_mean;
  Eigen::VectorXf gaussian_variance;
  // Provenance, kept in the file: descriptors used and the share of the
  // (scaled) variance that the K axes keep.
  long long training_descriptors = 0;
  double explained_variance = 0;

  int components() const { return static_cast<int>(projection.rows()); }
  int inputDimension() const { return static_cast<int>(projection.cols()); }

  // PCA to `components` axes and the maximum-likelihood Gaussian of the
  // projections (with a single Gaussian every posterior is 1). Axes are
  // ordered by decreasing variance and signed so that their largest
  // coefficient is positive, so the result is deterministic.
  // Throws std::invalid_argument for too few rows, a column count that does
  // not match `descriptor`, or components outside [1, D].
  static MiniFvModel fit(const DescriptorRows& descriptors, const DenseDescriptorParams& descriptor,
                         int components = 64);

  // YAML, floats written with enough digits to read back bit-exactly.
  void save(const std::string& path) const;
  // Strict: throws odamot::InputError naming the file, line and key for a
  // missing or corrupt file, a wrong format tag or version, sizes that do not
  // match components x input_dimension or the descriptor parameters, or a
  // variance that is not positive.
  static MiniFvModel load(const std::string& path);
};

}  // namespace odamot::features
