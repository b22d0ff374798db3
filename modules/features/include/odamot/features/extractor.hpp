#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "odamot/common/box.hpp"
#include "odamot/features/feature_map.hpp"

namespace odamot::features {

// Geometry of a window descriptor for grid features: the template is rows x
// cols cells (e.g. a DPM root filter). Features without a grid (minifv) ignore it.
struct TemplateGeometry {
  int rows = 0;
  int cols = 0;
  // The map level every window is read from (cnn: one level per detection
  // head); -1: pool() picks the level that fits each box (the fhog pyramid).
  int level = -1;
  bool operator==(const TemplateGeometry& o) const { return rows == o.rows && cols == o.cols && level == o.level; }
};

// Row-major so that one row is one window's descriptor.
using DescriptorMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// What a consumer of a feature map needs: pooling window descriptors from a
// map that another process may have computed (the tracker and the learner).
class FeaturePooler {
 public:
  virtual ~FeaturePooler() = default;
  virtual std::string kind() const = 0;
  // Fingerprint of the parameters; a map is only pooled by an extractor with
  // the same hash.
  virtual uint64_t paramsHash() const = 0;
  // Descriptor length for a template geometry.
  virtual int dimension(const TemplateGeometry& geometry) const = 0;
  // One descriptor row per box (boxes in image pixels).
  virtual DescriptorMatrix pool(const FeatureMap& map, const std::vector<Box>& boxes,
                                const TemplateGeometry& geometry) const = 0;
};

// A feature family: the dense part once per frame, the cheap pooling per window.
class FeatureExtractor : public FeaturePooler {
 public:
  // The dense map of an 8-bit BGR or grey image.
  virtual FeatureMap computeMap(const cv::Mat& image) const = 0;
};

}  // namespace odamot::features
