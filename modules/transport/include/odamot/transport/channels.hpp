#pragma once

#include <string>
#include <string_view>

namespace odamot::transport {

// The channel names of the process graph (ARCHITECTURE §2). A node prepends
// its configured prefix (TransportParams::channel_prefix), so that parallel
// runs on one network never cross-talk.
namespace channels {
inline constexpr std::string_view kImage = "IMAGE";        // image_t, from the player
inline constexpr std::string_view kFeatures = "FEATURES";  // features_t
inline constexpr std::string_view kFlow = "FLOW";          // flow_t
inline constexpr std::string_view kTracks = "TRACKS";      // track_list_t
inline constexpr std::string_view kSamples = "SAMPLES";    // sample_set_t
inline constexpr std::string_view kModels = "MODELS";      // model_set_t
// model_set_t, MODELS(t) again every recording.model_snapshot_every frames: what logs keep of the models.
inline constexpr std::string_view kModelSnapshots = "MODEL_SNAPSHOTS";
inline constexpr std::string_view kStatus = "STATUS";    // module_status_t, heartbeats
inline constexpr std::string_view kControl = "CONTROL";  // control_t, end of sequence and ACKs
}  // namespace channels

// The port offset of a channel on a bus of its own (TransportParams::dedicated_channels):
// 1 + its place among IMAGE, FEATURES, FLOW, TRACKS, SAMPLES, MODELS, MODEL_SNAPSHOTS, so
// that every process derives the same port from the run's URL. STATUS and CONTROL have none:
// the launcher, lcm-logger and every process need them on the run's own bus. Throws
// std::invalid_argument for those and for names that are no channel.
int dedicatedPortOffset(std::string_view base);

// `prefix` + `base`, e.g. "test7_" + "IMAGE".
std::string prefixedChannel(std::string_view prefix, std::string_view base);

}  // namespace odamot::transport
