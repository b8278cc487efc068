#include <lpvbox/integrator/euler_integrator.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>

#include <gtest/gtest.h>

namespace lpvbox {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

TEST(EulerIntegrator, TwoHandIteratedStepsOfTheMotivatingExample) {
  const auto dynamics = UncertainDynamics::polytope(MatrixXd::Constant(1, 1, -1.5),
                                                    {MatrixXd::Zero(1, 1), MatrixXd::Ones(1, 1)});
  const PolytopicPredictor p(dynamics, MatrixXd::Identity(1, 1),
                             InputBounds::constant(VectorXd::Constant(1, -0.1),
                                                   VectorXd::Constant(1, 0.1)));
  EulerIntegrator euler(1);
  VectorXd lo = VectorXd::Constant(1, 1.0), hi = VectorXd::Constant(1, 1.1);
  // Step 1: rates -1.6 and -1.5 * 1.1 + 1.1 + 0.1 = -0.45.
  euler.step(p, 0.0, 0.01, lo, hi);
  EXPECT_NEAR(lo(0), 0.984, 1e-15);
  EXPECT_NEAR(hi(0), 1.0955, 1e-15);
  // Step 2: rates -1.5 * 0.984 - 0.1 = -1.576 and -0.5 * 1.0955 + 0.1 = -0.44775.
  euler.step(p, 0.01, 0.01, lo, hi);
  EXPECT_NEAR(lo(0), 0.96824, 1e-15);
  EXPECT_NEAR(hi(0), 1.0910225, 1e-15);
  EXPECT_EQ(euler.name(), "euler");
}

}  // namespace
}  // namespace lpvbox
