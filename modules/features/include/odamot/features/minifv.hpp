#pragma once

#include <string>
#include <vector>

#include "odamot/common/config.hpp"
#include "odamot/features/extractor.hpp"
#include "odamot/features/minifv_model.hpp"

namespace odamot::features {

struct MiniFvParams {
  // Model file written by odamot-minifv-train (PCA + Gaussian); relative
  // paths are resolved against the config file's folder.
  std::string model;
  // Grid step of the dense descriptors, pixels: one map cell per descriptor.
  int step = 4;

  // Keys: model (required), step.
  static MiniFvParams fromConfig(const ConfigSection& section);
};

// The integral image of a minifv map's per-cell statistics, for pooling many
// boxes (or the same map several times) without rebuilding it.
struct MiniFvIntegral {
  int rows = 0;
  int cols = 0;
  int channels = 0;
  int step = 0;
  // (rows + 1) x (cols + 1) x channels; entry (r, c) sums cells [0, r) x [0, c).
  std::vector<double> sums;
};

// The paper's mini Fisher Vector (§3.1): dense descriptors projected by PCA to
// K = 64 dimensions, the Fisher-vector gradients of one diagonal Gaussian with
// respect to its mean and variance (2K = 128 per region), pooled over a 1x1 +
// 4x4 grid inside the box (17 x 128 = 2176), then power (signed square root)
// and L2 normalised.
//
// Map: one cell per descriptor, 2K channels: z = (y - mu) / sigma and
// z^2 - 1 for the projection y, the per-descriptor terms of the two gradients
// (Sanchez et al. 2013). A region's Fisher vector is then
// [sum z / N, sum (z^2 - 1) / (N sqrt 2)] over its N descriptors, the
// descriptors whose cell centres lie in the region, so pooling uses integral
// images. Regions without descriptors (tiny or clipped boxes) are zero.
class MiniFvExtractor : public FeatureExtractor {
 public:
  static constexpr int kRegions = 1 + 4 * 4;

  // Loads params.model (see MiniFvModel::load for its errors).
  explicit MiniFvExtractor(const MiniFvParams& params);
  MiniFvExtractor(MiniFvModel model, int step);

  std::string kind() const override { return "minifv"; }
  uint64_t paramsHash() const override { return hash_; }
  FeatureMap computeMap(const cv::Mat& image) const override;
  // kRegions x 2K, whatever the geometry (the grid is fixed).
  int dimension(const TemplateGeometry& geometry = {}) const override;
  DescriptorMatrix pool(const FeatureMap& map, const std::vector<Box>& boxes,
                        const TemplateGeometry& geometry = {}) const override;

  // Throws std::invalid_argument when the map is not this extractor's (kind,
  // parameters hash, or sizes).
  MiniFvIntegral integrate(const FeatureMap& map) const;
  // Throws std::invalid_argument for a box with a non-finite coordinate.
  DescriptorMatrix pool(const MiniFvIntegral& integral, const std::vector<Box>& boxes) const;

  const MiniFvModel& model() const { return model_; }
  int step() const { return step_; }

 private:
  MiniFvModel model_;
  int step_;
  uint64_t hash_;
  // z = descriptor * whitening + offset: PCA and Gaussian folded together.
  Eigen::MatrixXf whitening_;  // D x K
  Eigen::RowVectorXf offset_;  // K
};

}  // namespace odamot::features
