// Tests of src/highway/prediction/rounded_intervals.hpp: the sign-selected product of an
// interval with a non-negative one gives the bits of the four-product rule, and both enclose
// products worked out by hand.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "highway/prediction/rounded_intervals.hpp"

#include <bit>
#include <cstdint>

namespace lpvbox::highway::detail {
namespace {

TEST(RoundedIntervals, TheNonnegativeProductEnclosesHandProducts) {
  // [2, 3] [-1, 4] = [-3, 12]; [0, 3] [-2, -1] = [-6, 0]; [1, 2] [0.5, 0.75] = [0.5, 1.5]:
  // each end one ulp outside the exact (representable) product.
  const Bounds a = multiply_nonnegative({2.0, 3.0}, {-1.0, 4.0});
  EXPECT_EQ(a[0], rounding::down(-3.0));
  EXPECT_EQ(a[1], rounding::up(12.0));
  const Bounds b = multiply_nonnegative({0.0, 3.0}, {-2.0, -1.0});
  EXPECT_EQ(b[0], rounding::down(-6.0));
  EXPECT_EQ(b[1], rounding::up(0.0));
  const Bounds c = multiply_nonnegative({1.0, 2.0}, {0.5, 0.75});
  EXPECT_EQ(c[0], rounding::down(0.5));
  EXPECT_EQ(c[1], rounding::up(1.5));
  // A factor that reaches below 0 takes the general rule: [-1, 2] [3, 4] = [-4, 8].
  const Bounds d = multiply_nonnegative({-1.0, 2.0}, {3.0, 4.0});
  EXPECT_EQ(d[0], rounding::down(-4.0));
  EXPECT_EQ(d[1], rounding::up(8.0));
}

RC_GTEST_PROP(RoundedIntervals, TheNonnegativeProductHasTheBitsOfTheFourProductRule, ()) {
  const auto interval = [](double lo, double hi) { return lo <= hi ? Bounds{lo, hi} : Bounds{hi, lo}; };
  const Bounds a = interval(std::abs(*rc::gen::arbitrary<double>()) * 1e-3,
                            std::abs(*rc::gen::arbitrary<double>()) * 1e-3);
  const Bounds b = interval(*rc::gen::arbitrary<double>(), *rc::gen::arbitrary<double>());
  RC_PRE(std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(b[0]) &&
         std::isfinite(b[1]));
  const Bounds fast = multiply_nonnegative(a, b), general = multiply(a, b);
  RC_ASSERT(std::bit_cast<std::uint64_t>(fast[0]) == std::bit_cast<std::uint64_t>(general[0]));
  RC_ASSERT(std::bit_cast<std::uint64_t>(fast[1]) == std::bit_cast<std::uint64_t>(general[1]));
}

}  // namespace
}  // namespace lpvbox::highway::detail
