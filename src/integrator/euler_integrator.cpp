#include <lpvbox/errors.hpp>
#include <lpvbox/integrator/euler_integrator.hpp>

#include "../numerical_checks.hpp"

namespace lpvbox {

EulerIntegrator::EulerIntegrator(Eigen::Index dimension)
    : lower_rate_(dimension), upper_rate_(dimension) {}

void EulerIntegrator::step(const IntervalPredictor& predictor, double t, double dt,
                           Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper) {
  LPVBOX_DEMAND(lower.size() == lower_rate_.size() && upper.size() == upper_rate_.size());
  predictor.derivative(t, lower, upper, lower_rate_, upper_rate_);
  lower += dt * lower_rate_;
  upper += dt * upper_rate_;
  // Never an inverted or non-finite box (issue 24): explicit Euler is unstable at large steps.
  if (!detail::is_ordered(lower, upper) || !lower.allFinite() || !upper.allFinite()) {
    const bool finite = lower.allFinite() && upper.allFinite();
    detail::throw_euler_failure(predictor, t, dt, /*inverted=*/finite);
  }
}

}  // namespace lpvbox
