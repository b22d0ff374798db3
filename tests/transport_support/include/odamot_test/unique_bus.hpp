#pragma once

#include <unistd.h>

#include <string>

namespace odamot::testing {

// A multicast port and channel prefix of this test process alone, so that
// parallel test runs (other tests, other build trees) never cross-talk. The
// port and its dedicated buses (+ 1 to + 7) stay below 32768, where the
// kernel gives out no ephemeral port (net.ipv4.ip_local_port_range): a UDP
// socket's ephemeral port on one of them makes LCM's bind fail.
inline int uniqueTestPort() { return 20000 + static_cast<int>(::getpid() % 12000); }
inline std::string uniqueChannelPrefix() { return "t" + std::to_string(::getpid()) + "_"; }
inline std::string uniqueTestUrl() {
  return "udpm://239.255.76.67:" + std::to_string(uniqueTestPort()) + "?ttl=0&recv_buf_size=8388608";
}

}  // namespace odamot::testing
