#pragma once

#include "odamot/common/box.hpp"

namespace odamot::tracking {

// Mirrors odamot::track_t's STATE_* values (static_asserts in apps/node_support/src/conversions.cpp).
enum class TrackState { kTracked = 0, kLost = 1, kEnded = 2 };

// One target in one frame, the output of every tracker of this module.
struct TrackedObject {
  int id = -1;       // stable over the sequence, never reused
  Box box;           // image pixels; meaningless unless kTracked
  double score = 0;  // probability in [0, 1]
  TrackState state = TrackState::kTracked;

  bool operator==(const TrackedObject& o) const {
    return id == o.id && box == o.box && score == o.score && state == o.state;
  }
};

}  // namespace odamot::tracking
