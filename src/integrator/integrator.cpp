#include <lpvbox/errors.hpp>
#include <lpvbox/integrator/integrator.hpp>

namespace lpvbox {

void Integrator::step_enclosed(const IntervalPredictor&, double, double, Eigen::Ref<Eigen::VectorXd>,
                               Eigen::Ref<Eigen::VectorXd>, Eigen::Ref<Eigen::VectorXd>,
                               Eigen::Ref<Eigen::VectorXd>) {
  // Callers ask encloses_steps() first.
  LPVBOX_DEMAND(encloses_steps());
  LPVBOX_DEMAND(false);  // an integrator that encloses steps overrides this
}

}  // namespace lpvbox
