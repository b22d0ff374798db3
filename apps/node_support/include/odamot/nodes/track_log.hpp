#pragma once

// The tracker's output as lcm-logger recorded it: track_list_t messages on
// TRACKS. One reader for every tool that reads such a log (odamot-eval,
// odamot-log-results, odamot-overlay, the replay tests).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "odamot/io/kitti_labels.hpp"
#include "odamot/pipeline/frames.hpp"
#include "odamot/track_list_t.hpp"

namespace odamot::nodes {

// The track list of one frame, as first recorded.
struct LoggedTrackList {
  int64_t event = 0;  // lcm-logger's event number in its part
  int part = 0;       // the log part (transport::logParts), 0 for the first file
  std::string file;   // the part's file
  track_list_t message;
};

// The track lists of a log on one channel.
struct TrackLog {
  // sequence -> frame -> its track list, keyed by the messages' headers (never
  // by log time); the frames of a sequence in increasing order.
  std::map<std::string, std::map<int, LoggedTrackList>> sequences;
  // Identical copies of a frame's list that were skipped (lockstep re-sends).
  int repeats = 0;
  // Files read: 1, or more for a log that lcm-logger restarts wrote in parts.
  int parts = 1;
};

// Reads every track_list_t on `channel` (the full name, prefix included) of
// the log `path` and of its further parts, if any (transport::logParts: a
// killed lcm-logger that odamot-launch restarted wrote them), as one log.
// Each message is decoded strictly (its fingerprint, no field cut short, no
// bytes after its end) and validated (transport::validate: finite boxes of
// non-negative size, unique ids, known states, scores in [0, 1]).
//
// Re-sends: in lockstep the player re-sends a frame whose ACK is late, and the
// tracker re-publishes that frame's TRACKS, so a log may hold a frame twice.
// An identical copy (the same bytes) is skipped and counted in `repeats`; a
// different second list for the same sequence and frame is an error.
//
// Throws InputError "<path>: event <n> on <channel>: <what>" for a message
// that does not decode or validate, or a second different list for a frame;
// "<path>: ..." for a missing or unreadable file, a log with no event (a
// later part may be empty: its logger died before it recorded anything), no
// event on the channel in any part (naming the channels there are), or bytes
// that are not a complete LCM event (a truncated or corrupt log); the path is
// the part's. Only a part followed by another (its logger was killed) may end
// in the start of an event, which is left out.
TrackLog readTrackLog(const std::string& path, const std::string& channel);

// The tracks of a log of one sequence, as TrackFrames.
struct RecordedTracks {
  std::string sequence;
  std::vector<pipeline::TrackFrame> frames;  // in frame order, one per frame
  int repeats = 0;                           // identical re-publications skipped (TrackLog::repeats)
};

// readTrackLog for a log of one sequence (odamot-log-results, odamot-overlay);
// also an InputError naming both if it holds two sequences.
RecordedTracks readRecordedTracks(const std::string& path, const std::string& channel);

// The KITTI result rows of the tracked (output) boxes, as odamot-run writes them.
std::vector<io::KittiObject> kittiResultRows(const std::vector<pipeline::TrackFrame>& frames, const std::string& type);

}  // namespace odamot::nodes
