#pragma once
/// @file
/// Bounds on floating-point rounding errors, for the computations that must be guaranteed
/// (GuaranteedIntegrator and what it calls). docs/soundness.md gives the argument.

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace lpvbox::rounding {

/// The unit roundoff \f$u = 2^{-53}\f$ of IEEE double precision, round to nearest.
inline constexpr double unit = 0x1p-53;

/// An upper bound of Higham's \f$\gamma_m = m u / (1 - m u)\f$, doubled so that the rounding of
/// the bound itself (and of the one addition or multiplication that applies it) is covered:
/// a computed sum of m products satisfies
/// \f$|\mathrm{fl}(\sum a_i b_i) - \sum a_i b_i| \le \gamma_m \sum |a_i b_i|\f$, in any order,
/// with or without fused multiply-add.
constexpr double gamma(int m) { return 2.0 * m * unit / (1.0 - m * unit); }

/// An absolute bound on the error a sum of m products may add through underflow (each product at
/// most half the smallest subnormal). It is deliberately far larger than that, 2^-960 m: a normal
/// number, so that the bounds never carry subnormals (which cost a microcode assist per
/// operation) and their products with factors down to 1e-15 stay normal too.
constexpr double underflow(int m) { return m * 0x1p-960; }

/// \f$x\f$ rounded towards \f$-\infty\f$ by one unit in the last place: a lower bound of any real
/// number whose round-to-nearest image is x. The same as std::nextafter(x, -inf) (NaN and -inf
/// unchanged, +-0 to -denorm_min), by stepping the bits: nextafter is a library call, and it was
/// 8-21 % of the highway predictor's instructions. IEEE order is sign-magnitude: the bits step
/// by -1 for x > 0 (and +inf), by +1 for x < 0 (and -0); the sign picks the step without a branch.
inline double down(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  if (!(x > -std::numeric_limits<double>::infinity()) || bits == 0) [[unlikely]] {
    return bits == 0 ? -std::numeric_limits<double>::denorm_min() : x;  // +0; NaN or -inf
  }
  return std::bit_cast<double>(bits - 1 + ((bits >> 63) << 1));
}
/// The mirror of down(): std::nextafter(x, +inf) (NaN and +inf unchanged, +-0 to denorm_min).
inline double up(double x) {
  constexpr std::uint64_t minus_zero = std::uint64_t{1} << 63;
  const auto bits = std::bit_cast<std::uint64_t>(x);
  if (!(x < std::numeric_limits<double>::infinity()) || bits == minus_zero) [[unlikely]] {
    return bits == minus_zero ? std::numeric_limits<double>::denorm_min() : x;  // -0; NaN or +inf
  }
  return std::bit_cast<double>(bits + 1 - ((bits >> 63) << 1));
}

}  // namespace lpvbox::rounding
