#pragma once

#include <unistd.h>

#include <string>

namespace odamot::testing {

// A multicast port and channel prefix of this test process alone, so that
// parallel test runs (other tests, other build trees) never cross-talk.
inline int uniqueTestPort() { return 20000 + static_cast<int>(::getpid() % 30000); }
inline std::string uniqueChannelPrefix() { return "t" + std::to_string(::getpid()) + "_"; }
inline std::string uniqueTestUrl() {
  return "udpm://239.255.76.67:" + std::to_string(uniqueTestPort()) + "?ttl=0&recv_buf_size=8388608";
}

}  // namespace odamot::testing
