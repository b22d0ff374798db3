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

// `prefix` + `base`, e.g. "test7_" + "IMAGE".
std::string prefixedChannel(std::string_view prefix, std::string_view base);

}  // namespace odamot::transport
