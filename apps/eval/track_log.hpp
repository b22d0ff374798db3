#pragma once

// Tracker output recorded by lcm-logger: odamot::track_list_t messages on one
// channel, turned into the evaluator's per-sequence boxes.

#include <map>
#include <string>
#include <vector>

#include "odamot/eval/sequence.hpp"

namespace odamot::eval_app {

struct TrackLog {
  std::map<std::string, eval::SequenceBoxes> sequences;  // the requested sequences present in the log
  std::vector<std::string> other_sequences;              // in the log but not requested
};

// Reads every track_list_t on `channel`. Messages are keyed by their header's
// sequence and frame (never by log timestamps); only STATE_TRACKED tracks are
// output boxes, each given `type` (the evaluated KITTI class, or empty). A
// box's record is its event number. Throws InputError naming the log (and the
// event) for an unreadable log, no event on the channel, an undecodable
// message, a second message for the same frame, a frame past its sequence's
// end, a non-finite or inverted box, or a track id twice in a frame.
TrackLog readTrackLog(const std::string& path, const std::string& channel,
                      const std::vector<eval::SequenceRange>& ranges, const std::string& type);

}  // namespace odamot::eval_app
