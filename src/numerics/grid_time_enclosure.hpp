#pragma once
// The real times a computed grid time stands for: t = k dt is rounded (and so are sums of
// steps), so the guaranteed computations widen it by 64 units in the last place of |t|, far
// beyond the few roundings that produced it. Shared by the guaranteed integrator and the
// rotating method, which must agree on the same enclosure of a grid time.

#include <lpvbox/interval/rounding.hpp>

#include <cmath>

namespace lpvbox::detail {

/// A lower bound of the real time that the computed time t stands for.
inline double time_below(double t) { return t - 64.0 * rounding::unit * std::abs(t); }
/// An upper bound of the real time that the computed time t stands for.
inline double time_above(double t) { return t + 64.0 * rounding::unit * std::abs(t); }

}  // namespace lpvbox::detail
