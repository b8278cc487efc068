// exact_trajectory: against closed-form solutions derived by hand.

#include <lpvbox/validation/exact_trajectory.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace lpvbox::validation {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd scalar(double v) { return MatrixXd::Constant(1, 1, v); }
VectorXd vec(std::initializer_list<double> values) {
  VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (const double x : values) v(i++) = x;
  return v;
}

/// dx/dt = A(theta) x + d, x scalar, with input bounds `input` (the dynamics stored in the
/// system do not matter: the scenario says which A holds).
LpvSystem scalar_system(InputBounds input, VectorXd center = {}) {
  return LpvSystem(UncertainDynamics::polytope(scalar(-1.0), {scalar(0.0)}), MatrixXd(),
                   std::move(input), Box(vec({0.0}), vec({1.0})), std::move(center));
}

/// x(t) = d/theta + (x0 - d/theta) e^{-theta t}: dx/dt = -theta x + d with constant d.
double scalar_constant_input(double theta, double d, double x0, double t) {
  return d / theta + (x0 - d / theta) * std::exp(-theta * t);
}

TEST(ExactTrajectory, ScalarDecayWithConstantInput) {
  const double theta = 0.7, d = 0.3, x0 = 1.25;
  const LpvSystem system = scalar_system(InputBounds::constant(vec({-0.5}), vec({d})));
  const SwitchingScenario scenario{{}, {Mode{scalar(-theta), vec({1.0})}}};  // d at the upper bound
  const std::vector<double> times{0.0, 0.1, 0.5, 1.0, 1.0, 3.7, 10.0};
  const TimeSeries x = exact_trajectory(system, scenario, vec({x0}), times);
  ASSERT_EQ(x.rows(), 7);
  for (std::size_t r = 0; r < times.size(); ++r) {
    EXPECT_NEAR(x(static_cast<Eigen::Index>(r), 0), scalar_constant_input(theta, d, x0, times[r]),
                1e-15)
        << "t = " << times[r];
  }
}

TEST(ExactTrajectory, InputWeightInterpolatesBetweenTheBounds) {
  // w = 0.25 between -0.5 and 0.3: d = 0.75 (-0.5) + 0.25 (0.3) = -0.3.
  const LpvSystem system = scalar_system(InputBounds::constant(vec({-0.5}), vec({0.3})));
  const SwitchingScenario scenario{{}, {Mode{scalar(-2.0), vec({0.25})}}};
  const TimeSeries x = exact_trajectory(system, scenario, vec({0.4}), {1.3});
  EXPECT_NEAR(x(0, 0), scalar_constant_input(2.0, -0.3, 0.4, 1.3), 1e-15);
}

TEST(ExactTrajectory, SwitchOfParameterAndInputAtT1) {
  // theta = 0.5, d = upper = 0.1 on [0, t1); theta = 1.5, d = lower = -0.1 after.
  const double t1 = 0.8, x0 = 1.1;
  const LpvSystem system = scalar_system(InputBounds::constant(vec({-0.1}), vec({0.1})));
  const SwitchingScenario scenario{
      {t1}, {Mode{scalar(-0.5), vec({1.0})}, Mode{scalar(-1.5), vec({0.0})}}};
  const std::vector<double> times{0.3, t1, 1.0, 2.5};
  const TimeSeries x = exact_trajectory(system, scenario, vec({x0}), times);
  const double at_t1 = scalar_constant_input(0.5, 0.1, x0, t1);
  EXPECT_NEAR(x(0, 0), scalar_constant_input(0.5, 0.1, x0, 0.3), 1e-15);
  EXPECT_NEAR(x(1, 0), at_t1, 1e-15);
  EXPECT_NEAR(x(2, 0), scalar_constant_input(1.5, -0.1, at_t1, 1.0 - t1), 1e-15);
  EXPECT_NEAR(x(3, 0), scalar_constant_input(1.5, -0.1, at_t1, 2.5 - t1), 1e-15);
}

