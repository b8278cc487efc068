// The novel method in rotating coordinates (issue 18): the run of RotatingPredictor and of the
// block norms, and the map of each row back to z by R(t) at its own time.

#include <lpvbox/errors.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/predictor/rotating_predictor.hpp>

#include "predictor/rotating/block_norm_bound.hpp"
#include "numerical_checks.hpp"
#include "numerics/grid_time_enclosure.hpp"
#include "prediction_detail.hpp"

#include <algorithm>
#include <cmath>

namespace lpvbox::detail {
namespace {

constexpr double u = rounding::unit;

/// The box of R w for R within `radius` of `mid` and w in [lower, upper] (Lemma 1 around the
/// centre of the box, R block diagonal), rounding included, then cut to +-norm on each block.
void rotate_box(const RotatingFrame& frame, const Eigen::MatrixXd& mid, const Eigen::MatrixXd& radius,
                const Eigen::VectorXd& norms, const double* lower, const double* upper,
                double* out_lower, double* out_upper) {
  const auto& blocks = frame.blocks();
  for (std::size_t p = 0; p < blocks.size(); ++p) {
    const RotatingBlock& b = blocks[p];
    const double limit = norms(static_cast<Eigen::Index>(p));
    for (Eigen::Index i = b.first; i < b.first + b.size; ++i) {
      double centre = 0.0, spread = 0.0, scale = 0.0;
      for (Eigen::Index j = b.first; j < b.first + b.size; ++j) {
        const double c = 0.5 * (lower[j] + upper[j]);
        const double h = rounding::up(std::max(upper[j] - c, c - lower[j]));
        centre += mid(i, j) * c;
        spread += std::abs(mid(i, j)) * h + radius(i, j) * (std::abs(c) + h);
        scale += std::abs(mid(i, j)) * (std::abs(c) + h);
      }
      const double pad = (spread + rounding::gamma(6) * scale + rounding::underflow(6)) * (1.0 + 8.0 * u);
      out_lower[i] = centre - pad;
      out_upper[i] = centre + pad;
      if (-limit <= out_upper[i]) out_lower[i] = std::max(out_lower[i], -limit);
      if (limit >= out_lower[i]) out_upper[i] = std::min(out_upper[i], limit);
    }
  }
}

/// Cuts the box to +-norm on each block, and the norms to the box's farthest corner.
void intersect(const RotatingFrame& frame, const BlockNormBound& norms, Eigen::VectorXd& lower,
               Eigen::VectorXd& upper, Eigen::VectorXd& norm_upper, Eigen::VectorXd& scratch) {
  const auto& blocks = frame.blocks();
  for (std::size_t p = 0; p < blocks.size(); ++p) {
    const RotatingBlock& b = blocks[p];
    const double limit = norm_upper(static_cast<Eigen::Index>(p));
    for (Eigen::Index j = b.first; j < b.first + b.size; ++j) {
      // Both bounds hold, so they meet; a cut that would invert the box (rounding, or Euler,
      // which promises nothing) is not made.
      if (-limit <= upper(j)) lower(j) = std::max(lower(j), -limit);
      if (limit >= lower(j)) upper(j) = std::min(upper(j), limit);
    }
  }
  norms.norms_of_box(lower, upper, scratch);
  norm_upper = norm_upper.cwiseMin(scratch);
}

}  // namespace

Trajectory integrate_rotating(const MetzlerTransform& transform, const UncertainDynamics& dynamics,
                              const Eigen::MatrixXd& B, const InputBounds& input,
                              Aggregation aggregation, const CoordinateError* error,
                              Integrator& box_integrator, const Box& z0,
                              double dt, Eigen::Index steps) {
  LPVBOX_DEMAND(transform.is_time_varying());
  const RotatingFrame& frame = transform.frame;
  const Eigen::Index n = z0.size();
  const auto m = static_cast<Eigen::Index>(frame.blocks().size());
  RotatingPredictor predictor(dynamics, B, input, frame, aggregation);
  BlockNormBound norms(dynamics, B, input, frame);
  if (error != nullptr) {
    predictor.widen_for_model_error(error->state_rows, error->input_pad);
    norms.widen_for_model_error(error->state_rows, error->input_pad);
  }
  // Extreme entries (issue 24): the norms' coupling may overflow where the model does not.
  require_finite(norms.linear(), "the coupling of the rotating blocks' norms",
                 "rescale the model (units that bring its entries nearer 1)");
  box_integrator.reset();
  const bool tubes = box_integrator.encloses_steps();

  Trajectory out;
  out.lower.resize(steps + 1, n);
  out.upper.resize(steps + 1, n);
  if (tubes) {
    out.tube_lower.emplace(steps, n);
    out.tube_upper.emplace(steps, n);
  }
  // w(0) = z(0): R(0) = I.
  Eigen::VectorXd lo = z0.lower, hi = z0.upper, tube_lo(n), tube_hi(n);
  Eigen::VectorXd rho_hi(m), rho_tube_hi(m), scratch(m);
  norms.norms_of_box(lo, hi, rho_hi);
  out.lower.row(0) = lo.transpose();
  out.upper.row(0) = hi.transpose();
  Eigen::MatrixXd mid(n, n), radius(n, n);
  Eigen::VectorXd z_lo(n), z_hi(n);
  // The guaranteed step bounds the remainder over the whole step, and the vertex matrices turn
  // by up to b h in it: that loss is first order in b h, so a step turns by at most
  // max_turn (substeps of dt / 2^j, exact).
  constexpr double max_turn = 0.05;
  double frequency = 0.0;
  for (const RotatingBlock& b : frame.blocks()) frequency = std::max(frequency, b.frequency);
  // At most 2^16 substeps per step and a million in all: beyond, the steps stay longer (looser,
  // still sound) rather than the run taking minutes.
  constexpr double max_substeps = 1e6;
  int halvings = 0;
  if (tubes) {
    while (halvings < 16 && std::ldexp(dt, -halvings) * frequency > max_turn &&
           std::ldexp(static_cast<double>(steps), halvings + 1) <= max_substeps) {
      ++halvings;
    }
  }
  const double h = std::ldexp(dt, -halvings);
  const int substeps = 1 << halvings;
  Eigen::VectorXd sub_lo(n), sub_hi(n), rho_sub_hi(m);
  for (Eigen::Index k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt, t_next = static_cast<double>(k + 1) * dt;
    if (tubes) {
      for (int j = 0; j < substeps; ++j) {
        const double t_sub = t + static_cast<double>(j) * h;
        box_integrator.step_enclosed(predictor, t_sub, h, lo, hi, sub_lo, sub_hi);
        norms.advance(t_sub, h, rho_hi, rho_sub_hi);
        if (j + 1 < substeps) intersect(frame, norms, lo, hi, rho_hi, scratch);
        if (j == 0) {
          tube_lo = sub_lo;
          tube_hi = sub_hi;
          rho_tube_hi = rho_sub_hi;
        } else {
          tube_lo = tube_lo.cwiseMin(sub_lo);
          tube_hi = tube_hi.cwiseMax(sub_hi);
          rho_tube_hi = rho_tube_hi.cwiseMax(rho_sub_hi);
        }
      }
      intersect(frame, norms, tube_lo, tube_hi, rho_tube_hi, scratch);
      // The tube over [t_k, t_k+1] in z: R over the step's times.
      frame.enclose(time_below(t), time_above(t_next), mid, radius);
      rotate_box(frame, mid, radius, rho_tube_hi, tube_lo.data(), tube_hi.data(), z_lo.data(), z_hi.data());
      out.tube_lower->row(k) = z_lo.transpose();
      out.tube_upper->row(k) = z_hi.transpose();
    } else {
      box_integrator.step(predictor, t, dt, lo, hi);
      norms.advance(t, dt, rho_hi, rho_tube_hi);
    }
    intersect(frame, norms, lo, hi, rho_hi, scratch);
    frame.enclose(time_below(t_next), time_above(t_next), mid, radius);
    rotate_box(frame, mid, radius, rho_hi, lo.data(), hi.data(), z_lo.data(), z_hi.data());
    out.lower.row(k + 1) = z_lo.transpose();
    out.upper.row(k + 1) = z_hi.transpose();
  }
  return out;
}

}  // namespace lpvbox::detail
