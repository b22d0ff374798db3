#include "odamot/nodes/track_log.hpp"

#include "odamot/pipeline/results.hpp"

#include <filesystem>
#include <map>

#include <lcm/lcm-cpp.hpp>

#include "odamot/common/error.hpp"
#include "odamot/nodes/conversions.hpp"
#include "odamot/transport/message_codec.hpp"
#include "odamot/transport/validate.hpp"

namespace odamot::nodes {

RecordedTracks readTrackLog(const std::string& path, const std::string& channel) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path, 0, "no such LCM log file");
  lcm::LogFile log(path, "r");
  if (!log.good()) throw InputError(path, 0, "cannot open as an LCM log");
  std::map<int, std::pair<std::vector<uint8_t>, pipeline::TrackFrame>> frames;
  RecordedTracks out;
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    if (event->channel != channel) continue;
    const std::string where = "event " + std::to_string(event->eventnum) + " on " + channel;
    track_list_t msg;
    try {
      msg = transport::decodeMessage<track_list_t>(event->data, static_cast<std::size_t>(event->datalen));
      transport::validate(msg);
    } catch (const std::exception& e) {
      throw InputError(path, 0, where + ": " + e.what());
    }
    if (out.sequence.empty()) out.sequence = msg.header.sequence;
    if (msg.header.sequence != out.sequence) {
      throw InputError(
          path, 0,
          where + ": sequence '" + msg.header.sequence + "' after '" + out.sequence + "' (one log, one sequence)");
    }
    const auto* bytes = static_cast<const uint8_t*>(event->data);
    std::vector<uint8_t> payload(bytes, bytes + event->datalen);
    const auto it = frames.find(msg.header.frame);
    if (it != frames.end()) {
      if (it->second.first != payload) {
        throw InputError(path, 0,
                         where + ": a second, different track list for frame " + std::to_string(msg.header.frame));
      }
      ++out.repeats;
      continue;
    }
    frames.emplace(msg.header.frame, std::make_pair(std::move(payload), toTrackFrame(msg)));
  }
  if (frames.empty()) throw InputError(path, 0, "no track_list_t message on channel '" + channel + "'");
  for (auto& [frame, entry] : frames) out.frames.push_back(std::move(entry.second));
  return out;
}

std::vector<io::KittiObject> kittiResultRows(const std::vector<pipeline::TrackFrame>& frames, const std::string& type) {
  std::vector<io::KittiObject> rows;
  for (const pipeline::TrackFrame& f : frames) pipeline::appendKittiResults(f, type, rows);
  return rows;
}

}  // namespace odamot::nodes
