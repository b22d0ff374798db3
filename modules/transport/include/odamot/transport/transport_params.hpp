#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "odamot/common/config.hpp"

namespace odamot::transport {

// The LCM URL used when neither the config nor $LCM_DEFAULT_URL gives one.
// ttl=0 keeps the traffic on this host; the 8 MiB receive buffer is what lets
// 1.4 MB images through at 10 Hz (ARCHITECTURE §5: 0 of 50 arrived with the
// kernel's default buffer). See docs/operations.md for the sysctl limits.
inline constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608";

// How a node talks to the bus. YAML section `transport` of a process config.
struct TransportParams {
  // LCM URL. Empty: $LCM_DEFAULT_URL if set, else kDefaultLcmUrl.
  std::string url;
  // Prepended to every channel name (letters, digits and '_'), e.g. "run42_";
  // parallel runs with different prefixes (and ports) never see each other.
  std::string channel_prefix;
  // Messages LCM queues per subscription before it drops (LCM's default is
  // 30). 100 is 10 s of frames at 10 Hz, about 140 MB of PNG images at worst.
  int queue_capacity = 100;
  // Seconds between status heartbeats (a heartbeat also goes out on every error).
  double heartbeat_period_s = 1.0;
  // The sequence this node serves. Empty: the first valid message's sequence;
  // messages of any other sequence are counted errors.
  std::string sequence;
  // Install SIGINT/SIGTERM handlers that make the node's loop return.
  bool handle_signals = true;
  // Channels (without the prefix, e.g. [IMAGE, FEATURES, FLOW]) that travel on
  // a bus of their own: the URL's group at its port + dedicatedPortOffset().
  // udpm hands every datagram of a group and port to every process listening
  // there, and LCM reads each one in (a 1.4 MB image is 22 datagrams of
  // 64 kB) before it can tell whether it has a subscriber, so on the shared
  // bus every process pays for every image. On its own bus only its
  // subscribers receive it. Every process of a run needs the same list (the launch
  // profiles pass theirs, `dedicated_channels`); udpm URLs with a port only.
  std::vector<std::string> dedicated_channels;

  static TransportParams fromConfig(const ConfigSection& section);
  // "IMAGE,FEATURES" (a command line's list) as dedicated_channels, checked;
  // `where` names the option in the error.
  static std::vector<std::string> channelList(const std::string& comma_separated, const std::string& where);
  // Throws ConfigError, naming `where`, unless every one of `channels` can
  // have a bus of its own (dedicatedPortOffset).
  static void checkDedicable(const std::vector<std::string>& channels, const std::string& where);

  // The URL a node connects to (see `url`).
  std::string resolvedUrl() const;
  // The URL channel `base` travels on: resolvedUrl(), or for a dedicated
  // channel the same group and options at its own port. Throws ConfigError
  // when a dedicated channel's URL is not udpm://GROUP:PORT.
  std::string channelUrl(std::string_view base) const;
};

// `url` (udpm://GROUP:PORT[?options]) with its port moved by `port_offset`.
// Throws ConfigError for another URL or a port beyond 65535.
std::string udpmUrlWithPortOffset(const std::string& url, int port_offset);

}  // namespace odamot::transport
