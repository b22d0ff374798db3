#include "odamot/nodes/stage_timing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <lcm/lcm-cpp.hpp>

#include "odamot/common/error.hpp"
#include "odamot/common/json_text.hpp"
#include "odamot/features_t.hpp"
#include "odamot/flow_t.hpp"
#include "odamot/image_t.hpp"
#include "odamot/model_set_t.hpp"
#include "odamot/module_status_t.hpp"
#include "odamot/sample_set_t.hpp"
#include "odamot/track_list_t.hpp"
#include "odamot/transport/channels.hpp"
#include "odamot/transport/log_parts.hpp"
#include "odamot/transport/message_codec.hpp"

namespace odamot::nodes {
namespace {

namespace channels = transport::channels;
// Base channel -> frame -> first receive time (microseconds).
using Arrivals = std::map<std::string, std::map<int, int64_t>>;

template <class Msg>
std::optional<int> frameOf(const lcm::LogEvent& e) {
  try {
    return transport::decodeMessage<Msg>(e.data, static_cast<std::size_t>(e.datalen)).header.frame;
  } catch (const std::exception&) {
    return std::nullopt;  // a fault-injection message: not a frame
  }
}

// Mean, nearest-rank percentiles and maximum of `ms` (in frame order).
StageLatency summarize(const std::string& stage, std::vector<double> ms) {
  StageLatency s;
  s.stage = stage;
  s.frames = static_cast<int>(ms.size());
  s.samples_ms = ms;
  if (ms.empty()) return s;
  std::sort(ms.begin(), ms.end());
  auto rank = [&](double p) { return ms[static_cast<std::size_t>(std::ceil(p * ms.size())) - 1]; };
  for (double v : ms) s.mean_ms += v;
  s.mean_ms /= ms.size();
  s.p50_ms = rank(0.50);
  s.p95_ms = rank(0.95);
  s.max_ms = ms.back();
  return s;
}

StageLatency latency(const std::string& stage, const Arrivals& a, std::string_view output,
                     const std::vector<std::pair<std::string_view, int>>& inputs) {
  std::vector<double> delays;
  const auto out = a.find(std::string(output));
  if (out == a.end()) return summarize(stage, delays);
  for (const auto& [frame, t_out] : out->second) {
    std::optional<int64_t> ready;
    bool all = true;
    for (const auto& [channel, offset] : inputs) {
      const int f = frame + offset;
      if (f < 0) continue;  // MODELS(-1): the initial models, never sent
      const auto in = a.find(std::string(channel));
      if (in == a.end() || in->second.count(f) == 0) {
        all = false;
        break;
      }
      const int64_t t_in = in->second.at(f);
      ready = std::max(ready.value_or(t_in), t_in);
    }
    if (!all || !ready) continue;
    delays.push_back((t_out - *ready) / 1e3);
  }
  return summarize(stage, delays);
}

// Pseudo-channel of the player's per-frame statuses: frame -> when IMAGE(t) went out.
constexpr const char* kImagePublished = "player STATUS";

}  // namespace

RunTiming measureRunTiming(const std::string& log, const std::string& prefix) {
  Arrivals arrivals;
  RunTiming timing;
  auto base = [&](const std::string& channel) -> std::optional<std::string> {
    if (channel.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
    return channel.substr(prefix.size());
  };
  // The parts of a log that restarts of lcm-logger wrote, as one log.
  for (const std::string& part : transport::logParts(log)) {
    if (!std::filesystem::is_regular_file(part)) throw InputError(part, 0, "no such LCM log file");
    lcm::LogFile file(part, "r");
    if (!file.good()) throw InputError(part, 0, "cannot open as an LCM log");
    while (const lcm::LogEvent* e = file.readNextEvent()) {
      const auto name = base(e->channel);
      if (!name) continue;
      std::optional<int> frame;
      if (*name == channels::kImage)
        frame = frameOf<image_t>(*e);
      else if (*name == channels::kFeatures)
        frame = frameOf<features_t>(*e);
      else if (*name == channels::kFlow)
        frame = frameOf<flow_t>(*e);
      else if (*name == channels::kTracks)
        frame = frameOf<track_list_t>(*e);
      else if (*name == channels::kSamples)
        frame = frameOf<sample_set_t>(*e);
      else if (*name == channels::kModels)
        frame = frameOf<model_set_t>(*e);
      else if (*name == channels::kStatus) {
        try {
          const auto s = transport::decodeMessage<module_status_t>(e->data, static_cast<std::size_t>(e->datalen));
          timing.modules[s.module] = {s.frames_processed, s.frames_dropped, s.errors, s.last_error};
          // The first status naming frame t is the one sent with it.
          if (s.module == "player" && s.header.frame >= 0) {
            arrivals[kImagePublished].emplace(s.header.frame, s.wall_utime);
          }
        } catch (const std::exception&) {
        }
      }
      if (frame && arrivals[*name].emplace(*frame, e->timestamp).second) {
        ChannelSize& size = timing.channels[*name];
        ++size.frames;
        size.mean_bytes += e->datalen;
        size.max_bytes = std::max<long long>(size.max_bytes, e->datalen);
      }
    }
  }
  for (auto& [channel, size] : timing.channels) size.mean_bytes /= size.frames;
  using C = std::pair<std::string_view, int>;
  timing.stages = {
      latency("features", arrivals, channels::kFeatures, {C{channels::kImage, 0}}),
      latency("flow", arrivals, channels::kFlow, {C{channels::kImage, 0}}),
      latency("tracker", arrivals, channels::kTracks,
              {C{channels::kFeatures, 0}, C{channels::kFlow, 0}, C{channels::kModels, -1}}),
      latency("learner", arrivals, channels::kModels, {C{channels::kFeatures, 0}, C{channels::kSamples, 0}}),
      latency("end-to-end", arrivals, channels::kModels, {C{channels::kImage, 0}}),
      latency("image-to-tracks", arrivals, channels::kTracks, {C{kImagePublished, 0}}),
  };
  return timing;
}

std::string formatRunTiming(const RunTiming& timing) {
  std::string out = "channel      frames  mean bytes   max bytes\n";
  char line[256];
  for (const auto& [channel, size] : timing.channels) {
    std::snprintf(line, sizeof line, "%-12s %6d %11.0f %11lld\n", channel.c_str(), size.frames, size.mean_bytes,
                  size.max_bytes);
    out += line;
  }
  out += "stage            frames  mean ms   p50 ms   p95 ms   max ms   (output(t) - last input of t, receive times)\n";
  for (const StageLatency& s : timing.stages) {
    std::snprintf(line, sizeof line, "%-16s %6d %8.1f %8.1f %8.1f %8.1f\n", s.stage.c_str(), s.frames, s.mean_ms,
                  s.p50_ms, s.p95_ms, s.max_ms);
    out += line;
  }
  out += "module       processed  dropped  errors  last error\n";
  for (const auto& [module, c] : timing.modules) {
    std::snprintf(line, sizeof line, "%-12s %9lld %8lld %7lld  ", module.c_str(), c.frames_processed, c.frames_dropped,
                  c.errors);
    out += line + c.last_error + "\n";
  }
  return out;
}

std::string runTimingJson(const RunTiming& timing) {
  char number[64];
  auto num = [&](double v) {
    std::snprintf(number, sizeof number, "%.3f", v);
    return std::string(number);
  };
  std::string out = "{\n  \"channels\": {";
  const char* sep = "";
  for (const auto& [channel, size] : timing.channels) {
    out += sep + std::string("\n    ") + jsonString(channel) + ": {\"frames\": " + std::to_string(size.frames) +
           ", \"mean_bytes\": " + num(size.mean_bytes) + ", \"max_bytes\": " + std::to_string(size.max_bytes) + "}";
    sep = ",";
  }
  out += "\n  },\n  \"stages\": {";
  sep = "";
  for (const StageLatency& s : timing.stages) {
    out += sep + std::string("\n    ") + jsonString(s.stage) + ": {\"frames\": " + std::to_string(s.frames) +
           ", \"mean_ms\": " + num(s.mean_ms) + ", \"p50_ms\": " + num(s.p50_ms) + ", \"p95_ms\": " + num(s.p95_ms) +
           ", \"max_ms\": " + num(s.max_ms) + "}";
    sep = ",";
  }
  out += "\n  },\n  \"modules\": {";
  sep = "";
  for (const auto& [module, c] : timing.modules) {
    out += sep + std::string("\n    ") + jsonString(module) +
           ": {\"frames_processed\": " + std::to_string(c.frames_processed) +
           ", \"frames_dropped\": " + std::to_string(c.frames_dropped) + ", \"errors\": " + std::to_string(c.errors) +
           ", \"last_error\": " + jsonString(c.last_error) + "}";
    sep = ",";
  }
  return out + "\n  }\n}\n";
}

}  // namespace odamot::nodes
