#include "odamot/transport/message_codec.hpp"

#include "odamot/common/fingerprint.hpp"

namespace odamot::transport::detail {

int64_t readFingerprint(const void* data) {
  const auto* b = static_cast<const uint8_t*>(data);
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) {
    v = (v << 8) | b[i];
  }
  return static_cast<int64_t>(v);
}

void checkFingerprint(const void* data, std::size_t size, const char* type_name, int64_t expected) {
  if (size < 8) {
    throw MessageError("payload of " + std::to_string(size) + " bytes is too short for an " + std::string(type_name) +
                       " (an LCM message starts with an 8-byte fingerprint)");
  }
  const int64_t got = readFingerprint(data);
  if (got != expected) {
    throw MessageError("fingerprint " + hashText(static_cast<uint64_t>(got)) + " is not " + type_name + "'s " +
                       hashText(static_cast<uint64_t>(expected)) +
                       " (another message type on this channel, or garbage)");
  }
}

}  // namespace odamot::transport::detail
