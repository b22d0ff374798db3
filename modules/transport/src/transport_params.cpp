#include "odamot/transport/transport_params.hpp"

#include <cstdlib>

namespace odamot::transport {
namespace {

bool isChannelPrefix(const std::string& s) {
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) {
      return false;
    }
  }
  return true;
}

}  // namespace

TransportParams TransportParams::fromConfig(const ConfigSection& section) {
  TransportParams p;
  section.read("url", p.url);
  section.read("channel_prefix", p.channel_prefix);
  section.read("queue_capacity", p.queue_capacity, Range<int>{1, 100000});
  section.read("heartbeat_period_s", p.heartbeat_period_s, Range<double>{0.01, 3600.0});
  section.read("sequence", p.sequence);
  section.read("handle_signals", p.handle_signals);
  section.finish();
  // LCM subscribes by regular expression: a prefix with '.' or '*' would match
  // other runs' channels.
  if (!isChannelPrefix(p.channel_prefix)) {
    throw ConfigError(section.where("channel_prefix") + ": expected letters, digits and '_' only, got '" +
                      p.channel_prefix + "'");
  }
  return p;
}

std::string TransportParams::resolvedUrl() const {
  if (!url.empty()) {
    return url;
  }
  const char* env = std::getenv("LCM_DEFAULT_URL");
  if (env != nullptr && env[0] != '\0') {
    return env;
  }
  return kDefaultLcmUrl;
}

}  // namespace odamot::transport
