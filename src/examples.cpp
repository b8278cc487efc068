#include <lpvbox/examples.hpp>

namespace lpvbox::examples {

LpvSystem motivating_example() {
  // theta in [0.5, 1.5]: A(theta) = -theta = -1.5 + lambda * 1 with lambda in [0, 1].
  auto dynamics = UncertainDynamics::polytope(Eigen::MatrixXd::Constant(1, 1, -1.5),
                                              {Eigen::MatrixXd::Zero(1, 1),
                                               Eigen::MatrixXd::Constant(1, 1, 1.0)});
  LpvSystem system(std::move(dynamics), Eigen::MatrixXd::Identity(1, 1),
                   InputBounds::constant(Eigen::VectorXd::Constant(1, -0.1),
                                         Eigen::VectorXd::Constant(1, 0.1)),
                   Box(Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, 1.1)));
  system.name = "motivating-example";
  system.state_names = {"x"};
  system.horizon = 10.0;
  system.dt = 0.01;
  return system;
}

}  // namespace lpvbox::examples
