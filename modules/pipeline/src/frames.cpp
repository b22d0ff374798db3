#include "odamot/pipeline/frames.hpp"

namespace odamot::pipeline {

void FeatureFrame::decode() { map = features::dequantize(quantized); }

std::vector<Box> FeatureFrame::proposalBoxes() const {
  std::vector<Box> boxes;
  boxes.reserve(proposals.size());
  for (const auto& p : proposals) boxes.push_back(p.box);
  return boxes;
}

void FlowFrame::decode() {
  field = previous_frame >= 0 ? flow::dequantize(quantized) : flow::FlowField{};
}

}  // namespace odamot::pipeline
