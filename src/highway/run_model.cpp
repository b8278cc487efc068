#include "run_model.hpp"

#include <lpvbox/errors.hpp>
#include <lpvbox/interval/rounding.hpp>

#include <algorithm>
#include <cmath>

namespace lpvbox::highway::detail {

ModelRun run_model(const LpvSystem& system, const HighwayPredictionOptions& options,
                   bool time_invariant_parameters, double dt, Eigen::Index steps, PredictionCache* cache) {
  PredictionOptions po;
  po.method = options.method;
  if (po.method == Method::subdivision && !time_invariant_parameters) po.method = Method::novel;
  po.integrator = options.integrator;
  po.aggregation = options.aggregation;
  po.dt = dt;
  po.horizon = static_cast<double>(steps) * dt;
  po.split = options.split;
  Prediction p = cache != nullptr ? predict(system, po, *cache) : predict(system, po);
  LPVBOX_DEMAND(p.steps() == steps);
  ModelRun run;
  run.method = po.method;
  run.lower = std::move(p.lower);
  run.upper = std::move(p.upper);
  if (p.tube_lower) {
    run.tube_lower = std::move(*p.tube_lower);
    run.tube_upper = std::move(*p.tube_upper);
  } else {
    run.tube_lower = run.lower.topRows(steps).cwiseMin(run.lower.bottomRows(steps));
    run.tube_upper = run.upper.topRows(steps).cwiseMax(run.upper.bottomRows(steps));
  }
  return run;
}

Bounds add(const Bounds& a, const Bounds& b) {
  return {rounding::down(a[0] + b[0]), rounding::up(a[1] + b[1])};
}

Bounds add(const Bounds& a, double c) { return {rounding::down(a[0] + c), rounding::up(a[1] + c)}; }

Bounds multiply(const Bounds& a, const Bounds& b) {
  const double p[4] = {a[0] * b[0], a[0] * b[1], a[1] * b[0], a[1] * b[1]};
  return {rounding::down(*std::min_element(p, p + 4)), rounding::up(*std::max_element(p, p + 4))};
}

Bounds grid_time(Eigen::Index k, double dt) {
  const double t = static_cast<double>(k) * dt;
  if (k == 0) return {0.0, 0.0};
  return {rounding::down(t), rounding::up(t)};
}

}  // namespace lpvbox::highway::detail

#include <lpvbox/interval/interval_arithmetic.hpp>

#include <cstring>

