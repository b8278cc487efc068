#pragma once
/// @file
/// The vertex term and remainder of a 2-state PolytopicPredictor on arrays, inline: the
/// predictor's remainder_bounds_2() and GuaranteedIntegrator's 2-state step both run them (the
/// highway models' steps, most of a prediction's time). Internal.

#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace lpvbox {

[[gnu::always_inline]] inline void PolytopicPredictor::vertex_term_2(const double* lower,
                                                                     const double* upper,
                                                                     double* w_lower,
                                                                     double* w_upper) const {
  // The same sums in the same order as vertex_term's general loop, a vertex's two rows at once
  // (Array2d: one SSE2 lane per row, each lane the scalar operations), in registers (the highway
  // models are 2-state: most of their steps come here).
  using Pair = Eigen::Array2d;
  using Rows = Eigen::Map<const Pair>;
  const bool lemma1 = aggregation_ == Aggregation::max_lemma1;
  const Eigen::Index rows = vertex_count_ * 2;
  const double* __restrict p0 = stacked_plus_.data();
  const double* __restrict m0 = stacked_minus_.data();
  const double* __restrict p1 = p0 + rows;
  const double* __restrict m1 = m0 + rows;
  const double a0 = lemma1 ? lower[0] : -std::max(-lower[0], 0.0);
  const double b0 = lemma1 ? upper[0] : std::max(upper[0], 0.0);
  const double a1 = lemma1 ? lower[1] : -std::max(-lower[1], 0.0);
  const double b1 = lemma1 ? upper[1] : std::max(upper[1], 0.0);
  Pair lo = Pair::Zero(), hi = Pair::Zero();
  for (Eigen::Index v = 0; v < vertex_count_; ++v) {
    const Eigen::Index r = 2 * v;
    const Rows plus0(p0 + r), minus0(m0 + r), plus1(p1 + r), minus1(m1 + r);
    Pair s = Pair::Zero(), u = Pair::Zero();
    s += a0 * plus0 - b0 * minus0;
    u += b0 * plus0 - a0 * minus0;
    s += a1 * plus1 - b1 * minus1;
    u += b1 * plus1 - a1 * minus1;
    if (v == 0) {
      lo = s;
      hi = u;
    } else {
      lo = lo.min(s);  // std::min(lo, s) per lane
      hi = hi.max(u);
    }
  }
  w_lower[0] = lo(0);
  w_lower[1] = lo(1);
  w_upper[0] = hi(0);
  w_upper[1] = hi(1);
}

[[gnu::always_inline]] inline void PolytopicPredictor::remainder_pair(
    double t0, double t1, const double* lower, const double* upper, double* remainder_lower,
    double* remainder_upper) const {
  // remainder_bounds()'s operations for n = 2, in its order, on the arrays.
  input_term_.enclose_into(t0, t1, remainder_lower, remainder_upper);
  double w_lower[2], w_upper[2];
  vertex_term_2(lower, upper, w_lower, w_upper);
  const double x_norm = std::max(std::max(std::abs(lower[0]), std::abs(lower[1])),
                                 std::max(std::abs(upper[0]), std::abs(upper[1])));
  constexpr double g = rounding::gamma(2 * 2 + 2), eta = rounding::underflow(2 * 2 + 2);
  const double* row_sums = vertex_row_sums_.data();
  for (int i = 0; i < 2; ++i) {
    const double lo = remainder_lower[i] + w_lower[i];
    const double hi = remainder_upper[i] + w_upper[i];
    double pad =
        g * (row_sums[i] * x_norm + std::abs(remainder_lower[i]) + std::abs(remainder_upper[i])) +
        eta;
    if (has_model_error_) pad += model_error_rows_(i) * x_norm + model_error_input_(i);
    remainder_lower[i] = lo - pad;
    remainder_upper[i] = hi + pad;
  }
}

}  // namespace lpvbox
