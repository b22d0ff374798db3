#include "odamot/nodes/compatibility.hpp"

#include <string>

#include "odamot/common/fingerprint.hpp"
#include "odamot/transport/message_codec.hpp"

namespace odamot::nodes {

using transport::MessageError;

void requireCompatible(const pipeline::FeatureFrame& frame, const features::FeaturePooler& pooler) {
  if (frame.map.kind != pooler.kind() || frame.map.params_hash != pooler.paramsHash()) {
    throw MessageError("FEATURES of frame " + std::to_string(frame.header.frame) + " hold a '" + frame.map.kind +
                       "' map with parameters " + hashText(frame.map.params_hash) +
                       ", but this node's profile pools '" + pooler.kind() + "' with " + hashText(pooler.paramsHash()) +
                       " (the features process runs another profile)");
  }
}

void requireCompatible(const pipeline::ModelFrame& frame, const features::FeaturePooler& pooler) {
  auto check = [&](const detector::LinearModel& m, const std::string& which) {
    if (m.feature_kind != pooler.kind()) {
      throw MessageError("MODELS of frame " + std::to_string(frame.header.frame) + ": " + which + " is a '" +
                         m.feature_kind + "' model, this node pools '" + pooler.kind() + "'");
    }
    const int dim = pooler.dimension(m.geometry);
    if (m.weights.size() != dim) {
      throw MessageError("MODELS of frame " + std::to_string(frame.header.frame) + ": " + which + " has " +
                         std::to_string(m.weights.size()) + " weights, its " + std::to_string(m.geometry.rows) + " x " +
                         std::to_string(m.geometry.cols) + " template needs " + std::to_string(dim));
    }
  };
  for (std::size_t c = 0; c < frame.models.category.size(); ++c)
    check(frame.models.category[c], "component " + std::to_string(c));
  for (const auto& [id, m] : frame.models.targets) check(m, "target " + std::to_string(id));
}

}  // namespace odamot::nodes
