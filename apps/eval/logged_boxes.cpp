#include "logged_boxes.hpp"

#include <utility>

#include "odamot/common/error.hpp"
#include "odamot/nodes/track_log.hpp"

namespace odamot::eval_app {

LoggedBoxes readLoggedBoxes(const std::string& path, const std::string& channel,
                            const std::vector<eval::SequenceRange>& ranges, const std::string& type) {
  const nodes::TrackLog log = nodes::readTrackLog(path, channel);
  LoggedBoxes out;
  for (const auto& [sequence, frames] : log.sequences) {
    const eval::SequenceRange* range = nullptr;
    for (const auto& r : ranges) {
      if (r.name == sequence) range = &r;
    }
    if (range == nullptr) {
      out.other_sequences.push_back(sequence);
      continue;
    }
    eval::SequenceBoxes boxes(*range, path);
    for (const auto& [frame, list] : frames) {
      if (frame >= range->end_frame) {
        throw InputError(list.file, 0,
                         "event " + std::to_string(list.event) + " on " + channel + ": frame " + std::to_string(frame) +
                             " is beyond the end of sequence " + sequence + " (" + std::to_string(range->numFrames()) +
                             " frames, " + std::to_string(range->first_frame) + " .. " +
                             std::to_string(range->end_frame - 1) + ")");
      }
      for (const track_t& track : list.message.tracks) {
        if (track.state != track_t::STATE_TRACKED) continue;
        eval::TrackBox box;
        box.id = track.id;
        box.box = {track.box[0], track.box[1], track.box[2], track.box[3]};
        box.type = type;
        box.record = static_cast<int>(list.event);
        boxes.add(frame, std::move(box));
      }
    }
    out.sequences.emplace(sequence, std::move(boxes));
  }
  return out;
}

}  // namespace odamot::eval_app
