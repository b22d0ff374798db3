#include "odamot/pipeline/frames.hpp"

namespace odamot::pipeline {

double toWirePrecision(double value) { return static_cast<float>(value); }

Box toWirePrecision(const Box& box) {
  return {toWirePrecision(box.x), toWirePrecision(box.y), toWirePrecision(box.w), toWirePrecision(box.h)};
}

void FeatureFrame::decode() { map = features::dequantize(quantized); }

std::vector<Box> FeatureFrame::proposalBoxes() const {
  std::vector<Box> boxes;
  boxes.reserve(proposals.size());
  for (const auto& p : proposals) boxes.push_back(p.box);
  return boxes;
}

std::vector<int> FeatureFrame::proposalComponents() const {
  std::vector<int> components;
  components.reserve(proposals.size());
  for (const auto& p : proposals) components.push_back(p.component);
  return components;
}

std::vector<double> FeatureFrame::proposalScores() const {
  std::vector<double> scores;
  scores.reserve(proposals.size());
  for (const auto& p : proposals) scores.push_back(p.objectness);
  return scores;
}

void FlowFrame::decode() { field = previous_frame >= 0 ? flow::dequantize(quantized) : flow::FlowField{}; }

}  // namespace odamot::pipeline
