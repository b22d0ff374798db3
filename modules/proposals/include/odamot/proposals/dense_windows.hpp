#pragma once

#include <vector>

#include "odamot/common/config.hpp"
#include "odamot/features/dense_scoring.hpp"
#include "odamot/features/feature_map.hpp"
#include "odamot/proposals/proposal.hpp"

namespace odamot::proposals {

// Dense windows, the fast profile's proposals: every placement of the
// category model's filters (e.g. DPM root filters) on every level of an fhog
// pyramid is scored by features::scoreDense, the best top_k survive greedy
// NMS, and sample_ratio * top_k further windows are drawn uniformly over
// levels, filters and positions so that the learner also sees low-scoring
// negatives.
//
// The filters are the generic pre-trained detector's, fixed for the whole
// run: proposals do not follow the adapted category model w_bar(t). In the
// paper proposals are category-agnostic (Edge Boxes) and w_bar(t-1) scores
// every proposal in the tracker, which is how the adapted detector finds new
// targets; and the features process must not wait for the learner's MODELS
// (docs/architecture.md, "Proposals stay generic").
struct DenseWindowParams {
  // Number of best-scoring windows kept after NMS.
  int top_k = 1000;
  // A window overlapping a better kept one by more than this IoU is suppressed.
  double nms_iou = 0.65;
  // Sampled windows per top window (0.25: 250 sampled for top_k 1000).
  double sample_ratio = 0.25;
  // Seed of the sampling stream; each frame has its own stream (seed, frame).
  int seed = 4;
  // A window may hang outside the image by up to this share of its filter's
  // rows and columns (DPM's padding, for truncated objects); boxes are clipped.
  double max_outside_fraction = 0.5;

  static DenseWindowParams fromConfig(const ConfigSection& section);
  void validate() const;
};

class DenseWindowProposals : public ProposalGenerator {
 public:
  // Throws std::invalid_argument for no filters or a filter whose weight
  // count is not rows * cols * 32 (fhog), and ConfigError for invalid params.
  DenseWindowProposals(const DenseWindowParams& params, std::vector<features::GridFilter> filters);

  std::string method() const override { return "dense_windows"; }
  // Needs input.feature_map, an fhog map (std::invalid_argument otherwise);
  // the image is not read. Proposal::filter is the filter index; every
  // component scores every window (Proposal::component -1).
  std::vector<Proposal> propose(const ProposalInput& input) const override;

  const std::vector<features::GridFilter>& filters() const { return filters_; }
  const DenseWindowParams& params() const { return params_; }

 private:
  DenseWindowParams params_;
  std::vector<features::GridFilter> filters_;
};

}  // namespace odamot::proposals
