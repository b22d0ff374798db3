#pragma once

#include <memory>
#include <string>
#include <vector>

#include "odamot/common/config.hpp"
#include "odamot/proposals/bing.hpp"
#include "odamot/proposals/dense_windows.hpp"
#include "odamot/proposals/edge_boxes.hpp"

namespace odamot::proposals {

// The `proposals` config section: which method, and each method's params.
struct ProposalParams {
  // One of: edge_boxes (paper profile), dense_windows (fast profile), bing.
  std::string method = "edge_boxes";
  EdgeBoxesParams edge_boxes;
  BingParams bing;
  DenseWindowParams dense_windows;

  static ProposalParams fromConfig(const ConfigSection& section);
};

// The configured generator. Dense windows score with `category_filters`
// (std::invalid_argument when there are none); the other methods ignore them.
std::unique_ptr<ProposalGenerator> createProposalGenerator(const ProposalParams& params,
                                                           std::vector<features::GridFilter> category_filters = {});

}  // namespace odamot::proposals
