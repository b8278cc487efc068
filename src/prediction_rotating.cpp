// The novel method in rotating coordinates (issue 18): the run of RotatingPredictor and of the
// block norms, and the map of each row back to z by R(t) at its own time.

#include <lpvbox/errors.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/predictor/rotating_predictor.hpp>

#include "numerical_checks.hpp"
#include "numerics/grid_time_enclosure.hpp"
#include "prediction_detail.hpp"
#include "predictor/rotating/block_norm_bound.hpp"
#include "predictor/rotating/step_access.hpp"
#include "rotating_run.hpp"

#include <algorithm>
#include <cmath>

namespace lpvbox::detail {
namespace {

constexpr double u = rounding::unit;

/// The box of R w for R within `radius` of `mid` and w in [lower, upper] (Lemma 1 around the
/// centre of the box, R block diagonal), rounding included, then cut to +-norm on each block.
/// `Transposed`: of R^T w, read from the same matrices (no transposed copies).
template <bool Transposed>
void rotate_box(const RotatingFrame& frame, const Eigen::MatrixXd& mid,
                const Eigen::MatrixXd& radius, const Eigen::VectorXd& norms, const double* lower,
                const double* upper, double* out_lower, double* out_upper) {
  const auto& blocks = frame.blocks();
  for (std::size_t p = 0; p < blocks.size(); ++p) {
    const RotatingBlock& b = blocks[p];
    const double limit = norms(static_cast<Eigen::Index>(p));
    // The block's centres and radii once for both of its rows (a block has 1 or 2 columns).
    double c[2], h[2], a[2];
    for (Eigen::Index k = 0; k < b.size; ++k) {
      const Eigen::Index j = b.first + k;
      c[k] = 0.5 * (lower[j] + upper[j]);
      h[k] = rounding::up(std::max(upper[j] - c[k], c[k] - lower[j]));
      a[k] = std::abs(c[k]) + h[k];
    }
    for (Eigen::Index i = b.first; i < b.first + b.size; ++i) {
      double centre = 0.0, spread = 0.0, scale = 0.0;
      for (Eigen::Index k = 0; k < b.size; ++k) {
        const Eigen::Index j = b.first + k;
        const double m = Transposed ? mid(j, i) : mid(i, j);
        centre += m * c[k];
        spread += std::abs(m) * h[k] + (Transposed ? radius(j, i) : radius(i, j)) * a[k];
        scale += std::abs(m) * a[k];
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

RotatingRun::RotatingRun(const MetzlerTransform& transform, const UncertainDynamics& dynamics,
                         const Eigen::MatrixXd& B, const InputBounds& input,
                         Aggregation aggregation, const CoordinateError* error,
                         Integrator& box_integrator, const Box& z0, double dt, Eigen::Index steps,
                         RunMemos* memos)
    : frame_(transform.frame),
      predictor_(dynamics, B, input, frame_, aggregation),
      norms_(dynamics, B, input, frame_),
      integrator_(box_integrator),
      dt_(dt) {
  LPVBOX_DEMAND(transform.is_time_varying());
  const Eigen::Index n = z0.size();
  const auto m = static_cast<Eigen::Index>(frame_.blocks().size());
  if (error != nullptr) {
    predictor_.widen_for_model_error(error->state_rows, error->input_pad);
    norms_.widen_for_model_error(error->state_rows, error->input_pad);
  }
  // Extreme entries (issue 24): the norms' coupling may overflow where the model does not.
  require_finite(norms_.linear(), "the coupling of the rotating blocks' norms",
                 "rescale the model (units that bring its entries nearer 1)");
  integrator_.reset();
  tubes_ = integrator_.encloses_steps();
  // w(0) = z(0): R(0) = I.
  lo_ = z0.lower;
  hi_ = z0.upper;
  tube_lo_.resize(n);
  tube_hi_.resize(n);
  rho_hi_.resize(m);
  rho_tube_hi_.resize(m);
  scratch_.resize(m);
  norms_.norms_of_box(lo_, hi_, rho_hi_);
  mid_.resize(n, n);
  radius_.resize(n, n);
  // The guaranteed step bounds the remainder over the whole step, and the vertex matrices turn
  // by up to b h in it: that loss is first order in b h, so a step turns by at most
  // max_turn (substeps of dt / 2^j, exact).
  constexpr double max_turn = 0.05;
  double frequency = 0.0;
  for (const RotatingBlock& b : frame_.blocks()) frequency = std::max(frequency, b.frequency);
  // At most 2^16 substeps per step and a million in all: beyond, the steps stay longer (looser,
  // still sound) rather than the run taking minutes.
  constexpr double max_substeps = 1e6;
  int halvings = 0;
  if (tubes_) {
    while (halvings < 16 && std::ldexp(dt, -halvings) * frequency > max_turn &&
           std::ldexp(static_cast<double>(steps), halvings + 1) <= max_substeps) {
      ++halvings;
    }
  }
  h_ = std::ldexp(dt, -halvings);
  substeps_ = 1 << halvings;
  sub_lo_.resize(n);
  sub_hi_.resize(n);
  rho_sub_hi_.resize(m);
  if (memos != nullptr) {
    // The predictor prepares each (sub)step [t, t + h]; R(t_k) is a function of the frame.
    RotatingStepAccess::lend_memo(predictor_, memos->prepared, h_, steps * substeps_);
    std::vector<double> frame;
    append_frame_signature(frame_, frame);
    memos->points.bind(frame, dt_, steps, 2 * n * n);
    points_ = &memos->points;
  }
}

void RotatingRun::enclose_grid_time(Eigen::Index k) {
  const double t = static_cast<double>(k) * dt_, t0 = time_below(t), t1 = time_above(t);
  const Eigen::Index size = mid_.size();
  if (points_ != nullptr) {
    if (const double* record = points_->find(t0, t1)) {
      std::copy_n(record, size, mid_.data());
      std::copy_n(record + size, size, radius_.data());
      enclosed_at_ = k;
      return;
    }
  }
  frame_.enclose(t0, t1, mid_, radius_);
  enclosed_at_ = k;
  if (points_ != nullptr) {
    if (double* record = points_->slot_for(t0, t1)) {
      std::copy_n(mid_.data(), size, record);
      std::copy_n(radius_.data(), size, record + size);
    }
  }
}

void RotatingRun::step(Eigen::Index k, Eigen::VectorXd& z_lower, Eigen::VectorXd& z_upper,
                       Eigen::VectorXd* tube_lower, Eigen::VectorXd* tube_upper) {
  const double t = static_cast<double>(k) * dt_, t_next = static_cast<double>(k + 1) * dt_;
  if (tubes_) {
    LPVBOX_DEMAND(tube_lower != nullptr && tube_upper != nullptr);
    for (int j = 0; j < substeps_; ++j) {
      const double t_sub = t + static_cast<double>(j) * h_;
      integrator_.step_enclosed(predictor_, t_sub, h_, lo_, hi_, sub_lo_, sub_hi_);
      norms_.advance(t_sub, h_, rho_hi_, rho_sub_hi_);
      if (j + 1 < substeps_) intersect(frame_, norms_, lo_, hi_, rho_hi_, scratch_);
      if (j == 0) {
        tube_lo_ = sub_lo_;
        tube_hi_ = sub_hi_;
        rho_tube_hi_ = rho_sub_hi_;
      } else {
        tube_lo_ = tube_lo_.cwiseMin(sub_lo_);
        tube_hi_ = tube_hi_.cwiseMax(sub_hi_);
        rho_tube_hi_ = rho_tube_hi_.cwiseMax(rho_sub_hi_);
      }
    }
    intersect(frame_, norms_, tube_lo_, tube_hi_, rho_tube_hi_, scratch_);
    // The tube over [t_k, t_k+1] in z: R over the step's times, which the predictor has
    // enclosed already when its last step was this one (one step, not subdivided).
    const double t0 = time_below(t), t1 = time_above(t_next);
    const Eigen::MatrixXd* radius = nullptr;
    const Eigen::MatrixXd* mid = RotatingStepAccess::prepared_mid(predictor_, t0, t1, &radius);
    if (mid == nullptr) {
      frame_.enclose(t0, t1, mid_, radius_);
      enclosed_at_ = -1;
      mid = &mid_;
      radius = &radius_;
    }
    rotate_box<false>(frame_, *mid, *radius, rho_tube_hi_, tube_lo_.data(), tube_hi_.data(),
                      tube_lower->data(), tube_upper->data());
  } else {
    integrator_.step(predictor_, t, dt_, lo_, hi_);
    norms_.advance(t, dt_, rho_hi_, rho_tube_hi_);
  }
  intersect(frame_, norms_, lo_, hi_, rho_hi_, scratch_);
  enclose_grid_time(k + 1);  // (narrow(k + 1) needs this R(t_k+1) again)
  rotate_box<false>(frame_, mid_, radius_, rho_hi_, lo_.data(), hi_.data(), z_lower.data(),
                    z_upper.data());
}

void RotatingRun::narrow(Eigen::Index k, const Eigen::VectorXd& z_lower, const Eigen::VectorXd& z_upper) {
  // The norms are those of z as much as of w (R(t) is orthogonal); the box of w = R(t_k)^T z
  // by Lemma 1 around the box's centre, R(t_k)^T within radius^T of mid^T.
  norms_.norms_of_box(z_lower, z_upper, scratch_);
  rho_hi_ = rho_hi_.cwiseMin(scratch_);
  if (enclosed_at_ != k) enclose_grid_time(k);
  rotate_box<true>(frame_, mid_, radius_, rho_hi_, z_lower.data(), z_upper.data(), sub_lo_.data(),
                   sub_hi_.data());
  lo_ = lo_.cwiseMax(sub_lo_);
  hi_ = hi_.cwiseMin(sub_hi_);
}

Trajectory integrate_rotating(const MetzlerTransform& transform, const UncertainDynamics& dynamics,
                              const Eigen::MatrixXd& B, const InputBounds& input,
                              Aggregation aggregation, const CoordinateError* error,
                              Integrator& box_integrator, const Box& z0, double dt,
                              Eigen::Index steps, RunMemos* memos) {
  RotatingRun run(transform, dynamics, B, input, aggregation, error, box_integrator, z0, dt, steps,
                  memos);
  const Eigen::Index n = z0.size();
  Trajectory out;
  out.lower.resize(steps + 1, n);
  out.upper.resize(steps + 1, n);
  const bool tubes = box_integrator.encloses_steps();
  if (tubes) {
    out.tube_lower.emplace(steps, n);
    out.tube_upper.emplace(steps, n);
  }
  out.lower.row(0) = z0.lower.transpose();
  out.upper.row(0) = z0.upper.transpose();
  Eigen::VectorXd z_lo(n), z_hi(n), tube_lo(n), tube_hi(n);
  for (Eigen::Index k = 0; k < steps; ++k) {
    run.step(k, z_lo, z_hi, tubes ? &tube_lo : nullptr, tubes ? &tube_hi : nullptr);
    if (tubes) {
      out.tube_lower->row(k) = tube_lo.transpose();
      out.tube_upper->row(k) = tube_hi.transpose();
    }
    out.lower.row(k + 1) = z_lo.transpose();
    out.upper.row(k + 1) = z_hi.transpose();
  }
  return out;
}

}  // namespace lpvbox::detail
