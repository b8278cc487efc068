#include "affine_model_runner.hpp"

#include <lpvbox/errors.hpp>
#include <lpvbox/integrator/guaranteed_integrator.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include "../integrator/pair_step.hpp"
#include "../model/affine_vertices.hpp"
#include "../novel_path.hpp"
#include "coordinate_error_2.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace lpvbox::detail {

const RunRows* AffineModelRunner::run(const Eigen::Matrix2d& A,
                                      const std::vector<AffineTerm2>& terms,
                                      const InputBounds& input, const Box& x0,
                                      Aggregation aggregation, IntegratorKind integrator_kind,
                                      double dt, Eigen::Index steps, PredictionCache& cache) {
  LPVBOX_DEMAND(x0.size() == 2 && input.dimension() == 2 && steps >= 1 && !terms.empty() &&
                std::isfinite(dt) && dt > 0.0);
  // UncertainDynamics::affine(A, terms): its checks (a non-finite entry goes to the general
  // path, which names it), the mean as the centre A0, the corners minus A0 as the vertices.
  if (!A.allFinite()) return nullptr;
  for (const AffineTerm2& term : terms) {
    if (!std::isfinite(term.lower) || !std::isfinite(term.upper) || term.lower > term.upper ||
        !term.matrix.allFinite()) {
      return nullptr;
    }
  }
  const std::size_t count = terms.size();
  const auto lower = [&](std::size_t j) { return terms[j].lower; };
  const auto upper = [&](std::size_t j) { return terms[j].upper; };
  const auto matrix = [&](std::size_t j) -> const Eigen::Matrix2d& { return terms[j].matrix; };
  const Eigen::Matrix2d centre = affine_mean(A, count, lower, upper, matrix);
  if (!centre.allFinite()) return nullptr;
  affine_vertices(A, centre, count, lower, upper, matrix, vertices_);
  for (const Eigen::Matrix2d& v : vertices_) {
    if (!v.allFinite()) return nullptr;
  }

  // predict() with the novel method (src/prediction.cpp), step by step. x_c = 0: x - x_c is x.
  const bool outward = integrator_kind == IntegratorKind::guaranteed;
  centre_ = centre;  // no reallocation after the first run
  const std::shared_ptr<const MetzlerTransform> transform =
      cache.metzler_transform(centre_, TransformOptions{.time_varying = false});  // static: 2-state path
  const bool changes = transform->changes_coordinates();
  Box z0 = x0;
  Eigen::Vector2d back_rows = Eigen::Vector2d::Zero();
  if (changes) {
    // transform.apply(dynamics): S^-1 A0 S and S^-1 Delta A_i S (the same products for 2 x 2),
    // B = S^-1 I.
    const Eigen::Matrix2d S = transform->S, P = transform->S_inverse;
    centre_ = Eigen::Matrix2d(P * centre * S);
    z_vertices_.clear();
    for (const Eigen::Matrix2d& v : vertices_) z_vertices_.push_back(P * v * S);
    B_ = Eigen::Matrix2d(P * Eigen::Matrix2d::Identity());
  } else {
    B_ = Eigen::Matrix2d::Identity();
  }
  const std::vector<Eigen::Matrix2d>& predictor_vertices = changes ? z_vertices_ : vertices_;
  if (!predictor_) {
    predictor_ =
        PolytopicPredictor::from_vertices(centre_, predictor_vertices, B_, input, aggregation);
  } else {
    predictor_->assign_vertices(centre_, predictor_vertices, B_, input, aggregation);
  }
  if (changes) {
    initial_z_box(*transform, x0, outward, z0.lower, z0.upper);
    if (outward) {
      // coordinate_error(transform, system): |A(theta)| bounded by the hull of the dynamics
      // and by |A0| + max_i |Delta A_i|, the largest |d| of the input samples.
      const TransformError& own = remembered_rows(*transform, ill_conditioned_hint);
      Eigen::Matrix2d hull_lower = centre + vertices_.front(), hull_upper = hull_lower;
      Eigen::Matrix2d vertex_abs = Eigen::Matrix2d::Zero();
      for (const Eigen::Matrix2d& v : vertices_) {
        hull_lower = hull_lower.cwiseMin(centre + v);
        hull_upper = hull_upper.cwiseMax(centre + v);
        vertex_abs = vertex_abs.cwiseMax(v.cwiseAbs());
      }
      const Eigen::Matrix2d A_abs = hull_lower.cwiseAbs()
                                        .cwiseMax(hull_upper.cwiseAbs())
                                        .cwiseMax(centre.cwiseAbs() + vertex_abs);
      double d_max = 0.0;
      const Eigen::MatrixXd& d_lower = input.lower_samples();
      const Eigen::MatrixXd& d_upper = input.upper_samples();
      for (Eigen::Index k = 0; k < d_lower.cols(); ++k)
        d_max = std::max(d_max, d_lower.col(k).cwiseAbs().maxCoeff());
      for (Eigen::Index k = 0; k < d_upper.cols(); ++k)
        d_max = std::max(d_max, d_upper.col(k).cwiseAbs().maxCoeff());
      const CoordinateError2 error = coordinate_error_2(*transform, own, A_abs, d_max);
      predictor_->widen_for_model_error(error.state_rows, error.input_pad);
      back_rows = own.back_rows;
    }
  }

  // lpvbox::detail::integrate.
  Integrator& integrator = cache.integrator(integrator_kind, 2);
  integrator.reset();
  const bool enclosed = integrator.encloses_steps();
  auto* const guaranteed = dynamic_cast<GuaranteedIntegrator*>(&integrator);
  z_lower_.resize(steps + 1, 2);
  z_upper_.resize(steps + 1, 2);
  lower_ = z0.lower;
  upper_ = z0.upper;
  z_lower_.row(0) = lower_.transpose();
  z_upper_.row(0) = upper_.transpose();
  if (enclosed) {
    z_tube_lower_.resize(steps, 2);
    z_tube_upper_.resize(steps, 2);
    tube_lower_.resize(2);
    tube_upper_.resize(2);
  }
  for (Eigen::Index k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (guaranteed != nullptr) {
      PairStepAccess::step_enclosed_2(*guaranteed, *predictor_, t, dt, lower_.data(), upper_.data(),
                                      tube_lower_.data(), tube_upper_.data());
      z_tube_lower_.row(k) = tube_lower_.transpose();
      z_tube_upper_.row(k) = tube_upper_.transpose();
    } else if (enclosed) {
      integrator.step_enclosed(*predictor_, t, dt, lower_, upper_, tube_lower_, tube_upper_);
      z_tube_lower_.row(k) = tube_lower_.transpose();
      z_tube_upper_.row(k) = tube_upper_.transpose();
    } else {
      integrator.step(*predictor_, t, dt, lower_, upper_);
    }
    z_lower_.row(k + 1) = lower_.transpose();
    z_upper_.row(k + 1) = upper_.transpose();
  }

  // Back to x by eq. (Interval1), widened by the coordinates' error per ||z||, then the centre
  // x_c = 0 added (as predict()).
  const Eigen::Vector2d* const pad_rows = outward ? &back_rows : nullptr;
  const auto back = [&](TimeSeries& z_lo, TimeSeries& z_hi, TimeSeries& lo, TimeSeries& hi) {
    if (!changes) {
      std::swap(lo, z_lo);
      std::swap(hi, z_hi);
    } else {
      map_back(transform->S, pad_rows, z_lo, z_hi, lo, hi);
    }
    add_zero_centre(lo, hi);
  };
  back(z_lower_, z_upper_, run_.lower, run_.upper);
  require_finite_bounds(run_.lower, run_.upper, Method::novel);
  if (enclosed) {
    back(z_tube_lower_, z_tube_upper_, run_.tube_lower, run_.tube_upper);
  } else {
    run_.tube_lower = run_.lower.topRows(steps).cwiseMin(run_.lower.bottomRows(steps));
    run_.tube_upper = run_.upper.topRows(steps).cwiseMax(run_.upper.bottomRows(steps));
  }
  run_.method = Method::novel;
  return &run_;
}

}  // namespace lpvbox::detail
