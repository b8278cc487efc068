#pragma once
// Internal to the library: the 2-state step of GuaranteedIntegrator on arrays and the 2-state
// remainder of a predictor, which the fixed-size runs (src/two_state/) use. They are not part of
// the public API (GuaranteedIntegrator::step_enclosed() and IntervalPredictor::remainder_bounds()
// are its equivalents on vectors); this is the one way in. Not installed.

#include <lpvbox/integrator/guaranteed_integrator.hpp>
#include <lpvbox/predictor/interval_predictor.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>

namespace lpvbox::detail {

/// The friend of GuaranteedIntegrator and IntervalPredictor that reaches their 2-state members.
/// Every function forwards (inline) to the member: the same machine operations as a call of the
/// member itself.
struct PairStepAccess {
  /// GuaranteedIntegrator::step_enclosed() for a 2-state predictor on arrays of 2 values: the
  /// same values, without the dynamic views and their size checks. The integrator's dimension
  /// must be 2.
  static void step_enclosed_2(GuaranteedIntegrator& integrator, const IntervalPredictor& predictor,
                              double t, double dt, double* lower, double* upper, double* tube_lower,
                              double* tube_upper) {
    integrator.step_enclosed_2(predictor, t, dt, lower, upper, tube_lower, tube_upper);
  }
  /// step_enclosed_2() of a PolytopicPredictor: its remainder runs inside the step (inline, from
  /// src/predictor/pair_remainder.hpp), without a virtual call; the same values.
  static void step_enclosed_2(GuaranteedIntegrator& integrator, const PolytopicPredictor& predictor,
                              double t, double dt, double* lower, double* upper, double* tube_lower,
                              double* tube_upper) {
    integrator.step_enclosed_2(predictor, t, dt, lower, upper, tube_lower, tube_upper);
  }
  /// IntervalPredictor::remainder_bounds() of a 2-state predictor on arrays of 2 values (a
  /// virtual call: the predictor's override, or the default that wraps the arrays).
  static void remainder_bounds_2(const IntervalPredictor& predictor, double t0, double t1,
                                 const double* lower, const double* upper, double* remainder_lower,
                                 double* remainder_upper) {
    predictor.remainder_bounds_2(t0, t1, lower, upper, remainder_lower, remainder_upper);
  }
};

}  // namespace lpvbox::detail
