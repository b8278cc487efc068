#include <lpvbox/errors.hpp>
#include <lpvbox/integrator/euler_integrator.hpp>

namespace lpvbox {

EulerIntegrator::EulerIntegrator(Eigen::Index dimension)
    : lower_rate_(dimension), upper_rate_(dimension) {}

void EulerIntegrator::step(const IntervalPredictor& predictor, double t, double dt,
                           Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper) {
  LPVBOX_DEMAND(lower.size() == lower_rate_.size() && upper.size() == upper_rate_.size());
  predictor.derivative(t, lower, upper, lower_rate_, upper_rate_);
  lower += dt * lower_rate_;
  upper += dt * upper_rate_;
}

}  // namespace lpvbox
