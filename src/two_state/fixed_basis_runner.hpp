#pragma once
// Internal to the library: eq. (IP_main) for 2 states run piecewise in one fixed basis, with
// fixed-size vectors and matrices and no allocation per piece (the highway's lateral model).
// Not installed.

#include <lpvbox/integrator/guaranteed_integrator.hpp>
#include <lpvbox/integrator/integrator.hpp>
#include <lpvbox/interval/box.hpp>
#include <lpvbox/model/input_bounds.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/predictor/aggregation.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace lpvbox::detail {

/// A 2-state polytopic admissible set as UncertainDynamics::polytope holds it: the centre and
/// the vertices \f$V_i\f$ minus the centre.
struct FixedSizePolytope {
  Eigen::Matrix2d centre;
  std::vector<Eigen::Matrix2d> vertices;
};

/// One piece of the fixed-basis run: eq. (IP_main) in the runner's coordinates z for one
/// admissible set (its vertices re-expressed around the runner's centre A0), B = I and a
/// constant input box, widened for the rounding of the coordinates and of the vertices
/// (docs/soundness.md section 5). A function of (transform, A0, set, input, aggregation,
/// integrator kind) only. A run goes through one set per sub-horizon, all of one size: each is
/// built in the storage of the one before (PolytopicPredictor::assign_vertices), with no
/// allocation.
class FixedBasisPiece {
 public:
  /// The piece for `set` (`input` constant, of dimension 2), valid until the next build. With
  /// the guaranteed `integrator`, the model error of the coordinates is accounted for; `hint`
  /// ends the NumericalError when they are too ill-conditioned for it (transform_error()).
  const PolytopicPredictor& build(const std::shared_ptr<const MetzlerTransform>& transform,
                                  const Eigen::Matrix2d& A0, const FixedSizePolytope& set,
                                  const InputBounds& input, Aggregation aggregation,
                                  IntegratorKind integrator, const char* hint);
  /// The last build's piece.
  const PolytopicPredictor& piece() const { return *piece_; }

 private:
  std::unique_ptr<PolytopicPredictor> piece_;
  std::vector<Eigen::Matrix2d> vertices_, z_vertices_;  // V_i - A0, and in z
  Eigen::MatrixXd centre_;                              // A0 in z
  // The input term of the last build: B, the input and aggregation.
  Eigen::MatrixXd B_;
  Eigen::Vector2d d_lower_ = Eigen::Vector2d::Zero(), d_upper_ = Eigen::Vector2d::Zero();
  Aggregation aggregation_ = Aggregation::sum;
  // The transform of the last build (kept alive, so compared by identity) and its |Q - S| bound.
  std::shared_ptr<const MetzlerTransform> transform_;
  double transform_delta_ = 0.0;
};

/// Eq. (IP_main) run piecewise in one fixed basis \f$z = S^{-1}x\f$ over successive sub-horizons
/// whose admissible sets differ (the highway lateral model's speed bounds are refreshed): the
/// z-box is carried from one piece to the next, so the box is not wrapped (mapped to x and back
/// by Lemma 1) at every refresh. Every piece keeps the centre \f$A_0\f$ given at construction
/// (the polytope form does not need \f$A_0\f$ inside the set), so M, N and the change of
/// coordinates are the same on every piece. Rounding is accounted for as in lpvbox::predict()
/// (docs/soundness.md section 5): the model error of the coordinates, the mapping of the
/// initial box and of every output row. 2 states: the vectors and matrices are fixed-size.
class FixedBasisRunner {
 public:
  /// `transform` is choose_metzler_transform(A0) of the runner's 2x2 centre A0 (the pieces'
  /// FixedBasisPiece::build takes A0 itself); `integrator` (of `kind`, dimension 2) is borrowed
  /// and reset at every piece. `hint` ends the NumericalError of ill-conditioned coordinates.
  FixedBasisRunner(std::shared_ptr<const MetzlerTransform> transform, const Box& x0,
                   Integrator& integrator, IntegratorKind kind, const char* hint);
  /// Advances `steps` steps of `dt` with `piece` (FixedBasisPiece::build with this runner's
  /// transform and A0). Writes the x-boxes at the ends of the steps into rows 0..steps-1 of
  /// lower / upper. Returns whether every bound written is finite (the caller names the
  /// model in its NumericalError when not).
  [[nodiscard]] bool advance(const PolytopicPredictor& piece, double dt, Eigen::Index steps,
                             TimeSeries& lower, TimeSeries& upper);

 private:
  std::shared_ptr<const MetzlerTransform> transform_;
  Integrator* integrator_;
  GuaranteedIntegrator* guaranteed_integrator_;  // integrator_ when it is one (its 2-state steps)
  bool guaranteed_;
  Eigen::Matrix2d S_plus_, S_minus_;
  Eigen::Vector2d back_rows_ =
      Eigen::Vector2d::Zero();  // coordinate error of x = S z per ||z|| (guaranteed only)
  Eigen::Vector2d z_lower_, z_upper_;
  Eigen::Vector2d tube_lower_, tube_upper_;  // scratch of advance()
  double t_ = 0.0;
};

}  // namespace lpvbox::detail
