#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "odamot/common/random.hpp"

namespace odamot {
namespace {

TEST(Rng, SameSeedSameStream) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
  EXPECT_EQ(Rng::forStream(1, 2, 3).next(), Rng::forStream(1, 2, 3).next());
  EXPECT_NE(Rng::forStream(1, 2, 3).next(), Rng::forStream(1, 3, 2).next());
}

// Reference draws, computed once by this code and checked independently by
// scripts/rng_reference.py (ctest rng_reference): integers and uniforms
// exactly, normals against 50-digit arithmetic. They must stay bit-identical
// on every platform and compiler: results depend on them.
// rng_reference: begin
constexpr uint64_t kNext42[] = {1546998764402558742ULL, 6990951692964543102ULL, 12544586762248559009ULL,
                                17057574109182124193ULL};
constexpr double kUniform42[] = {0x1.fbcdb8ffc5d8bp-1, 0x1.8a1b4a6202f2ap-1};
constexpr double kNormal123[] = {0x1.4f95ecc6d8825p-1,  0x1.46a3d5dc4382p-1,   -0x1.ee5f9b8034f35p-1,
                                 -0x1.816a03b2c968ep-2, -0x1.d2cb590af5f57p-2, 0x1.1794a049897afp-1,
                                 -0x1.785b4b646a604p-1, -0x1.3233b13505078p+0};
// The stream of a particle filter's transition: seed 7, target 123, frame 50.
constexpr double kNormalParticles[] = {-0x1.b0c07e3a295aap-4, -0x1.411754f76fd9ep-4, -0x1.1c0912342ebb2p-1,
                                       -0x1.6ce1956d88ef6p-1, -0x1.ea7180a3ce39bp-2, -0x1.2be1a85b1a9fp-2,
                                       -0x1.8fdc997a00277p-3, -0x1.a543e28dccc5ap-1};
// rng_reference: end

TEST(Rng, ReferenceDrawsArePinned) {
  Rng r(42);
  for (uint64_t x : kNext42) EXPECT_EQ(r.next(), x);
  for (double x : kUniform42) EXPECT_EQ(r.uniform(), x);
  Rng a = Rng::forStream(1, 2, 3);
  for (double x : kNormal123) EXPECT_EQ(a.normal(), x);
  Rng b = Rng::forStream(7, 123, 4 * 50 + 1);
  for (double x : kNormalParticles) EXPECT_EQ(b.normal(), x);
}

TEST(Rng, NormalIsThePolarMethodToTheLastBits) {
  // The same uniforms through the polar method with the C library's log: the
  // fixed-polynomial logarithm agrees with it to a few units in the last place.
  Rng r(9), uniforms(9);
  double worst = 0;
  for (int i = 0; i < 100000; ++i) {
    double u, v, s;
    do {
      u = 2.0 * uniforms.uniform() - 1.0;
      v = 2.0 * uniforms.uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double scale = std::sqrt(-2.0 * std::log(s) / s);
    for (double expected : {u * scale, v * scale}) {
      const double x = r.normal();
      worst = std::max(worst, std::abs(x - expected) / std::abs(expected));
    }
  }
  EXPECT_LT(worst, 1e-15);
}

TEST(Rng, NormalHasUnitMoments) {
  Rng r(1);
  const int n = 200000;
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    s += x;
    s2 += x * x;
  }
  EXPECT_NEAR(s / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.02);
}

TEST(Rng, UniformAndBelowStayInRange) {
  Rng r(5);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ++counts[r.below(7)];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
}

}  // namespace
}  // namespace odamot
