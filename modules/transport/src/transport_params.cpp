#include "odamot/transport/transport_params.hpp"

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "odamot/transport/channels.hpp"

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

void TransportParams::checkDedicable(const std::vector<std::string>& channels, const std::string& where) {
  for (const std::string& c : channels) {
    try {
      dedicatedPortOffset(c);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(where + ": " + e.what());
    }
  }
}

TransportParams TransportParams::fromConfig(const ConfigSection& section) {
  TransportParams p;
  section.read("url", p.url);
  section.read("channel_prefix", p.channel_prefix);
  section.read("queue_capacity", p.queue_capacity, Range<int>{1, 100000});
  section.read("heartbeat_period_s", p.heartbeat_period_s, Range<double>{0.01, 3600.0});
  section.read("sequence", p.sequence);
  section.read("handle_signals", p.handle_signals);
  section.read("dedicated_channels", p.dedicated_channels);
  section.finish();
  checkDedicable(p.dedicated_channels, section.where("dedicated_channels"));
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

std::vector<std::string> TransportParams::channelList(const std::string& comma_separated, const std::string& where) {
  std::vector<std::string> channels;
  std::stringstream list(comma_separated);
  for (std::string c; std::getline(list, c, ',');) {
    if (!c.empty()) channels.push_back(c);
  }
  checkDedicable(channels, where);
  return channels;
}

std::string TransportParams::channelUrl(std::string_view base) const {
  const std::string main = resolvedUrl();
  if (std::find(dedicated_channels.begin(), dedicated_channels.end(), base) == dedicated_channels.end()) return main;
  return udpmUrlWithPortOffset(main, dedicatedPortOffset(base));
}

std::string udpmUrlWithPortOffset(const std::string& url, int port_offset) {
  const std::string scheme = "udpm://";
  const std::size_t colon = url.find(':', scheme.size());
  const std::size_t end = url.find('?');
  const std::string port_text =
      colon == std::string::npos ? "" : url.substr(colon + 1, end == std::string::npos ? end : end - colon - 1);
  const bool digits = !port_text.empty() && port_text.size() <= 5 &&
                      std::all_of(port_text.begin(), port_text.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (url.compare(0, scheme.size(), scheme) != 0 || !digits) {
    throw ConfigError(
        "transport.dedicated_channels: needs a udpm://GROUP:PORT URL to derive the channels' ports from, "
        "got '" +
        url + "'");
  }
  const int port = std::stoi(port_text) + port_offset;
  if (port > 65535) {
    throw ConfigError("transport.dedicated_channels: port " + port_text + " + " + std::to_string(port_offset) +
                      " is beyond 65535 (URL '" + url + "')");
  }
  return url.substr(0, colon + 1) + std::to_string(port) + (end == std::string::npos ? "" : url.substr(end));
}

}  // namespace odamot::transport
