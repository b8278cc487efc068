#pragma once
// Internal to the library: predict() with the novel method for a 2-state affine model with
// B = I, in fixed size and in storage kept from run to run (the highway's longitudinal model).
// Not installed.

#include <lpvbox/integrator/integrator.hpp>
#include <lpvbox/interval/box.hpp>
#include <lpvbox/model/input_bounds.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/predictor/aggregation.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>

#include "run_rows.hpp"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace lpvbox::detail {

/// One parameter of a 2-state affine model: p in [lower, upper] multiplies `matrix`.
struct AffineTerm2 {
  const char* name;
  double lower, upper;
  Eigen::Matrix2d matrix;
};

/// lpvbox::predict() with the novel method for a 2-state affine model with B = I, without
/// building the LpvSystem: \f$\dot x = (A + \sum_j p_j M_j) x + d(t)\f$,
/// \f$p_j \in [\underline{p}_j, \overline{p}_j]\f$, from x0 (x_c = 0). Its rows are those of
/// predict() for that system (the same operations: UncertainDynamics::affine's vertices, the
/// cached change of coordinates of A0, eq. (IP_main) with the model error of the coordinates,
/// Lemma 1 back, src/novel_path.hpp), in storage kept from run to run.
class AffineModelRunner {
 public:
  /// The run over `steps` steps of `dt` with `aggregation` and `integrator`, valid until the
  /// next run; nullptr when the model has a non-finite entry (predict() on the LpvSystem then
  /// throws the InputError that names it). `cache` gives the change of coordinates and the
  /// integrator.
  /// @throws NumericalError as predict() (ill-conditioned coordinates, bounds overflowing).
  const RunRows* run(const Eigen::Matrix2d& A, const std::vector<AffineTerm2>& terms,
                     const InputBounds& input, const Box& x0, Aggregation aggregation,
                     IntegratorKind integrator, double dt, Eigen::Index steps,
                     PredictionCache& cache);

 private:
  std::vector<Eigen::Matrix2d> vertices_, z_vertices_;
  Eigen::MatrixXd centre_, B_;  // of the predictor (z coordinates when they change)
  std::unique_ptr<PolytopicPredictor> predictor_;
  Eigen::VectorXd lower_, upper_, tube_lower_, tube_upper_;  // one step's
  TimeSeries z_lower_, z_upper_, z_tube_lower_, z_tube_upper_;
  RunRows run_;
};

}  // namespace lpvbox::detail
