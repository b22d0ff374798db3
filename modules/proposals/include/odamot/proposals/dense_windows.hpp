#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "odamot/common/config.hpp"
#include "odamot/features/feature_map.hpp"
#include "odamot/proposals/proposal.hpp"

namespace odamot::proposals {

// A linear template over a grid feature, e.g. a DPM root filter over fhog:
// rows x cols cells of `channels` weights laid out like FeatureLevel::data,
//   weight(r, c, k) = weights[(r * cols + c) * channels + k].
// Plain data so that proposals does not depend on the detector module.
struct LinearFilter {
  int rows = 0;
  int cols = 0;
  int channels = 0;
  std::vector<float> weights;
  double bias = 0;

  // Throws std::invalid_argument for non-positive sizes, a weight count that
  // is not rows * cols * channels, or a non-finite weight or bias.
  void validate() const;
};

// The score of every placement of `filter` on `level` (DPM's root-filter
// response): a CV_32F map of (level.rows - filter.rows + 1) x
// (level.cols - filter.cols + 1) with
//   score(r, c) = bias + sum_{dr, dc, k} weight(dr, dc, k) * level.at(r + dr, c + dc, k).
// One map per filter; a map is empty when the level is smaller than its
// filter. The level is split into channel planes once and each plane is
// correlated with cv::filter2D. Throws std::invalid_argument when a filter's
// channel count differs from the level's or the level's data has the wrong size.
std::vector<cv::Mat> correlateFilters(const features::FeatureLevel& level, const std::vector<LinearFilter>& filters);

// The image window of placement (row, col) of a rows x cols filter on a level:
// cell (r, c) covers image pixels [c * cell_size, (c + 1) * cell_size) x
// [r * cell_size, (r + 1) * cell_size).
Box placementBox(const features::FeatureLevel& level, int row, int col, int filter_rows, int filter_cols);

// Dense windows, the fast profile's proposals: every placement of the
// category model's filters on every pyramid level is scored, the best
// top_k survive greedy NMS, and sample_ratio * top_k further windows are drawn
// uniformly over levels, filters and positions so that the learner also sees
// low-scoring negatives.
struct DenseWindowParams {
  // Number of best-scoring windows kept after NMS.
  int top_k = 1000;
  // A window overlapping a better kept one by more than this IoU is suppressed.
  double nms_iou = 0.65;
  // Sampled windows per top window (0.25: 250 sampled for top_k 1000).
  double sample_ratio = 0.25;
  // Seed of the sampling stream; each frame has its own stream (seed, frame).
  int seed = 4;

  static DenseWindowParams fromConfig(const ConfigSection& section);
  void validate() const;
};

class DenseWindowProposals : public ProposalGenerator {
 public:
  // Throws std::invalid_argument for no filters or an invalid filter, and
  // ConfigError for invalid params.
  DenseWindowProposals(const DenseWindowParams& params, std::vector<LinearFilter> filters);

  std::string method() const override { return "dense_windows"; }
  // Needs input.feature_map (std::invalid_argument otherwise); the image is
  // not read. Proposal::component is the filter index.
  std::vector<Proposal> propose(const ProposalInput& input) const override;

  // The category model changes online (paper §3.3); its new filters replace the old.
  void setFilters(std::vector<LinearFilter> filters);
  const std::vector<LinearFilter>& filters() const { return filters_; }
  const DenseWindowParams& params() const { return params_; }

 private:
  DenseWindowParams params_;
  std::vector<LinearFilter> filters_;
};

}  // namespace odamot::proposals
