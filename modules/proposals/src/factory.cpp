#include "odamot/proposals/factory.hpp"

#include <stdexcept>

namespace odamot::proposals {

ProposalParams ProposalParams::fromConfig(const ConfigSection& s) {
  ProposalParams p;
  s.read("method", p.method, {"edge_boxes", "bing", "dense_windows"});
  p.edge_boxes = EdgeBoxesParams::fromConfig(s.section("edge_boxes", true));
  p.bing = BingParams::fromConfig(s.section("bing", true));
  p.dense_windows = DenseWindowParams::fromConfig(s.section("dense_windows", true));
  s.finish();
  return p;
}

std::unique_ptr<ProposalGenerator> createProposalGenerator(const ProposalParams& params,
                                                           std::vector<features::GridFilter> category_filters) {
  if (params.method == "edge_boxes") return std::make_unique<EdgeBoxesProposals>(params.edge_boxes);
  if (params.method == "bing") return std::make_unique<BingProposals>(params.bing);
  if (params.method == "dense_windows") {
    return std::make_unique<DenseWindowProposals>(params.dense_windows, std::move(category_filters));
  }
  throw ConfigError("proposals: unknown method '" + params.method + "' (expected edge_boxes, bing or dense_windows)");
}

}  // namespace odamot::proposals
