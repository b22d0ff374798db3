#include "track_log.hpp"

#include <set>
#include <utility>

#include <lcm/lcm-cpp.hpp>

#include "odamot/common/error.hpp"
#include "odamot/track_list_t.hpp"

namespace odamot::eval_app {

TrackLog readTrackLog(const std::string& path, const std::string& channel,
                      const std::vector<eval::SequenceRange>& ranges, const std::string& type) {
  lcm::LogFile log(path, "r");
  if (!log.good()) throw InputError(path, 0, "cannot open the LCM log");
  std::map<std::string, const eval::SequenceRange*> wanted;
  for (const auto& r : ranges) wanted[r.name] = &r;

  TrackLog out;
  std::set<std::string> channels, others;
  std::map<std::pair<std::string, int>, int64_t> first_event;  // (sequence, frame) -> event
  long on_channel = 0;
  for (const lcm::LogEvent* ev = log.readNextEvent(); ev != nullptr; ev = log.readNextEvent()) {
    channels.insert(ev->channel);
    if (ev->channel != channel) continue;
    ++on_channel;
    const int record = static_cast<int>(ev->eventnum);
    odamot::track_list_t msg;
    if (msg.decode(ev->data, 0, ev->datalen) < 0) {
      throw InputError(path, record,
                       "event " + std::to_string(ev->eventnum) + " on " + channel +
                           ": cannot decode odamot::track_list_t (" + std::to_string(ev->datalen) + " bytes)");
    }
    const std::string& seq = msg.header.sequence;
    const auto [it, inserted] = first_event.emplace(std::make_pair(seq, msg.header.frame), ev->eventnum);
    if (!inserted) {
      throw InputError(path, record,
                       "event " + std::to_string(ev->eventnum) + ": a second track list for sequence " + seq +
                           " frame " + std::to_string(msg.header.frame) + " (first in event " +
                           std::to_string(it->second) + ")");
    }
    const auto range = wanted.find(seq);
    if (range == wanted.end()) {
      others.insert(seq);
      continue;
    }
    auto slot = out.sequences.find(seq);
    if (slot == out.sequences.end()) slot = out.sequences.emplace(seq, eval::SequenceBoxes(*range->second, path)).first;
    for (const odamot::track_t& track : msg.tracks) {
      if (track.state != odamot::track_t::STATE_TRACKED) continue;
      eval::TrackBox box;
      box.id = track.id;
      box.box = {track.box[0], track.box[1], track.box[2], track.box[3]};
      if (box.box.w < 0 || box.box.h < 0) {
        throw InputError(path, record,
                         "event " + std::to_string(ev->eventnum) + ": track " + std::to_string(track.id) +
                             " has a negative width or height");
      }
      box.type = type;
      box.record = record;
      slot->second.add(msg.header.frame, std::move(box));
    }
  }
  if (channels.empty()) throw InputError(path, 0, "no event in the log (empty, or not an lcm-logger log)");
  if (on_channel == 0) {
    std::string present;
    for (const auto& c : channels) present += (present.empty() ? "" : ", ") + c;
    throw InputError(path, 0, "no event on channel '" + channel + "'; channels in the log: " + present);
  }
  for (const auto& [name, boxes] : out.sequences) boxes.requireUniqueIds();
  out.other_sequences.assign(others.begin(), others.end());
  return out;
}

}  // namespace odamot::eval_app
