// The Lyapunov bound of the lateral rate form (lateral_lyapunov.hpp): certified rates against a
// hand-computed case, the bound against exact trajectories of switched systems, and its effect
// in predict_lateral for a vehicle braking to a low speed.

#include <lpvbox/highway/prediction/lateral_lyapunov.hpp>
#include <lpvbox/highway/prediction/lateral_model.hpp>

#include "../snapshot_builders.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <random>

namespace lpvbox::highway {
namespace {

LateralLyapunov form_of(const Eigen::Matrix2d& P) {
  LateralLyapunov form;
  form.P = P;
  form.input_gain = std::sqrt(P(0, 0)) * (1.0 + 1e-15);
  const Eigen::Matrix2d inverse = P.inverse();
  form.radius << std::sqrt(inverse(0, 0)) * (1.0 + 1e-15), std::sqrt(inverse(1, 1)) * (1.0 + 1e-15);
  return form;
}

Eigen::Matrix2d rate_matrix(double k, double c) {
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -k, -c;
  return A;
}

TEST(LateralLyapunov, CertifiedDecayOfAHandComputedCase) {
  // k = 1, c = 2 (double pole at -1) and P = [[3, 1], [1, 1]]: A^T P + P A = -2 I by hand, so
  // the best alpha is 2 / lambda_max(P) = 2 / (2 + sqrt 2) = 2 - sqrt 2.
  const LateralLyapunov form = form_of((Eigen::Matrix2d() << 3.0, 1.0, 1.0, 1.0).finished());
  const double alpha = certified_decay(form, {1.0, 1.0}, {2.0, 2.0});
  EXPECT_LE(alpha, 2.0 - std::sqrt(2.0));
  EXPECT_GT(alpha, 2.0 - std::sqrt(2.0) - 1e-7);
  // A vertex with c < 0 (an unstable system): no decay, a negative rate.
  EXPECT_LT(certified_decay(form, {1.0, 1.0}, {-1.0, 2.0}), 0.0);
}

TEST(LateralLyapunov, CertifiedDecayHoldsInsideTheParameterBox) {
  // The certificate is checked at the vertices; the inequality must hold at every (k, c) inside.
  const ThetaBox theta;
  for (const double rho : {0.0, 1.0, 2.0, 3.0}) {
    const LateralLyapunov& form = lateral_lyapunov(theta, rho);
    const Bounds c{theta.theta5[0] - rho, theta.theta5[1] + rho};
    const double alpha = certified_decay(form, theta.theta4_theta5, c);
    ASSERT_TRUE(std::isfinite(alpha)) << rho;
    EXPECT_GT(alpha, 0.0) << rho;  // a common P decays up to rho = 3 (docs/highway.md)
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int draw = 0; draw < 200; ++draw) {
      const double k =
          theta.theta4_theta5[0] + unit(rng) * (theta.theta4_theta5[1] - theta.theta4_theta5[0]);
      const double cv = c[0] + unit(rng) * (c[1] - c[0]);
      const Eigen::Matrix2d A = rate_matrix(k, cv);
      const Eigen::Matrix2d M = A.transpose() * form.P + form.P * A + alpha * form.P;
      EXPECT_LE(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(M).eigenvalues().maxCoeff(), 1e-12);
    }
  }
}

TEST(LateralLyapunov, LevelAfterIsTheComparisonSolution) {
  // W' = -(alpha / 2) W + g from W(0) = w0: w0 e^{-alpha t / 2} + (2 g / alpha)(1 - e^{-alpha t /
  // 2}).
  const double w = level_after(3.0, 2.0, 1.0, {1.0, 1.0});
  const double exact = 3.0 * std::exp(-1.0) + (1.0 - std::exp(-1.0));
  EXPECT_GE(w, exact);
  EXPECT_NEAR(w, exact, 1e-11);
  EXPECT_GE(level_after(1.0, 0.0, 0.5, {2.0, 2.0}), 2.0);  // alpha = 0: w0 + g t
  EXPECT_NEAR(level_after(1.0, 0.0, 0.5, {2.0, 2.0}), 2.0, 1e-11);
  // Growth (alpha < 0): 1 e^{1} + 1 (e^{1} - 1) / 1 at alpha = -2, t = 1.
  EXPECT_NEAR(level_after(1.0, -2.0, 1.0, {1.0, 1.0}), 2.0 * std::exp(1.0) - 1.0, 1e-10);
  // Over a time interval, the larger end: from below the limit 2 g / alpha = 1 it rises.
  EXPECT_GE(level_after(0.0, 2.0, 1.0, {0.5, 1.0}), 1.0 - std::exp(-1.0));
  EXPECT_EQ(level_after(INFINITY, 2.0, 1.0, {1.0, 1.0}), INFINITY);
  EXPECT_EQ(level_after(1.0, -INFINITY, 1.0, {1.0, 1.0}), INFINITY);
}

TEST(LateralLyapunov, LevelOfABoxIsItsLargestVertex) {
  const LateralLyapunov form = form_of(Eigen::Matrix2d::Identity());
  const Box box(Eigen::Vector2d(1.0, -3.0), Eigen::Vector2d(2.0, 1.0));
  EXPECT_GE(level_of(form, box), std::sqrt(13.0));
  EXPECT_NEAR(level_of(form, box), std::sqrt(13.0), 1e-14);
}

TEST(LateralLyapunov, BoundsExactTrajectoriesOfTheSwitchedRateForm) {
  // Piecewise-constant parameters at the box's vertices and inputs at +-omega, switched at
  // random every 0.1 s, stepped exactly by the exponential of the augmented matrix: V^(1/2)
  // stays below the comparison bound, and |e_j| below W sqrt((P^-1)_jj).
  const ThetaBox theta;
  const double omega = 0.5, h = 0.1;
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> coin(0, 1);
  for (const double rho : {0.0, 2.0, 3.5}) {
    const LateralLyapunov& form = lateral_lyapunov(theta, std::min(rho, 4.0));
    const Bounds c{theta.theta5[0] - rho, theta.theta5[1] + rho};
    const double alpha = certified_decay(form, theta.theta4_theta5, c);
    for (int run = 0; run < 40; ++run) {
      Eigen::Vector2d e(run % 2 == 0 ? 0.0 : 4.0, run % 4 < 2 ? 0.0 : -3.0);
      double w = level_of(form, Box(e, e));
      double largest = 0.0;
      for (int piece = 0; piece < 40; ++piece) {
        const double k = theta.theta4_theta5[static_cast<std::size_t>(coin(rng))];
        const double cv = c[static_cast<std::size_t>(coin(rng))];
        const double d = coin(rng) == 0 ? -omega : omega;
        Eigen::Matrix3d augmented = Eigen::Matrix3d::Zero();
        augmented.topLeftCorner<2, 2>() = rate_matrix(k, cv);
        augmented(0, 2) = d;
        const Eigen::Matrix3d step = (augmented * h).exp();
        e = step.topLeftCorner<2, 2>() * e + step.topRightCorner<2, 1>();
        w = level_after(w, alpha, form.input_gain * omega, {h, h});
        const double v = std::sqrt(e.dot(form.P * e));
        largest = std::max(largest, v / w);
        ASSERT_LE(v, w * (1.0 + 1e-9)) << rho << " " << run << " " << piece;
        ASSERT_LE(std::abs(e(0)), w * form.radius(0) * (1.0 + 1e-9));
        ASSERT_LE(std::abs(e(1)), w * form.radius(1) * (1.0 + 1e-9));
      }
      EXPECT_GT(largest, 0.05);  // the trajectories reach a fair part of the bound
    }
  }
}

TEST(LateralLyapunov, BrakingVehicleKeepsABoundedLateralBox) {
  // A vehicle on the centre of lane 1, heading 0, no lane changes, whose speed box widens from
  // [20, 20] to [3, 20] over 3 s (the longitudinal prediction of a driver braking at the clip
  // in D's dense start). Before this bound its lateral box reached hundreds of metres. With
  // rho = 6 / v <= 2 the common P certifies a positive rate, and the steady-state bound of
  // |y - y_L| is below 0.7 m (an independent grid search over P gives 0.63 m at rho = 2), as
  // the lane's half width minus the vehicle's is 1 m.
  const ObservedVehicle vehicle = testing::on_lane(1, 1, 0.0, 20.0);
  HighwayPredictionOptions options;
  options.horizon = 3.0;
  const Eigen::Index steps = 45;
  LongitudinalTrack own;
  for (Eigen::Index k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * options.dt;
    own.v.push_back({std::max(20.0 - 6.0 * t, 3.0), 20.0});
    own.x.push_back({0.0, 20.0 * t});
  }
  for (Eigen::Index k = 0; k < steps; ++k) {
    own.v_tube.push_back({own.v[static_cast<std::size_t>(k + 1)][0], 20.0});
    own.x_tube.push_back({0.0, own.x[static_cast<std::size_t>(k + 1)][1]});
  }
  const LateralTrack track = predict_lateral(vehicle, own, 3, 4.0, {}, options);
  ASSERT_EQ(track.y.size(), static_cast<std::size_t>(steps + 1));
  for (std::size_t k = 0; k < track.y.size(); ++k) {
    EXPECT_GE(track.y[k][0], 4.0 - 0.7) << k;
    EXPECT_LE(track.y[k][1], 4.0 + 0.7) << k;
    EXPECT_LE(track.y[k][0], 4.0);
    EXPECT_GE(track.y[k][1], 4.0);
  }
}

}  // namespace
}  // namespace lpvbox::highway

