#pragma once

// The tracker's output as lcm-logger recorded it: track_list_t on TRACKS,
// turned back into TrackFrames (for result files and overlays).

#include <string>
#include <vector>

#include "odamot/io/kitti_labels.hpp"
#include "odamot/pipeline/frames.hpp"

namespace odamot::nodes {

struct RecordedTracks {
  std::string sequence;
  std::vector<pipeline::TrackFrame> frames;  // in frame order, one per frame
  int repeats = 0;                           // identical re-publications (lockstep re-sends) skipped
};

// Reads every track_list_t on `channel` (the full name, prefix included).
// Messages are keyed on their header's frame, never on log time. Throws
// InputError naming the log and the event for an unreadable log, no message
// on the channel, an undecodable or invalid message, two sequences, or two
// different messages for one frame.
RecordedTracks readTrackLog(const std::string& path, const std::string& channel);

// The KITTI result rows of the tracked (output) boxes, as odamot-run writes them.
std::vector<io::KittiObject> kittiResultRows(const std::vector<pipeline::TrackFrame>& frames, const std::string& type);

}  // namespace odamot::nodes
