#pragma once

// Tracks that stand still: on a fixed camera, a track whose box does not move
// for seconds is a person standing, or a track stuck on the background (a
// window, a lamp post). The demo's test bounds how many there are.

#include <vector>

#include "odamot/pipeline/frames.hpp"

namespace odamot::nodes {

// A track's longest stretch of consecutive frames, all tracked, in which its
// box centre stays within the radius of where it was at the stretch's first frame.
struct StationaryStretch {
  int id = -1;
  int first_frame = 0;
  int frames = 0;
};

// The tracks with such a stretch of at least `min_frames` frames within
// `radius_px`, by increasing id. `frames` is a run's TRACKS in frame order.
std::vector<StationaryStretch> stationaryTracks(const std::vector<pipeline::TrackFrame>& frames, int min_frames,
                                                double radius_px);

}  // namespace odamot::nodes
