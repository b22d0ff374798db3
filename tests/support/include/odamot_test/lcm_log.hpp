#pragma once

// LCM logs written by tests, as lcm-logger writes them.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

namespace odamot::testing {

// One event: a channel and its payload.
struct LogEntry {
  std::string channel;
  std::vector<uint8_t> payload;
};

// The LCM payload of `msg`.
template <class Msg>
std::vector<uint8_t> payloadOf(const Msg& msg) {
  std::vector<uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

template <class Msg>
LogEntry logEntry(std::string channel, const Msg& msg) {
  return {std::move(channel), payloadOf(msg)};
}

// Writes the events in order, numbered from 0, with timestamps that run
// backwards (a reader must key by header, never by log time).
inline void writeLcmLog(const std::string& path, const std::vector<LogEntry>& entries) {
  lcm::LogFile log(path, "w");
  ASSERT_TRUE(log.good()) << path;
  int64_t n = 0;
  for (const LogEntry& e : entries) {
    lcm::LogEvent event;
    event.eventnum = n;
    event.timestamp = 1'000'000'000 - 1000 * n++;
    event.channel = e.channel;
    event.datalen = static_cast<int32_t>(e.payload.size());
    event.data = const_cast<uint8_t*>(e.payload.data());
    ASSERT_EQ(log.writeEvent(&event), 0) << path;
  }
}

}  // namespace odamot::testing