namespace lpvbox::highway {
namespace {

/// The track of a vehicle whose speed box is [max(11.6 - 6 t, 0), 23.6] over 3 s (D40's braking
/// chains): the lower bound is below lateral_min_speed = 1 m/s from t = 1.77 s on.
LongitudinalTrack braking_to_standstill(double dt) {
  LongitudinalTrack own;
  const auto lower = [](double t) { return std::max(11.6 - 6.0 * t, 0.0); };
  for (int k = 0; k <= 45; ++k) {
    own.v.push_back({lower(k * dt), 23.6});
    own.x.push_back({0.0, 23.6 * k * dt});
  }
  for (int k = 0; k < 45; ++k) {
    own.v_tube.push_back({lower((k + 1) * dt), 23.6});
    own.x_tube.push_back({0.0, 23.6 * (k + 1) * dt});
  }
  return own;
}

TEST(LateralSlowBranch, AVehicleThatMayStopLeavesTheLaneAtMostAtItsOwnSpeed) {
  HighwayPredictionOptions options;
  options.horizon = 3.0;
  const ObservedVehicle vehicle = testing::on_lane(1, 1, 0.0, 11.6, 20.0);
  const LateralTrack track =
      predict_lateral(vehicle, braking_to_standstill(options.dt), 3, 4.0, {}, options);
  // Contains the worst kinematic trajectory: on the lane centre until its speed may reach
  // 1 m/s (t = 1.77 s, braking at 6 m/s^2 from 11.6), then sideways at its full speed (heading
  // +-pi/2) and the disturbance: braking to 0 at 1.933 s, then accelerating at 6 m/s^2:
  // |y - 4| = integral of v + 0.5 (t - 1.767): at 3 s, 0.08 + 3 (1.067)^2 + 0.62 = 4.11 m.
  const double t1 = (11.6 - 1.0) / 6.0, t2 = 11.6 / 6.0;
  const auto reach = [&](double t) {
    if (t <= t1) return 0.0;
    const double braking = t <= t2 ? 1.0 * (t - t1) - 3.0 * (t - t1) * (t - t1)
                                   : 1.0 * (t2 - t1) - 3.0 * (t2 - t1) * (t2 - t1);
    const double again = t <= t2 ? 0.0 : 3.0 * (t - t2) * (t - t2);
    return braking + again + 0.5 * (t - t1);
  };
  for (std::size_t k = 0; k < track.y.size(); ++k) {
    const double r = reach(static_cast<double>(k) * options.dt);
    EXPECT_LE(track.y[k][0], 4.0 - r) << k;
    EXPECT_GE(track.y[k][1], 4.0 + r) << k;
  }
  EXPECT_NEAR(reach(3.0), 4.11, 0.01);
  // Where the old rule bounded every trajectory by the tube's top speed from 1.77 s on
  // (2 x 24.1 m/s x 1.23 s = 59 m at 3 s), the slow branch's speed is at most
  // 1 + 6 (dt + elapsed): within 2 (1.97 x 1.3 + 3 x 1.3^2) = 15.3 m of the lane's box.
  EXPECT_LT(track.y.back()[1] - track.y.back()[0], 25.0);
  EXPECT_TRUE(std::isfinite(track.y.back()[0]) && std::isfinite(track.y.back()[1]));
}

TEST(LateralSlowBranch, WithoutAnAccelerationBoundTheKinematicBoundTakesOverAtTheFirstDrop) {
  // The spec's form alone (no rate form, no saturation): once the speed box reaches below
  // lateral_min_speed the trajectories are bounded by |y'| <= v_top + omega_y = 24.1 m/s only;
  // every row stays finite and holds the worst trajectory of the test above.
  HighwayPredictionOptions options;
  options.horizon = 3.0;
  options.max_acceleration = INFINITY;
  const ObservedVehicle vehicle = testing::on_lane(1, 1, 0.0, 11.6, 20.0);
  const LateralTrack track =
      predict_lateral(vehicle, braking_to_standstill(options.dt), 3, 4.0, {}, options);
  for (std::size_t k = 0; k < track.y.size(); ++k) {
    ASSERT_TRUE(std::isfinite(track.y[k][0]) && std::isfinite(track.y[k][1])) << k;
    ASSERT_LE(track.y[k][0], track.y[k][1]) << k;
  }
  EXPECT_LT(track.y.back()[0], 4.0 - 4.11);
  EXPECT_GT(track.y.back()[1], 4.0 + 4.11);
}

}  // namespace
}  // namespace lpvbox::highway
