#pragma once

// A recorded run's tracks (nodes::readTrackLog) as the evaluator's
// per-sequence boxes.

#include <map>
#include <string>
#include <vector>

#include "odamot/eval/sequence.hpp"

namespace odamot::eval_app {

struct LoggedBoxes {
  std::map<std::string, eval::SequenceBoxes> sequences;  // the requested sequences present in the log
  std::vector<std::string> other_sequences;              // in the log but not requested
};

// The track lists on `channel` of the log at `path`, read (and checked) by
// nodes::readTrackLog, with its rule for lockstep re-sends. Only
// STATE_TRACKED tracks are output boxes, each given `type` (the evaluated
// KITTI class, or empty); a box's record is its event number. Throws
// InputError as readTrackLog does, and naming the event for a frame past its
// sequence's end.
LoggedBoxes readLoggedBoxes(const std::string& path, const std::string& channel,
                            const std::vector<eval::SequenceRange>& ranges, const std::string& type);

}  // namespace odamot::eval_app
