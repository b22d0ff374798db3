#include "odamot/transport/channels.hpp"

#include <array>
#include <stdexcept>

namespace odamot::transport {

int dedicatedPortOffset(std::string_view base) {
  // Append only: a new channel must not move the ports of the others (processes of
  // several builds may share a bus).
  static constexpr std::array<std::string_view, 7> kDedicable{
      channels::kImage,   channels::kFeatures, channels::kFlow,          channels::kTracks,
      channels::kSamples, channels::kModels,   channels::kModelSnapshots};
  for (std::size_t i = 0; i < kDedicable.size(); ++i) {
    if (kDedicable[i] == base) return static_cast<int>(i) + 1;
  }
  throw std::invalid_argument("'" + std::string(base) +
                              "' cannot have a bus of its own (one of IMAGE, FEATURES, FLOW, TRACKS, SAMPLES, MODELS, "
                              "MODEL_SNAPSHOTS; STATUS and CONTROL stay on the run's bus)");
}

std::string prefixedChannel(std::string_view prefix, std::string_view base) {
  std::string name(prefix);
  name += base;
  return name;
}

}  // namespace odamot::transport
