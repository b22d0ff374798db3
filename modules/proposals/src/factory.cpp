#include "odamot/proposals/factory.hpp"

#include <stdexcept>

namespace odamot::proposals {

ProposalParams ProposalParams::fromConfig(const ConfigSection& s) {
  ProposalParams p;
  s.read("method", p.method, {"edge_boxes", "bing", "dense_windows", "yolo_heads"});
  p.edge_boxes = EdgeBoxesParams::fromConfig(s.section("edge_boxes", true));
  p.bing = BingParams::fromConfig(s.section("bing", true));
  p.dense_windows = DenseWindowParams::fromConfig(s.section("dense_windows", true));
  p.yolo_heads = HeadProposalParams::fromConfig(s.section("yolo_heads", true));
  s.finish();
  return p;
}

std::unique_ptr<ProposalGenerator> createProposalGenerator(const ProposalParams& params,
                                                           CategoryProposalModel category) {
  if (params.method == "edge_boxes") return std::make_unique<EdgeBoxesProposals>(params.edge_boxes);
  if (params.method == "bing") return std::make_unique<BingProposals>(params.bing);
  if (params.method == "dense_windows") {
    return std::make_unique<DenseWindowProposals>(params.dense_windows, std::move(category.filters));
  }
  if (params.method == "yolo_heads") {
    return std::make_unique<HeadProposals>(params.yolo_heads, std::move(category.heads), category.class_index);
  }
  throw ConfigError("proposals: unknown method '" + params.method +
                    "' (expected edge_boxes, bing, dense_windows or yolo_heads)");
}

}  // namespace odamot::proposals
