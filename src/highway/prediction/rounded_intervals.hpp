#pragma once
// Internal to the highway predictor: outward-rounded interval helpers on Bounds (inline: the
// models call them thousands of times per prediction). Not installed.

#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/interval/rounding.hpp>

#include <Eigen/Core>

#include <algorithm>

namespace lpvbox::highway::detail {

/// [a + b] rounded outward.
inline Bounds add(const Bounds& a, const Bounds& b) {
  return {rounding::down(a[0] + b[0]), rounding::up(a[1] + b[1])};
}
/// [a] + c rounded outward.
inline Bounds add(const Bounds& a, double c) {
  return {rounding::down(a[0] + c), rounding::up(a[1] + c)};
}
/// The interval product [a][b] rounded outward.
inline Bounds multiply(const Bounds& a, const Bounds& b) {
  const double p[4] = {a[0] * b[0], a[0] * b[1], a[1] * b[0], a[1] * b[1]};
  return {rounding::down(*std::min_element(p, p + 4)), rounding::up(*std::max_element(p, p + 4))};
}
/// multiply(a, b) for a >= 0 (a[0] >= 0), by the signs: the smallest of the four rounded
/// products is a_hi b_lo when b_lo < 0, else a_lo b_lo (rounding is monotone), and the largest
/// mirrors it; the same bits wherever the products are numbers. Falls back to multiply().
inline Bounds multiply_nonnegative(const Bounds& a, const Bounds& b) {
  if (!(a[0] >= 0.0)) return multiply(a, b);
  return {rounding::down(b[0] < 0.0 ? a[1] * b[0] : a[0] * b[0]),
          rounding::up(b[1] > 0.0 ? a[1] * b[1] : a[0] * b[1])};
}
/// The interval product [a, a][b] rounded outward: multiply({a, a}, b) with the same bits (its
/// four products are a b_lo and a b_hi, each twice: the first smallest and the first largest of
/// the four are std::min and std::max of the two).
inline Bounds multiply(double a, const Bounds& b) {
  const double lo = a * b[0], hi = a * b[1];
  return {rounding::down(std::min(lo, hi)), rounding::up(std::max(lo, hi))};
}
/// The hull of two intervals.
inline Bounds hull(const Bounds& a, const Bounds& b) {
  return {a[0] < b[0] ? a[0] : b[0], a[1] > b[1] ? a[1] : b[1]};
}
/// \f$[k\,dt]\f$: the real time of grid point k, enclosed.
inline Bounds grid_time(Eigen::Index k, double dt) {
  const double t = static_cast<double>(k) * dt;
  if (k == 0) return {0.0, 0.0};
  return {rounding::down(t), rounding::up(t)};
}

}  // namespace lpvbox::highway::detail
