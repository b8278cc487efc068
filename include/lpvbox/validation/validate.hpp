#pragma once
/// @file
/// Monte-Carlo validation of a prediction against exact trajectories of the true system
/// (`lpvbox validate`, spec/cli.md).

#include <lpvbox/model/lpv_system.hpp>
#include <lpvbox/prediction.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace lpvbox::validation {

/// How many trajectories, which, and how strictly they are checked.
struct ValidationOptions {
  int runs = 200;          ///< trajectories, >= 1
  std::uint64_t seed = 1;  ///< std::mt19937_64 seed: the same seed gives the same trajectories
  /// Points strictly inside each step \f$[t_k, t_{k+1}]\f$ where the tube is checked (besides
  /// both ends): \f$t_k + j\,(t_{k+1} - t_k)/(p + 1)\f$, j = 1..p. Used only for a prediction
  /// with a tube.
  int interior_points = 3;
  /// Relative tolerance for a violation: x(t) counts as outside [l, u] only when
  /// \f$x > u + \tau\f$ or \f$x < l - \tau\f$, \f$\tau\f$ = `tolerance` \f$(1 + \max_t
  /// \|x(t)\|_\infty)\f$ over the run. It covers the truth's own rounding: every piece of an
  /// exact trajectory is exact up to a few ulps of the state's magnitude, and a trajectory has
  /// a few thousand pieces at most.
  double tolerance = 1e-12;
  /// Random runs switch between 1 and this many times, at uniformly random times.
  int max_switches = 20;
  /// Hold \f$\theta\f$ constant in every run (the input still switches). validate() sets it for
  /// the subdivision method, which is valid only for a constant parameter.
  bool constant_parameter = false;
  /// Besides `runs`, two extremal runs per state (issue 23): for each state and sign, the
  /// piecewise-constant scenario that a forward-backward (Pontryagin) sweep finds to push the
  /// state farthest at the final time. Exact admissible trajectories like the others, they
  /// bring the sampled hull nearer the true reachable set (its width at the final time is
  /// what final_width_ratio divides by) and search for violations where random runs rarely go.
  bool extremal_runs = false;
  /// Equal pieces of the horizon on which an extremal run's parameter and input are constant.
  int extremal_pieces = 40;
  /// Called after each run with (runs done, runs in all); for a progress display only: the
  /// results do not depend on it.
  std::function<void(int, int)> progress;
};

/// Where the truth is farthest outside the bounds.
struct Violation {
  int run = 0;        ///< which trajectory (0-based, in the order they are drawn)
  double time = 0.0;  ///< [s]
  Eigen::Index state = 0;
  double value = 0.0;  ///< x_state(time) of the true trajectory
  double lower = 0.0;  ///< the bounds it was checked against
  double upper = 0.0;
  bool in_tube = false;  ///< checked against a tube row rather than a grid row
  double amount = 0.0;   ///< how far outside: max(value - upper, lower - value)
};

/// The outcome of a validation.
struct ValidationReport {
  int runs = 0;  ///< ValidationOptions::runs plus the extremal runs
  int hold_runs = 0;               ///< of which one extreme held throughout (no switch)
  int extremal_runs = 0;           ///< of which extremal (ValidationOptions::extremal_runs)
  long long violations = 0;        ///< grid_violations + tube_violations
  long long grid_violations = 0;   ///< (run, grid time, state) with x outside [lower, upper]
  long long tube_violations = 0;   ///< (run, point of a step, state) with x outside the tube row
  int violating_runs = 0;          ///< runs with at least one violation
  double max_violation = 0.0;      ///< largest amount of a counted violation; 0 when none
  std::optional<Violation> worst;  ///< the violation of max_violation
  /// Mean over states and grid times of (predicted width) / (width of the hull of the sampled
  /// trajectories), over the pairs where the hull's width is positive beyond rounding
  /// (> 1e3 `tolerance` (1 + |hull|)); NaN when there is none.
  double width_ratio = 0.0;
  /// Per state, at the final time: (predicted width) / (width of the sampled hull); NaN where
  /// the hull's width is not positive beyond rounding (as for width_ratio).
  Eigen::VectorXd final_width_ratio;
  long long checked_points = 0;       ///< (run, grid time, state) checks
  long long checked_tube_points = 0;  ///< (run, point of a step, state) checks of the tube
  double tolerance = 0.0;             ///< ValidationOptions::tolerance (relative)
  bool constant_parameter = false;
  // What was validated.
  Method method = Method::novel;
  IntegratorKind integrator = IntegratorKind::guaranteed;
  Aggregation aggregation = Aggregation::max_lemma1;
  std::uint64_t seed = 0;
};

/// Checks `prediction` of `system` against `options.runs` exact trajectories
/// (exact_trajectory), each a deterministic function of the seed:
///
/// * **hold runs** (about half, at most every combination): one extreme throughout — a vertex
///   \f$A_0 + \Delta A_i\f$ (\f$\lambda = e_i\f$; for the affine form these are the corners
///   of the parameter box) or, for the interval form, a corner matrix (each entry at its lower
///   or upper bound); d at its lower or upper bound per component, following the bound
///   functions in time; x(0) at a corner of the initial box. When every combination fits they
///   are all run, otherwise random ones;
/// * **random runs**: \f$\theta\f$ and d switching at 1..max_switches uniformly random times
///   between extremes (and, one time in five, interior points of the admissible set), x(0) at
///   a random corner or a uniformly random point of the initial box.
///
/// Each run is checked at every grid time, \f$\underline{x}_k \le x(t_k) \le \overline{x}_k\f$,
/// and, when the prediction has a tube, at both ends and `interior_points` points inside each
/// step against tube row k.
/// @throws InputError for runs < 1, interior_points < 0, a tolerance not >= 0, a prediction
///   whose sizes do not match the system.
ValidationReport check_prediction(const LpvSystem& system, const Prediction& prediction,
                                  const ValidationOptions& options = {});

/// check_prediction for several predictions of the same system on the same grid, against the
/// same trajectories (each computed once). Report i is the one of `predictions[i]`.
/// @throws InputError as check_prediction, or when the grids differ.
std::vector<ValidationReport> check_predictions(const LpvSystem& system,
                                                std::span<const Prediction> predictions,
                                                const ValidationOptions& options = {});

/// predict(system, prediction_options), then check_prediction. For Method::subdivision,
/// \f$\theta\f$ is held constant in every run (the method is valid only then).
/// @throws what predict throws, and InputError as check_prediction.
ValidationReport validate(const LpvSystem& system, const PredictionOptions& prediction_options = {},
                          const ValidationOptions& options = {});

/// The report as one JSON object (spec/cli.md): `runs`, `violations`, `max_violation`,
/// `width_ratio` (null when undefined), then the details.
std::string validation_to_json(const ValidationReport& report);

}  // namespace lpvbox::validation
