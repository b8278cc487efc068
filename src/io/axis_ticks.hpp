#pragma once
// Where the axes of the pictures put their ticks (the prediction plots of svg_plot.cpp and the
// highway's scene): at the multiples of a 1-2-5 step inside the range. One rule for both, so
// that they read alike.

#include <cmath>
#include <vector>

namespace lpvbox::detail {

/// 1, 2 or 5 times a power of ten, the smallest at least `step` (> 0): ticks at least as far
/// apart as asked, so that their labels do not crowd.
inline double nice_step_at_least(double step) {
  const double power = std::pow(10.0, std::floor(std::log10(step)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * power >= step * (1.0 - 1e-9)) return m * power;
  }
  return 10.0 * power;
}

/// The 1-2-5 step just below `step` (itself a 1-2-5 step), for a range too short for the first
/// choice to put enough ticks in.
inline double next_smaller_nice_step(double step) {
  const double e = std::floor(std::log10(step) + 1e-9);
  const double base = std::pow(10.0, e);
  const double f = std::round(step / base);
  if (f >= 5.0) return 2.0 * base;
  if (f >= 2.0) return base;
  return 0.5 * base;
}

/// The multiples k step in [lo, hi] (up to a relative 1e-9 of the step at both ends, so that
/// an end that is a multiple up to rounding gets its tick), computed as k * step rather than
/// by repeated addition so that no error accumulates. Empty when there would be 200 or more,
/// or the range is not finite.
inline std::vector<double> ticks_at_multiples(double lo, double hi, double step) {
  std::vector<double> out;
  const double kmin = std::ceil(lo / step - 1e-9);
  const double kmax = std::floor(hi / step + 1e-9);
  if (!(kmax - kmin < 200.0)) return out;  // also rejects NaN
  for (double k = kmin; k <= kmax; k += 1.0) out.push_back(k == 0.0 ? 0.0 : k * step);
  return out;
}

}  // namespace lpvbox::detail
