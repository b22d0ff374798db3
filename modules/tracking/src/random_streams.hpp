#pragma once

#include <cstdint>

namespace odamot::tracking {

// Every random stream of the tracker and its particle filters. A stream is
// keyed by (config seed, target id, frame * kStreamsPerFrame + purpose), so
// the draws of one target in one frame never overlap between purposes and do
// not depend on the order in which targets are processed.
enum class RngStream : uint64_t {
  kScatter = 0,    // ParticleFilter: initial particles, and re-initialisation of a re-found target
  kPredict = 1,    // ParticleFilter: transition noise
  kResample = 2,   // ParticleFilter: systematic resampling offset
  kNegatives = 3,  // Tracker: negative mining
};
constexpr uint64_t kStreamsPerFrame = 4;

inline uint64_t streamOf(int frame, RngStream purpose) {
  return static_cast<uint64_t>(frame) * kStreamsPerFrame + static_cast<uint64_t>(purpose);
}

}  // namespace odamot::tracking