TEST(ExactTrajectory, SwitchBetweenQueriesIsHonoured) {
  // The switch at 0.45 lies strictly between the queries 0.4 and 0.5.
  const LpvSystem system = scalar_system(InputBounds::constant(vec({0.0}), vec({0.0})));
  const SwitchingScenario scenario{
      {0.45}, {Mode{scalar(-1.0), vec({0.0})}, Mode{scalar(-3.0), vec({0.0})}}};
  const TimeSeries x = exact_trajectory(system, scenario, vec({2.0}), {0.4, 0.5});
  EXPECT_NEAR(x(0, 0), 2.0 * std::exp(-0.4), 1e-15);
  EXPECT_NEAR(x(1, 0), 2.0 * std::exp(-0.45) * std::exp(-3.0 * 0.05), 1e-15);
}

TEST(ExactTrajectory, RampOfTheInputBound) {
  // Upper bound d(t) = r t on [0, T1], then held at r T1 (InputBounds holds the last sample);
  // the lower bound is 0 throughout. With w = 1, dx/dt = -a x + r t:
  //   x(t) = r t / a - r / a^2 + (x0 + r / a^2) e^{-a t}   for t <= T1,
  // then the constant-input solution from x(T1) with d = r T1.
  const double a = 1.3, r = 0.6, T1 = 1.2, x0 = -0.4;
  const LpvSystem system = scalar_system(InputBounds::piecewise_linear(
      {0.0, T1}, {vec({0.0}), vec({0.0})}, {vec({0.0}), vec({r * T1})}));
  const SwitchingScenario scenario{{}, {Mode{scalar(-a), vec({1.0})}}};
  const auto ramp = [&](double t) {
    return r * t / a - r / (a * a) + (x0 + r / (a * a)) * std::exp(-a * t);
  };
  const std::vector<double> times{0.25, 0.9, T1, 2.0, 4.0};
  const TimeSeries x = exact_trajectory(system, scenario, vec({x0}), times);
  EXPECT_NEAR(x(0, 0), ramp(0.25), 1e-15);
  EXPECT_NEAR(x(1, 0), ramp(0.9), 1e-15);
  EXPECT_NEAR(x(2, 0), ramp(T1), 1e-15);
  EXPECT_NEAR(x(3, 0), scalar_constant_input(a, r * T1, ramp(T1), 2.0 - T1), 1e-15);
  EXPECT_NEAR(x(4, 0), scalar_constant_input(a, r * T1, ramp(T1), 4.0 - T1), 1e-15);
}

TEST(ExactTrajectory, RampsOnSeveralSegmentsFollowTheLowerBound) {
  // Lower bound through (0, 1), (0.5, 0), (1.5, 0): d = 1 - 2t on [0, 0.5], then 0; w = 0.
  // dx/dt = -x + 1 - 2t: x(t) = 3 - 2t + (x0 - 3) e^{-t} on [0, 0.5]; then x e^{-(t - 0.5)}.
  const double x0 = 0.2;
  const LpvSystem system = scalar_system(InputBounds::piecewise_linear(
      {0.0, 0.5, 1.5}, {vec({1.0}), vec({0.0}), vec({0.0})}, {vec({2.0}), vec({2.0}), vec({2.0})}));
  const SwitchingScenario scenario{{}, {Mode{scalar(-1.0), vec({0.0})}}};
  const auto first = [&](double t) { return 3.0 - 2.0 * t + (x0 - 3.0) * std::exp(-t); };
  const TimeSeries x = exact_trajectory(system, scenario, vec({x0}), {0.3, 1.0, 2.0});
  EXPECT_NEAR(x(0, 0), first(0.3), 1e-15);
  EXPECT_NEAR(x(1, 0), first(0.5) * std::exp(-0.5), 1e-15);
  EXPECT_NEAR(x(2, 0), first(0.5) * std::exp(-1.5), 1e-15);
}

