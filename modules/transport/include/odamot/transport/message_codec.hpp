#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace odamot::transport {

// A message that cannot be used: undecodable, or decoded but invalid. The
// text says what was wrong; the node adds the channel and counts it.
class MessageError : public std::runtime_error {
 public:
  explicit MessageError(const std::string& what) : std::runtime_error(what) {}
};

namespace detail {
// The big-endian fingerprint at the start of an LCM payload (size >= 8).
int64_t readFingerprint(const void* data);
// Throws MessageError describing why `data` is not a `type_name` whose
// fingerprint is `expected` (payload shorter than a fingerprint, or another
// fingerprint). Returns normally when the fingerprint matches.
void checkFingerprint(const void* data, std::size_t size, const char* type_name, int64_t expected);
// Throws MessageError if an array count in the payload announces more
// elements than the bytes left can hold (checked before the generated decoder
// allocates for it). `data` has a matching fingerprint.
void checkArrayCounts(const char* type_name, const void* data, std::size_t size);
}  // namespace detail

// Decodes an LCM payload into Msg. Unlike LCM's typed handler, every failure
// is an exception saying what was wrong: too short for a fingerprint, a
// fingerprint of another type, a payload cut short, or bytes left over.
template <class Msg>
Msg decodeMessage(const void* data, std::size_t size) {
  detail::checkFingerprint(data, size, Msg::getTypeName(), Msg::getHash());
  detail::checkArrayCounts(Msg::getTypeName(), data, size);
  Msg msg;
  int used = -1;
  try {
    used = msg.decode(data, 0, static_cast<int>(size));
  } catch (const std::exception& e) {
    // A count or string length that is negative or absurd makes the
    // generated code's resize() throw.
    throw MessageError(std::string("corrupt ") + Msg::getTypeName() + " payload of " + std::to_string(size) +
                       " bytes: " + e.what());
  }
  if (used < 0) {
    throw MessageError(std::string("truncated or corrupt ") + Msg::getTypeName() + " payload: " + std::to_string(size) +
                       " bytes do not hold the fields their counts announce");
  }
  if (static_cast<std::size_t>(used) != size) {
    throw MessageError(std::string(Msg::getTypeName()) + " payload has " + std::to_string(size - used) +
                       " bytes after the message's end (" + std::to_string(used) + " of " + std::to_string(size) +
                       " used)");
  }
  return msg;
}

// The LCM payload of `msg` (fingerprint + fields).
template <class Msg>
std::vector<uint8_t> encodeMessage(const Msg& msg) {
  std::vector<uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  if (msg.encode(bytes.data(), 0, static_cast<int>(bytes.size())) < 0) {
    throw MessageError(std::string("cannot encode ") + Msg::getTypeName());
  }
  return bytes;
}

}  // namespace odamot::transport
