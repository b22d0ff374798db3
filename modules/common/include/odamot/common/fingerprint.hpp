#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace odamot {

// FNV-1a over raw bytes: a stable fingerprint of parameters, e.g. so that a
// feature map is only pooled by an extractor configured like the one that
// computed it.
class Fingerprint {
 public:
  void add(const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) {
      hash_ ^= p[i];
      hash_ *= 1099511628211ull;
    }
  }
  template <class T>
  void add(const T& value) {
    add(&value, sizeof(value));
  }
  uint64_t value() const { return hash_; }

 private:
  uint64_t hash_ = 1469598103934665603ull;
};

// A hash (a Fingerprint, an LCM type fingerprint) as every message and error
// prints it: 0x and 16 lower-case hex digits, e.g. 0x00000000000000ff.
inline std::string hashText(uint64_t hash) {
  char text[19];
  std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace odamot