namespace lpvbox::highway::detail {
namespace {

/// The same bounds as coordinate_error in src/prediction.cpp (docs/soundness.md section 5):
/// Q = P^{-1} differs from S by at most delta entrywise, P A Q and P B are rounded.
struct CoordinateError {
  Eigen::VectorXd state_rows, input_pad, forward_rows, back_rows;
};

CoordinateError coordinate_error(const MetzlerTransform& transform, const Eigen::MatrixXd& A_abs, double d_max) {
  const Eigen::MatrixXd& P = transform.S_inverse;
  const Eigen::MatrixXd& S = transform.S;
  const Eigen::Index n = S.rows();
  const int m = static_cast<int>(n);
  const Eigen::MatrixXd Pa = P.cwiseAbs(), Sa = S.cwiseAbs();
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(n, n) - P * S;
  const double r = (R.cwiseAbs() + rounding::gamma(m + 1) * Pa * Sa).rowwise().sum().maxCoeff();
  if (!(r < 0.5)) throw NumericalError("the lateral change of coordinates is too ill-conditioned");
  const double delta = Sa.rowwise().sum().maxCoeff() * r / (1.0 - r) * (1.0 + 1e-10);
  const Eigen::MatrixXd PA = Pa * A_abs;
  CoordinateError e;
  e.state_rows = (rounding::gamma(2 * m + 2) * (PA * Sa) + delta * PA * Eigen::MatrixXd::Ones(n, n))
                     .rowwise().sum() * (1.0 + 1e-10);
  e.input_pad = rounding::gamma(m + 2) * Pa.rowwise().sum() * d_max;  // B = I
  e.forward_rows = rounding::gamma(2 * m + 2) * Pa.rowwise().sum();
  e.back_rows = (rounding::gamma(2 * m + 2) * Sa.rowwise().sum()).array() + delta * static_cast<double>(n);
  return e;
}

}  // namespace

FixedBasisRunner::FixedBasisRunner(std::shared_ptr<const MetzlerTransform> transform, const Eigen::MatrixXd& A0,
                                   const Box& x0, Integrator& integrator, IntegratorKind kind)
    : transform_(std::move(transform)),
      integrator_(&integrator),
      guaranteed_(kind == IntegratorKind::guaranteed),
      S_plus_(positive_part(transform_->S)),
      S_minus_(negative_part(transform_->S)) {
  const Box z0 = lpvbox::multiply(transform_->S_inverse, x0);
  z_lower_ = z0.lower;
  z_upper_ = z0.upper;
  const Eigen::Index n = z_lower_.size();
  tube_lower_.resize(n);
  tube_upper_.resize(n);
  row_lower_.resize(n);
  row_upper_.resize(n);
  if (guaranteed_) {
    const Eigen::VectorXd forward = rounding::gamma(2 * static_cast<int>(A0.rows()) + 2) *
                                    transform_->S_inverse.cwiseAbs().rowwise().sum();
    const double norm = std::max(x0.lower.cwiseAbs().maxCoeff(), x0.upper.cwiseAbs().maxCoeff());
    for (Eigen::Index i = 0; i < z_lower_.size(); ++i) {
      const double pad = forward(i) * norm + rounding::underflow(8);
      z_lower_(i) = rounding::down(z_lower_(i) - pad);
      z_upper_(i) = rounding::up(z_upper_(i) + pad);
    }
    // back_rows depends on S and S^-1 only (coordinate_error's other rows are the piece's).
    back_rows_ = coordinate_error(*transform_, A0.cwiseAbs(), 0.0).back_rows;
  }
}

std::unique_ptr<PolytopicPredictor> make_fixed_basis_piece(const MetzlerTransform& transform,
                                                           const Eigen::MatrixXd& A0,
                                                           const UncertainDynamics& dynamics,
                                                           const Box& input, Aggregation aggregation,
                                                           bool guaranteed) {
  const Eigen::Index n = A0.rows();
  LPVBOX_DEMAND(!dynamics.vertices().empty() && dynamics.dimension() == n);
  // The same set around the runner's centre: V_i = A0' + Delta A_i', Delta A_i = V_i - A0.
  std::vector<Eigen::MatrixXd> vertices;
  Eigen::MatrixXd A_abs = A0.cwiseAbs();
  for (const auto& d : dynamics.vertices()) {
    const Eigen::MatrixXd V = dynamics.A0() + d;
    vertices.push_back(V - A0);
    A_abs = A_abs.cwiseMax(V.cwiseAbs());
  }
  // Rounding of V_i and V_i - A0 (each one operation per entry): widen every vertex outward is
  // not possible for a polytope, so it goes to the model error below with |A| doubled.
  const UncertainDynamics around = UncertainDynamics::polytope(A0, vertices);
  const UncertainDynamics z_dynamics = transform.changes_coordinates() ? transform.apply(around) : around;
  const Eigen::MatrixXd B = transform.changes_coordinates() ? transform.S_inverse : Eigen::MatrixXd::Identity(n, n);
  auto predictor = std::make_unique<PolytopicPredictor>(z_dynamics, B, InputBounds::constant(input.lower, input.upper),
                                                        aggregation);
  if (guaranteed) {
    const double d_max = std::max(input.lower.cwiseAbs().maxCoeff(), input.upper.cwiseAbs().maxCoeff());
    const CoordinateError error = coordinate_error(transform, 2.0 * A_abs, d_max);
    // The vertices V_i - A0 were rounded: |fl(V - A0) - (V - A0)| <= u |V - A0|, per ||x||.
    Eigen::VectorXd vertex_rows = Eigen::VectorXd::Zero(n);
    for (const auto& v : vertices) {
      vertex_rows = vertex_rows.cwiseMax(
          (transform.S_inverse.cwiseAbs() * v.cwiseAbs() * transform.S.cwiseAbs()).rowwise().sum());
    }
    predictor->widen_for_model_error(error.state_rows + 4.0 * rounding::unit * vertex_rows, error.input_pad);
  }
  return predictor;
}

void FixedBasisRunner::advance(const PolytopicPredictor& piece, double dt, Eigen::Index steps, TimeSeries& lower,
                               TimeSeries& upper) {
  const Eigen::Index n = z_lower_.size();
  LPVBOX_DEMAND(piece.dimension() == n);
  integrator_->reset();  // another piece (possibly the same object as another run's)
  Eigen::VectorXd& tube_lo = tube_lower_;
  Eigen::VectorXd& tube_hi = tube_upper_;
  Eigen::VectorXd& lo = row_lower_;
  Eigen::VectorXd& hi = row_upper_;
  for (Eigen::Index k = 0; k < steps; ++k) {
    if (integrator_->encloses_steps()) {
      integrator_->step_enclosed(piece, t_, dt, z_lower_, z_upper_, tube_lo, tube_hi);
    } else {
      integrator_->step(piece, t_, dt, z_lower_, z_upper_);
    }
    t_ += dt;
    lo.noalias() = S_plus_ * z_lower_ - S_minus_ * z_upper_;
    hi.noalias() = S_plus_ * z_upper_ - S_minus_ * z_lower_;
    if (guaranteed_) {
      const double norm = std::max(z_lower_.cwiseAbs().maxCoeff(), z_upper_.cwiseAbs().maxCoeff());
      for (Eigen::Index i = 0; i < n; ++i) {
        const double pad = back_rows_(i) * norm + rounding::underflow(8);
        lo(i) = rounding::down(lo(i) - pad);
        hi(i) = rounding::up(hi(i) + pad);
      }
    }
    lower.row(k) = lo.transpose();
    upper.row(k) = hi.transpose();
  }
  if (!lower.topRows(steps).allFinite() || !upper.topRows(steps).allFinite()) {
    throw NumericalError("the lateral bounds overflowed to infinity");
  }
}

LateralPieceCache::Key LateralPieceCache::make_key(const Eigen::Matrix2d& A0, const Bounds& speed) {
  Key key{};
  std::memcpy(key.data(), A0.data(), 4 * sizeof(double));
  std::memcpy(key.data() + 4, speed.data(), 2 * sizeof(double));
  return key;
}

}  // namespace lpvbox::highway::detail
