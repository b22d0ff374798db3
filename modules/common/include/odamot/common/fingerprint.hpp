#pragma once

#include <cstddef>
#include <cstdint>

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

}  // namespace odamot
