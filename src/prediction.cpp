#include <lpvbox/errors.hpp>
#include <lpvbox/integrator/euler_integrator.hpp>
#include <lpvbox/interval/interval_arithmetic.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/predictor/naive_predictor.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

namespace lpvbox {
namespace {

constexpr double max_steps = 1e8;  // (K+1) x n x 2 doubles must fit in memory

std::unique_ptr<Integrator> make_integrator(IntegratorKind kind, Eigen::Index n) {
  switch (kind) {
    case IntegratorKind::euler: return std::make_unique<EulerIntegrator>(n);
  }
  LPVBOX_DEMAND(false);
}

/// Runs `predictor` from z0 and stores every step in the rows of `lower`, `upper`.
void integrate(const IntervalPredictor& predictor, Integrator& integrator, const Box& z0, double dt,
               Eigen::Index steps, TimeSeries& lower, TimeSeries& upper) {
  const Eigen::Index n = z0.size();
  lower.resize(steps + 1, n);
  upper.resize(steps + 1, n);
  Eigen::VectorXd lo = z0.lower, hi = z0.upper;
  lower.row(0) = lo.transpose();
  upper.row(0) = hi.transpose();
  for (Eigen::Index k = 0; k < steps; ++k) {
    integrator.step(predictor, static_cast<double>(k) * dt, dt, lo, hi);
    lower.row(k + 1) = lo.transpose();
    upper.row(k + 1) = hi.transpose();
  }
}

}  // namespace

std::string_view to_string(Method method) {
  switch (method) {
    case Method::novel: return "novel";
    case Method::naive: return "naive";
  }
  return "unknown";
}

std::string_view to_string(IntegratorKind integrator) {
  switch (integrator) {
    case IntegratorKind::euler: return "euler";
  }
  return "unknown";
}

Eigen::Index Prediction::index_at(double time) const {
  LPVBOX_DEMAND(t.size() > 0 && dt > 0.0);
  const double k = std::round(time / dt);
  return static_cast<Eigen::Index>(std::clamp(k, 0.0, static_cast<double>(steps())));
}

Eigen::Index step_count(double horizon, double dt) {
  if (!std::isfinite(dt) || dt <= 0.0) {
    throw InputError("dt: expected a number > 0, got " + std::to_string(dt));
  }
  if (!std::isfinite(horizon) || horizon <= 0.0) {
    throw InputError("horizon: expected a number > 0, got " + std::to_string(horizon));
  }
  const double steps = std::ceil(horizon / dt * (1.0 - 1e-9));
  if (steps > max_steps) {
    throw InputError("horizon / dt: expected at most " + std::to_string(max_steps) +
                     " steps, got " + std::to_string(steps) + " (increase dt or shorten the horizon)");
  }
  return static_cast<Eigen::Index>(steps);
}

Prediction predict(const LpvSystem& system, const PredictionOptions& options) {
  Prediction p;
  p.name = system.name;
  p.state_names = system.state_names;
  p.method = options.method;
  p.integrator = options.integrator;
  p.dt = options.dt.value_or(system.dt);
  const Eigen::Index steps = step_count(options.horizon.value_or(system.horizon), p.dt);
  p.t.resize(steps + 1);
  for (Eigen::Index k = 0; k <= steps; ++k) p.t(k) = static_cast<double>(k) * p.dt;

  const Eigen::Index n = system.state_dimension();
  const Eigen::VectorXd& c = system.center();
  const Box shifted_x0{system.x0().lower - c, system.x0().upper - c};  // x - x_c
  const auto integrator = make_integrator(options.integrator, n);

  if (options.method == Method::naive) {
    const NaivePredictor predictor(system.dynamics().hull(), system.B(), system.input());
    integrate(predictor, *integrator, shifted_x0, p.dt, steps, p.lower, p.upper);
  } else {
    MetzlerTransform transform = choose_metzler_transform(system.dynamics().A0(), options.transform);
    TimeSeries z_lower, z_upper;
    if (transform.changes_coordinates()) {
      // z = S^-1 (x - x_c): A0, every Delta A_i and B are transformed; the initial box by
      // eq. (Interval1), which is exact for each coordinate (mapping two corners is not).
      const UncertainDynamics dynamics = transform.apply(system.dynamics());
      const Eigen::MatrixXd B = transform.S_inverse * system.B();
      const PolytopicPredictor predictor(dynamics, B, system.input());
      integrate(predictor, *integrator, multiply(transform.S_inverse, shifted_x0), p.dt, steps,
                z_lower, z_upper);
      // Back to x - x_c by eq. (Interval1), all rows at once: x = S z.
      const Eigen::MatrixXd Sp = positive_part(transform.S), Sm = negative_part(transform.S);
      p.lower = z_lower * Sp.transpose() - z_upper * Sm.transpose();
      p.upper = z_upper * Sp.transpose() - z_lower * Sm.transpose();
    } else {
      const PolytopicPredictor predictor(system.dynamics(), system.B(), system.input());
      integrate(predictor, *integrator, shifted_x0, p.dt, steps, p.lower, p.upper);
    }
    p.transform = std::move(transform);
  }
  p.lower.rowwise() += c.transpose();
  p.upper.rowwise() += c.transpose();
  return p;
}

}  // namespace lpvbox