TEST(ExactTrajectory, RotationWithDecayAndCentre) {
  // dx/dt = A (x - c) + B d with A = [[a, -w], [w, a]]: with y = x - c,
  //   y(t) = e^{At} y0 + A^{-1} (e^{At} - I) B d,  e^{At} = e^{at} [[cos wt, -sin wt], [sin wt, cos
  //   wt]], A^{-1} = [[a, w], [-w, a]] / (a^2 + w^2).
  const double a = -0.4, w = 2.5;
  MatrixXd A(2, 2);
  A << a, -w, w, a;
  MatrixXd B(2, 1);
  B << 1.0, -0.5;
  const VectorXd center = vec({0.3, -0.2});
  const VectorXd x0 = vec({1.0, 0.5});
  const double d = 0.8;
  const LpvSystem system(UncertainDynamics::polytope(A, {MatrixXd::Zero(2, 2)}), B,
                         InputBounds::constant(vec({d}), vec({d})),
                         Box(vec({0.0, 0.0}), vec({1.0, 1.0})), center);
  const SwitchingScenario scenario{{}, {Mode{A, vec({0.0})}}};
  const auto closed_form = [&](double t) {
    MatrixXd E(2, 2);
    E << std::cos(w * t), -std::sin(w * t), std::sin(w * t), std::cos(w * t);
    E *= std::exp(a * t);
    MatrixXd A_inverse(2, 2);
    A_inverse << a, w, -w, a;
    A_inverse /= a * a + w * w;
    const VectorXd y = E * (x0 - center) + A_inverse * (E - MatrixXd::Identity(2, 2)) * B * d;
    return VectorXd(y + center);
  };
  const std::vector<double> times{0.1, 0.77, 2.0, 5.0};
  const TimeSeries x = exact_trajectory(system, scenario, x0, times);
  for (std::size_t r = 0; r < times.size(); ++r) {
    const VectorXd expected = closed_form(times[r]);
    for (Eigen::Index i = 0; i < 2; ++i) {
      EXPECT_NEAR(x(static_cast<Eigen::Index>(r), i), expected(i), 1e-14)
          << "t = " << times[r] << ", state " << i;
    }
  }
}

TEST(ExactTrajectory, ThousandsOfPiecesStayWithinTheValidationTolerance) {
  // validate's tolerance (1e-12 relative) must cover the truth's own rounding over a long grid:
  // 4001 query times, a ramp of the input and a switch, against the closed forms.
  const double theta1 = 0.5, theta2 = 1.5, x0 = 1.1, t1 = 4.321;
  const LpvSystem system = scalar_system(InputBounds::constant(vec({-0.1}), vec({0.1})));
  const SwitchingScenario scenario{
      {t1}, {Mode{scalar(-theta1), vec({1.0})}, Mode{scalar(-theta2), vec({0.0})}}};
  std::vector<double> times;
  for (int k = 0; k <= 4000; ++k) times.push_back(0.0025 * k);
  const TimeSeries x = exact_trajectory(system, scenario, vec({x0}), times);
  const double at_t1 = scalar_constant_input(theta1, 0.1, x0, t1);
  double worst = 0.0;
  for (std::size_t r = 0; r < times.size(); ++r) {
    const double t = times[r];
    const double expected = t <= t1 ? scalar_constant_input(theta1, 0.1, x0, t)
                                    : scalar_constant_input(theta2, -0.1, at_t1, t - t1);
    worst = std::max(worst, std::abs(x(static_cast<Eigen::Index>(r), 0) - expected));
  }
  EXPECT_LT(worst, 1e-13);
}

TEST(ExactTrajectory, AffineInputStepOfZeroLengthIsTheIdentity) {
  const VectorXd y = vec({0.5, -2.0});
  const VectorXd out = exact_affine_input_step(MatrixXd::Identity(2, 2), MatrixXd::Identity(2, 2),
                                               y, vec({1.0, 1.0}), vec({1.0, 1.0}), 0.0);
  EXPECT_EQ(out, y);
}

TEST(ExactTrajectory, AffineInputStepMatchesTheClosedFormOfARamp) {
  // dy/dt = -2 y + (1 + 3 s), y(0) = 0.5: y(h) = (1/2 - 3/4) + 3h/2 + (0.5 - 1/2 + 3/4) e^{-2h}.
  const double h = 0.37;
  const VectorXd out =
      exact_affine_input_step(scalar(-2.0), scalar(1.0), vec({0.5}), vec({1.0}), vec({3.0}), h);
  EXPECT_NEAR(out(0), -0.25 + 1.5 * h + 0.75 * std::exp(-2.0 * h), 1e-15);
}

}  // namespace
}  // namespace lpvbox::validation
