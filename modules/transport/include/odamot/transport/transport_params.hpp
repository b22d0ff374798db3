#pragma once

#include <string>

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

  static TransportParams fromConfig(const ConfigSection& section);

  // The URL a node connects to (see `url`).
  std::string resolvedUrl() const;
};

}  // namespace odamot::transport
