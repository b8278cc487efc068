#pragma once
// Internal to the highway predictor: runs one LPV model through lpvbox::predict() with the
// method of the options, and a few outward-rounded interval helpers. Not installed.

#include <lpvbox/highway/prediction_options.hpp>
#include <lpvbox/model/lpv_system.hpp>
#include <lpvbox/prediction.hpp>

#include <Eigen/Core>

namespace lpvbox::highway::detail {

/// Grid rows (steps + 1) and step tubes (steps rows) of one run, in the model's coordinates.
struct ModelRun {
  TimeSeries lower, upper;
  TimeSeries tube_lower, tube_upper;
  Method method = Method::novel;  ///< the method that ran
};

/// Runs `system` over `steps` steps of `dt`. `time_invariant_parameters` says whether the
/// model's parameters are constant in time along every true trajectory: subdivision is only
/// sound then, otherwise the novel predictor runs instead. Without a tube (Euler integrator) the
/// tube rows are the hull of the two grid rows (not guaranteed, as Euler itself).
ModelRun run_model(const LpvSystem& system, const HighwayPredictionOptions& options,
                   bool time_invariant_parameters, double dt, Eigen::Index steps);

/// [a + b] rounded outward.
Bounds add(const Bounds& a, const Bounds& b);
/// [a] + c rounded outward.
Bounds add(const Bounds& a, double c);
/// The interval product [a][b] rounded outward.
Bounds multiply(const Bounds& a, const Bounds& b);
/// The hull of two intervals.
inline Bounds hull(const Bounds& a, const Bounds& b) {
  return {a[0] < b[0] ? a[0] : b[0], a[1] > b[1] ? a[1] : b[1]};
}
/// \f$[k\,dt]\f$: the real time of grid point k, enclosed.
Bounds grid_time(Eigen::Index k, double dt);

}  // namespace lpvbox::highway::detail

#include <lpvbox/integrator/integrator.hpp>
#include <lpvbox/interval/box.hpp>
#include <lpvbox/model/uncertain_dynamics.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include <memory>

namespace lpvbox::highway::detail {

/// Eq. (IP_main) run piecewise in one fixed basis \f$z = S^{-1}x\f$ over successive sub-horizons
/// whose admissible sets differ (the lateral model's speed bounds are refreshed): the z-box is
/// carried from one piece to the next, so the box is not wrapped (mapped to x and back by
/// Lemma 1) at every refresh. Every piece keeps the centre \f$A_0\f$ given at construction
/// (the polytope form does not need \f$A_0\f$ inside the set), so M, N and the change of
/// coordinates are the same on every piece. Rounding is accounted for as in lpvbox::predict()
/// (docs/soundness.md section 5): the model error of the coordinates, the mapping of the
/// initial box and of every output row.
class FixedBasisRunner {
 public:
  FixedBasisRunner(const Eigen::MatrixXd& A0, const Box& x0, IntegratorKind integrator,
                   Aggregation aggregation);
  /// Advances `steps` steps of `dt` with the admissible set `dynamics` (any A0; its vertices
  /// are re-expressed around the runner's centre), B = I and the constant input box `input`.
  /// Writes the x-boxes at the ends of the steps into rows 0..steps-1 of lower / upper.
  void advance(const UncertainDynamics& dynamics, const Box& input, double dt, Eigen::Index steps,
               TimeSeries& lower, TimeSeries& upper);

 private:
  MetzlerTransform transform_;
  Eigen::MatrixXd A0_;
  Aggregation aggregation_;
  std::unique_ptr<Integrator> integrator_;
  bool guaranteed_;
  Eigen::VectorXd z_lower_, z_upper_;
  double t_ = 0.0;
};

}  // namespace lpvbox::highway::detail
