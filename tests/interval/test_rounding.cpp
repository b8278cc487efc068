// rounding::down / up against the C library's std::nextafter, their definition.
#include <gtest/gtest.h>
#include <lpvbox/interval/rounding.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace lpvbox {
namespace {

using limits = std::numeric_limits<double>;

/// Same value and same sign bit (so that -0 and +0 differ), NaN equal to NaN.
void expect_same(double a, double b, double x) {
  if (std::isnan(b)) {
    EXPECT_TRUE(std::isnan(a)) << x;
  } else {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b)) << x;
  }
}

void expect_nextafter(double x) {
  expect_same(rounding::down(x), std::nextafter(x, -limits::infinity()), x);
  expect_same(rounding::up(x), std::nextafter(x, limits::infinity()), x);
}

TEST(Rounding, SpecialValuesAsNextafter) {
  for (const double x : {0.0, -0.0, limits::denorm_min(), -limits::denorm_min(), limits::min(),
                         -limits::min(), limits::max(), -limits::max(), limits::infinity(),
                         -limits::infinity(), limits::quiet_NaN(), 1.0, -1.0, 0.5, -2.0,
                         limits::epsilon()}) {
    expect_nextafter(x);
  }
  // Hand values: the neighbours of 1 are 1 - 2^-53 and 1 + 2^-52.
  EXPECT_EQ(rounding::down(1.0), 1.0 - 0x1p-53);
  EXPECT_EQ(rounding::up(1.0), 1.0 + 0x1p-52);
  EXPECT_EQ(rounding::up(limits::max()), limits::infinity());
  EXPECT_EQ(rounding::down(0.0), -limits::denorm_min());
}

TEST(Rounding, RandomBitPatternsAsNextafter) {
  std::mt19937_64 rng(20261213);
  for (int i = 0; i < 100000; ++i) expect_nextafter(std::bit_cast<double>(rng()));
  std::uniform_real_distribution<double> moderate(-1e3, 1e3);
  for (int i = 0; i < 10000; ++i) expect_nextafter(moderate(rng));
}

}  // namespace
}  // namespace lpvbox
