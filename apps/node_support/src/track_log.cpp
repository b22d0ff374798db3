#include "odamot/nodes/track_log.hpp"

#include <cstdio>
#include <filesystem>
#include <set>
#include <utility>

#include <lcm/lcm-cpp.hpp>

#include "odamot/common/error.hpp"
#include "odamot/nodes/conversions.hpp"
#include "odamot/pipeline/results.hpp"
#include "odamot/transport/log_parts.hpp"
#include "odamot/transport/message_codec.hpp"
#include "odamot/transport/validate.hpp"

namespace odamot::nodes {
namespace {

// Bytes of an event in lcm-logger's format: sync word, event number,
// timestamp, channel length, data length, channel, data.
int64_t eventBytes(const lcm::LogEvent& event) {
  return 4 + 8 + 8 + 4 + 4 + static_cast<int64_t>(event.channel.size()) + event.datalen;
}

std::string joined(const std::set<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

track_list_t decodeTrackList(const lcm::LogEvent& event) {
  track_list_t msg = transport::decodeMessage<track_list_t>(event.data, static_cast<std::size_t>(event.datalen));
  transport::validate(msg);
  return msg;
}

std::vector<uint8_t> payload(const lcm::LogEvent& event) {
  const auto* bytes = static_cast<const uint8_t*>(event.data);
  return std::vector<uint8_t>(bytes, bytes + event.datalen);
}

}  // namespace

namespace {

// What readTrackLog keeps across the parts of a log.
struct TrackLogReading {
  TrackLog log;
  std::set<std::string> channels;
  // The bytes of each (sequence, frame)'s first list, to tell re-sends from conflicts.
  std::map<std::pair<std::string, int>, std::vector<uint8_t>> first_payloads;
};

// Whether the `length` bytes of `path` from `offset` on are the start of an
// event cut short: lcm-logger's sync word, and fewer bytes than its header
// (sync word, event number, timestamp, channel and data lengths, big-endian)
// says the event has.
bool isAnEventCutShort(const std::string& path, int64_t offset, int64_t length) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return false;
  unsigned char header[28] = {};
  const std::size_t got = fseeko(file, offset, SEEK_SET) == 0 ? std::fread(header, 1, sizeof header, file) : 0;
  std::fclose(file);
  if (got < 4 || header[0] != 0xED || header[1] != 0xA1 || header[2] != 0xDA || header[3] != 0x01) return false;
  if (got < sizeof header) return true;
  auto u32 = [&](int at) {
    return (int64_t{header[at]} << 24) | (int64_t{header[at + 1]} << 16) | (int64_t{header[at + 2]} << 8) |
           int64_t{header[at + 3]};
  };
  return static_cast<int64_t>(sizeof header) + u32(20) + u32(24) > length;
}

// `killed`: the part is followed by another, so its logger died (odamot-launch
// restarts it into a new part), and its last event may be cut short.
void readTrackLogPart(const std::string& path, int part, bool killed, const std::string& channel,
                      TrackLogReading& reading) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, 0, "no such LCM log file");
  const auto file_bytes = static_cast<int64_t>(std::filesystem::file_size(path, ec));
  lcm::LogFile log(path, "r");
  if (!log.good()) throw InputError(path, 0, "cannot open as an LCM log");
  // Where the last complete event ended. LCM's reader stops silently at a
  // truncated event (and, before LCM 1.4, skips bytes that are not an event),
  // so both are checked here.
  int64_t end_of_events = 0;
  std::string last_event = "the start of the log";
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    const int64_t end = ftello(log.getFilePtr());
    const std::string where = "event " + std::to_string(event->eventnum) + " on " + event->channel;
    if (end - eventBytes(*event) != end_of_events) {
      throw InputError(path, 0,
                       std::to_string(end - eventBytes(*event) - end_of_events) + " bytes after " + last_event +
                           " are not an LCM event (a corrupt log)");
    }
    end_of_events = end;
    last_event = where;
    reading.channels.insert(event->channel);
    if (event->channel != channel) continue;
    track_list_t msg;
    try {
      msg = decodeTrackList(*event);
    } catch (const std::exception& e) {
      throw InputError(path, 0, where + ": " + e.what());
    }
    std::map<int, LoggedTrackList>& frames = reading.log.sequences[msg.header.sequence];
    const auto [it, first] = frames.emplace(msg.header.frame, LoggedTrackList{event->eventnum, part, path, msg});
    if (first) {
      reading.first_payloads.emplace(std::make_pair(msg.header.sequence, msg.header.frame), payload(*event));
      continue;
    }
    if (reading.first_payloads.at({msg.header.sequence, msg.header.frame}) != payload(*event)) {
      throw InputError(path, 0,
                       where + ": a second, different track list for sequence " + msg.header.sequence + " frame " +
                           std::to_string(msg.header.frame) + " (the first is event " +
                           std::to_string(it->second.event) + " of " + it->second.file + ")");
    }
    ++reading.log.repeats;
  }
  if (end_of_events == 0 && file_bytes == 0 && part > 0) return;  // a part its logger died in before the first event
  if (end_of_events == 0) {
    throw InputError(path, 0, "no event in the log (empty, not an lcm-logger log, or corrupt from its start)");
  }
  // A logger killed while it wrote an event leaves the start of that event:
  // lost like the frames published while it was down (the launcher names
  // them: it counts only complete events too).
  if (end_of_events != file_bytes && !(killed && isAnEventCutShort(path, end_of_events, file_bytes - end_of_events))) {
    throw InputError(path, 0,
                     "the " + std::to_string(file_bytes - end_of_events) + " bytes after " + last_event +
                         " are not a complete LCM event (a truncated or corrupt log)");
  }
}

}  // namespace

TrackLog readTrackLog(const std::string& path, const std::string& channel) {
  TrackLogReading reading;
  const std::vector<std::string> parts = transport::logParts(path);
  for (std::size_t part = 0; part < parts.size(); ++part) {
    readTrackLogPart(parts[part], static_cast<int>(part), part + 1 < parts.size(), channel, reading);
  }
  reading.log.parts = static_cast<int>(parts.size());
  if (reading.log.sequences.empty()) {
    throw InputError(path, 0,
                     "no event on channel '" + channel + "'; channels in the log" +
                         (parts.size() > 1 ? " (" + std::to_string(parts.size()) + " parts)" : std::string()) + ": " +
                         joined(reading.channels));
  }
  return std::move(reading.log);
}

RecordedTracks readRecordedTracks(const std::string& path, const std::string& channel) {
  TrackLog log = readTrackLog(path, channel);
  if (log.sequences.size() > 1) {
    std::set<std::string> names;
    for (const auto& [name, frames] : log.sequences) names.insert(name);
    throw InputError(path, 0,
                     "track lists of " + std::to_string(names.size()) + " sequences on " + channel + " (" +
                         joined(names) + "); one log, one sequence");
  }
  RecordedTracks out;
  out.sequence = log.sequences.begin()->first;
  out.repeats = log.repeats;
  for (const auto& [frame, list] : log.sequences.begin()->second) out.frames.push_back(toTrackFrame(list.message));
  return out;
}

std::vector<io::KittiObject> kittiResultRows(const std::vector<pipeline::TrackFrame>& frames, const std::string& type) {
  std::vector<io::KittiObject> rows;
  for (const pipeline::TrackFrame& f : frames) pipeline::appendKittiResults(f, type, rows);
  return rows;
}

}  // namespace odamot::nodes
