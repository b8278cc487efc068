#pragma once
// Internal to the library: the pieces of predict() that the subdivision method and the
// validation reuse. Not installed.

#include <lpvbox/integrator/integrator.hpp>
#include <lpvbox/interval/box.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/predictor/interval_predictor.hpp>

#include <lpvbox/transform/metzler_transform.hpp>

#include "numerics/step_memo.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lpvbox::detail {

/// The bounds of one run of a predictor, in the coordinates it runs in.
struct Trajectory {
  TimeSeries lower, upper;                         ///< (K+1) x n
  std::optional<TimeSeries> tube_lower, tube_upper;  ///< K x n, guaranteed integrator only
};

std::unique_ptr<Integrator> make_integrator(IntegratorKind kind, Eigen::Index n);

/// The initial box of x - x_c (the predictors run around the system's centre); with `outward`
/// (guaranteed) each rounded subtraction is pushed outward (docs/soundness.md section 5).
Box shifted_initial_box(const LpvSystem& system, bool outward);

/// Lemma 1 (eq. Interval1) for every row at once: bounds of S z for z in [z_lower, z_upper].
void map_rows(const Eigen::MatrixXd& S, const TimeSeries& z_lower, const TimeSeries& z_upper,
              TimeSeries& lower, TimeSeries& upper);
/// Adds the centre x_c back to every row, rounded outward with `outward`.
void add_centre(TimeSeries& lower, TimeSeries& upper, const Eigen::VectorXd& c, bool outward);

/// The floating-point error of running in coordinates z = P x with P = S_inverse and mapping back
/// with S (docs/soundness.md section 5): Q = P^{-1} differs from S, and P A S, P B are rounded.
struct CoordinateError {
  Eigen::VectorXd state_rows;    ///< |P A Q - fl(P A S)| 1, per ||z||_inf, over admissible A
  Eigen::VectorXd input_pad;     ///< |P B - fl(P B)| 1 max |d|
  Eigen::VectorXd forward_rows;  ///< z0 = P x0 is rounded: per ||x0 - x_c||_inf
  Eigen::VectorXd back_rows;     ///< x = Q z, computed with S: per ||z||_inf
};

/// The parts of CoordinateError that depend on the transform alone (the highway predictor
/// remembers them per transform).
struct TransformError {
  double delta = 0.0;         ///< |Q - S| <= delta entrywise
  Eigen::VectorXd back_rows;  ///< CoordinateError::back_rows
};

/// @throws NumericalError (its message ends with `hint`) when ||I - P S|| >= 1/2: the
/// coordinates are too ill-conditioned for guaranteed bounds.
TransformError transform_error(const MetzlerTransform& transform, const std::string& hint);

/// The error for admissible matrices with |A(theta)| <= A_abs entrywise, |B| = B_abs and
/// inputs |d| <= d_max, given the transform's own part.
CoordinateError coordinate_error(const MetzlerTransform& transform, const TransformError& own,
                                 const Eigen::MatrixXd& A_abs, const Eigen::MatrixXd& B_abs,
                                 double d_max);

/// coordinate_error() for one system: |A(theta)| <= |A0| + max_i |Delta A_i| elementwise (or the
/// hull's for the interval form), and the largest |d| of its input samples; with `dynamics`,
/// for that decomposition of the system's admissible set instead of the system's own.
CoordinateError coordinate_error(const MetzlerTransform& transform, const LpvSystem& system,
                                 const UncertainDynamics* dynamics = nullptr);

/// The polytope (or affine form) about its centroid (issue 23): \f$A_c = A_0 + \bar{\Delta}\f$,
/// \f$\Delta A_i' = \Delta A_i - \bar{\Delta}\f$, \f$\bar{\Delta}\f$ the mean vertex, the same set
/// for \f$\lambda\f$ in the simplex; `model_error` bounds, entrywise, what the rounding of the
/// two sums moves each vertex: \f$|(A_c + \Delta A_i') - (A_0 + \Delta A_i)| \le\f$ 2u
/// \f$(|A_c| + |\Delta A_i'|)\f$, maximised over i.
struct Recentred {
  UncertainDynamics dynamics;
  Eigen::MatrixXd model_error;
};
/// For the interval form, the same box about its midpoint (`model_error` 0). std::nullopt when
/// A0 is the centroid already, up to 1e-9 of the largest entry.
std::optional<Recentred> recentred_at_centroid(const UncertainDynamics& dynamics);

/// The friend of PredictionCache that lends its run memos (src/numerics/step_memo.hpp).
struct PredictionCacheAccess {
  /// The memos of basis `slot`, kept for the cache's life.
  static RunMemos& run_memos(PredictionCache& cache, int slot);
};

/// One basis of an intersected run: a change of coordinates of one decomposition of the
/// admissible set (the model's, or the recentred one with its model error).
struct IntersectionBasis {
  const MetzlerTransform* transform = nullptr;
  const UncertainDynamics* dynamics = nullptr;   ///< null: the system's own
  const Eigen::MatrixXd* model_error = nullptr;  ///< entrywise bound of A(theta) - its matrix
};

/// The novel method in every basis of `bases` at once (src/prediction_intersect.cpp, issue 23),
/// each on its decomposition of the admissible set:
/// the rows and tubes of x - x_c, each the intersection over the bases of their boxes mapped
/// back by Lemma 1 (with the coordinates' error), fed back into every basis after each step.
/// The guaranteed integrator only: `integrators`[j] runs basis j (reset first). A basis after
/// the first whose set-up throws NumericalError is dropped; `used` (when given) receives the
/// indices of the bases that ran.
Trajectory integrate_intersected(const std::vector<IntersectionBasis>& bases,
                                 const LpvSystem& system, Aggregation aggregation,
                                 const std::vector<Integrator*>& integrators, const Box& x0,
                                 double dt, Eigen::Index steps,
                                 std::vector<std::size_t>* used = nullptr,
                                 const std::vector<RunMemos*>* memos = nullptr);

/// Runs `predictor` from z0 over `steps` steps of `dt` and stores every row.
Trajectory integrate(const IntervalPredictor& predictor, Integrator& integrator, const Box& z0,
                     double dt, Eigen::Index steps);

/// The novel method in rotating coordinates (src/prediction_rotating.cpp, issue 18): the box
/// of \f$w = R(t)^T z\f$ (RotatingPredictor) and the norms of the blocks (BlockNormBound),
/// advanced together and intersected after every step; returns the boxes of \f$z = R(t) w\f$
/// at the grid times (tubes: over each step), intersected with the norm bounds. `dynamics`, `B`
/// and `z0` are in z; `error` (guaranteed only) is the coordinate error of z.
Trajectory integrate_rotating(const MetzlerTransform& transform, const UncertainDynamics& dynamics,
                              const Eigen::MatrixXd& B, const InputBounds& input,
                              Aggregation aggregation, const CoordinateError* error,
                              Integrator& box_integrator, const Box& z0, double dt,
                              Eigen::Index steps, RunMemos* memos = nullptr);

/// The subdivision method (src/prediction_subdivision.cpp): the fields `lower`, `upper`, `tube_*` of `p`,
/// in the model's coordinates with the centre added.
void predict_subdivision(const LpvSystem& system, const PredictionOptions& options,
                         Eigen::Index steps, Prediction& p);

}  // namespace lpvbox::detail
