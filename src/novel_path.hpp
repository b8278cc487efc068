#pragma once
// Internal to the library: the novel method's rounding around its change of coordinates
// z = S^-1 (x - x_c) (docs/soundness.md section 5), written once for predict() (src/prediction.cpp)
// and the fixed-size 2-state runs (src/two_state/): the outward padding of z0, the map back to x
// by Lemma 1 with the coordinates' error, and the check that the bounds stayed finite. Not
// installed.

#include <lpvbox/errors.hpp>
#include <lpvbox/interval/box.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/prediction.hpp>

#include "numerical_checks.hpp"
#include "prediction_detail.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <string>

namespace lpvbox::detail {

/// The end of the NumericalError of transform_error() on the novel path with the guaranteed
/// integrator (the coordinates too ill-conditioned for guaranteed bounds): what to try.
inline constexpr const char* ill_conditioned_hint =
    "; use PredictionOptions::integrator euler or another model";

/// Widens z0 = S^-1 x0 (eq. Interval1 of the initial box `x0` of x - x_c, already in `lower`,
/// `upper`) by its rounding: `forward_rows`(i) \f$\|x_0\|_\infty\f$ + underflow(8) per row,
/// outward (CoordinateError::forward_rows). `Rows` and the outputs are any Eigen vectors of the
/// same size (dynamic or fixed: the same operations).
template <typename Rows, typename Lower, typename Upper>
inline void pad_initial_z_box(const Rows& forward_rows, const Box& x0, Lower&& lower,
                              Upper&& upper) {
  const double norm = std::max(x0.lower.cwiseAbs().maxCoeff(), x0.upper.cwiseAbs().maxCoeff());
  for (Eigen::Index i = 0; i < forward_rows.size(); ++i) {
    const double pad = forward_rows(i) * norm + rounding::underflow(8);
    lower(i) = rounding::down(lower(i) - pad);
    upper(i) = rounding::up(upper(i) + pad);
  }
}

/// Every row back from z to x - x_c, x = S z by Lemma 1 (map_rows), into `lower`, `upper`
/// (not the z rows); with `back_rows` (guaranteed) widened outward by `back_rows`(i)
/// \f$\|z_k\|_\infty\f$ + underflow(8), the coordinates' error (CoordinateError::back_rows),
/// the norm taken from the z rows.
template <typename Rows>
inline void map_back(const Eigen::MatrixXd& S, const Rows* back_rows, const TimeSeries& z_lower,
                     const TimeSeries& z_upper, TimeSeries& lower, TimeSeries& upper) {
  map_rows(S, z_lower, z_upper, lower, upper);
  if (back_rows == nullptr) return;
  const Rows& rows = *back_rows;
  for (Eigen::Index k = 0; k < lower.rows(); ++k) {
    const double norm =
        std::max(z_lower.row(k).cwiseAbs().maxCoeff(), z_upper.row(k).cwiseAbs().maxCoeff());
    for (Eigen::Index i = 0; i < rows.size(); ++i) {
      const double pad = rows(i) * norm + rounding::underflow(8);
      lower(k, i) = rounding::down(lower(k, i) - pad);
      upper(k, i) = rounding::up(upper(k, i) + pad);
    }
  }
}

/// add_centre() for x_c = 0: x + 0 (which turns -0 into 0), the bits of add_centre() with a
/// zero centre, without one.
inline void add_zero_centre(TimeSeries& lower, TimeSeries& upper) {
  lower.array() += 0.0;
  upper.array() += 0.0;
}

/// @throws NumericalError (a ScaleError: predict() names the model's extreme entry when one is
/// to blame, issue 24) when a bound of the final rows (in x, the centre added) overflowed to
/// infinity: the predictor of `method` diverges.
inline void require_finite_bounds(const TimeSeries& lower, const TimeSeries& upper, Method method) {
  if (!lower.allFinite() || !upper.allFinite()) {
    throw ScaleError("the bounds overflowed to infinity (the " + std::string(to_string(method)) +
                         " predictor diverges)",
                     method == Method::novel ? "shorten PredictionOptions::horizon"
                                             : "shorten PredictionOptions::horizon or use "
                                               "PredictionOptions::method novel");
  }
}

}  // namespace lpvbox::detail
