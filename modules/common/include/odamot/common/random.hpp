#pragma once

#include <cstdint>

namespace odamot {

// A small deterministic generator (SplitMix64 seeding, xoshiro256** stream)
// whose draws are identical on every platform and standard library, unlike
// std::normal_distribution: integer arithmetic, and for normal() IEEE 754
// double operations only (+, -, *, /, sqrt; its logarithm is a fixed
// polynomial, no C library call). Reference draws are pinned in
// modules/common/tests/random_test.cpp. Streams are derived from (seed,
// key...) so each target and frame has its own, independent of processing
// order.
class Rng {
 public:
  explicit Rng(uint64_t seed);
  // A stream for (seed, a, b): e.g. (config seed, target id, frame).
  static Rng forStream(uint64_t seed, uint64_t a, uint64_t b = 0);

  uint64_t next();
  // Uniform in [0, 1).
  double uniform();
  // Uniform integer in [0, n); n > 0.
  uint64_t below(uint64_t n);
  // Standard normal (Marsaglia's polar method, both halves used).
  double normal();

 private:
  uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0;
};

}  // namespace odamot
