#include "odamot/common/random.hpp"

#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>

namespace odamot {
namespace {

// The draws are the same on every platform because every floating-point
// operation below is one IEEE 754 double operation (+, -, *, /, sqrt),
// correctly rounded to nearest (IEEE 754 requires it of sqrt too): no other
// library function, no x87 extended precision, no fused multiply-add (this
// file is compiled with -ffp-contract=off, modules/common/CMakeLists.txt).
static_assert(std::numeric_limits<double>::is_iec559, "Rng needs IEEE 754 doubles");
static_assert(FLT_EVAL_METHOD == 0, "Rng needs double expressions evaluated in double precision");

uint64_t splitMix64(uint64_t& x) {
  uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

// The natural logarithm of a positive normal double, from +, -, * and / only
// (a C library's log may differ in the last bit between implementations).
// x = m 2^e with m in [sqrt(1/2), sqrt(2)], taken from the bits (exact);
// log m = 2 atanh(z) = 2 (z + z^3/3 + z^5/5 + ...) with z = (m - 1)/(m + 1),
// |z| <= 0.1716, summed to z^23 (the rest is below 1e-19 of the sum); e log 2
// in two parts, the first with 37 significant bits so that e times it is exact.
// Relative error about 2e-16: random_test.cpp checks it against std::log, and
// scripts/rng_reference.py the draws against 50-digit arithmetic.
double logWithoutLibm(double x) {
  uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  int e = static_cast<int>((bits >> 52) & 0x7FF) - 1023;
  bits = (bits & 0x000FFFFFFFFFFFFFULL) | 0x3FF0000000000000ULL;  // m in [1, 2)
  double m;
  std::memcpy(&m, &bits, sizeof m);
  if (m > 0x1.6a09e667f3bcdp+0) {  // sqrt(2), rounded
    m *= 0.5;
    ++e;
  }
  const double f = m - 1.0;  // exact (Sterbenz)
  const double z = f / (2.0 + f);
  const double w = z * z;
  // sum over k = 1 .. 11 of w^(k-1) / (2k + 1), by Horner; each constant is a
  // correctly rounded quotient, the same on every compiler.
  double p = 1.0 / 23;
  p = p * w + 1.0 / 21;
  p = p * w + 1.0 / 19;
  p = p * w + 1.0 / 17;
  p = p * w + 1.0 / 15;
  p = p * w + 1.0 / 13;
  p = p * w + 1.0 / 11;
  p = p * w + 1.0 / 9;
  p = p * w + 1.0 / 7;
  p = p * w + 1.0 / 5;
  p = p * w + 1.0 / 3;
  const double log_m = 2.0 * z + 2.0 * z * (w * p);
  constexpr double kLog2High = 0x1.62e42fefa0000p-1;  // log 2 = kLog2High + kLog2Low
  constexpr double kLog2Low = 0x1.cf79abc9e3b3ap-40;
  const double de = static_cast<double>(e);
  return de * kLog2High + (log_m + de * kLog2Low);
}

}  // namespace

Rng::Rng(uint64_t seed) {
  for (auto& s : s_) s = splitMix64(seed);
}

Rng Rng::forStream(uint64_t seed, uint64_t a, uint64_t b) {
  uint64_t x = seed;
  const uint64_t h1 = splitMix64(x) ^ a;
  x = h1;
  const uint64_t h2 = splitMix64(x) ^ b;
  x = h2;
  return Rng(splitMix64(x));
}

uint64_t Rng::next() {
  const uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

uint64_t Rng::below(uint64_t n) {
  // Rejection sampling keeps the draw unbiased.
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t x;
  do {
    x = next();
  } while (x >= limit);
  return x % n;
}

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Marsaglia's polar method: (u, v) uniform in the unit disc, then both
  // u * sqrt(-2 log(s) / s) and v * sqrt(-2 log(s) / s), s = u^2 + v^2, are
  // independent standard normals. It needs a logarithm only (Box-Muller also
  // needs sin and cos). s >= 2^-104 here (u and v are multiples of 2^-52), so
  // s is a normal double.
  double u, v, s;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double scale = std::sqrt(-2.0 * logWithoutLibm(s) / s);
  spare_ = v * scale;
  has_spare_ = true;
  return u * scale;
}

}  // namespace odamot
