#pragma once

#include <memory>
#include <string>
#include <vector>

#include "odamot/common/config.hpp"
#include "odamot/proposals/bing.hpp"
#include "odamot/proposals/dense_windows.hpp"
#include "odamot/proposals/edge_boxes.hpp"
#include "odamot/proposals/head_proposals.hpp"

namespace odamot::proposals {

// The `proposals` config section: which method, and each method's params.
struct ProposalParams {
  // One of: edge_boxes (paper profile), dense_windows (fast profile), bing,
  // yolo_heads (CNN profiles).
  std::string method = "edge_boxes";
  EdgeBoxesParams edge_boxes;
  BingParams bing;
  DenseWindowParams dense_windows;
  HeadProposalParams yolo_heads;

  static ProposalParams fromConfig(const ConfigSection& section);
};

// What the generic detector lends the methods that are its own best windows.
struct CategoryProposalModel {
  // dense_windows: the category's components as filters over fhog.
  std::vector<features::GridFilter> filters;
  // yolo_heads: the network's detection heads and the class they score.
  std::vector<features::YoloHead> heads;
  int class_index = -1;
};

// The configured generator. Dense windows need `category.filters`, head
// proposals `category.heads` (std::invalid_argument without them); the other
// methods ignore the category.
std::unique_ptr<ProposalGenerator> createProposalGenerator(const ProposalParams& params,
                                                           CategoryProposalModel category = {});

}  // namespace odamot::proposals
