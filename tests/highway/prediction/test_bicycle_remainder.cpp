// Tests of src/highway/prediction/bicycle_remainder.{hpp,cpp} (issue 20): the ladder, the wider
// parameter box, the lag applied after the fact and the kinematic bound, against values worked
// out by hand.

#include <gtest/gtest.h>

#include <lpvbox/highway/prediction/longitudinal_model.hpp>

#include "highway/prediction/bicycle_remainder.hpp"

#include <cmath>
#include <numbers>

namespace lpvbox::highway::detail {
namespace {

TEST(BicycleRemainder, TheLadderHasFourRungsPerOctaveAndNeverRoundsDown) {
  EXPECT_EQ(ladder_up(0.0), 0.0);
  EXPECT_EQ(ladder_up(-1.0), 0.0);
  EXPECT_EQ(ladder_up(1.0), 1.0);
  EXPECT_EQ(ladder_up(0.25), 0.25);
  EXPECT_NEAR(ladder_up(1.1), std::pow(2.0, 0.25), 1e-15);  // 2^(1/4) = 1.189...
  EXPECT_NEAR(ladder_up(1.2), std::sqrt(2.0), 1e-15);
  EXPECT_TRUE(std::isinf(ladder_up(1e30)));
  for (double x = 1e-9; x < 1e9; x *= 1.37) {
    const double rung = ladder_up(x);
    EXPECT_GE(rung, x);
    EXPECT_LE(rung, x * 1.19);
  }
}

TEST(BicycleRemainder, TheWiderBoxScalesThetaByTheSectorFactors) {
  HighwayPredictionOptions options;  // theta5 in [4.93, 5.07], theta4 theta5 in [6.83, 9.83]
  EXPECT_EQ(widened(options, {}).theta.theta5, options.theta.theta5);  // zero: the LPV form
  const LateralRemainder r{.gain_excess = 0.5, .gain_deficit = 0.25, .cut_deficit = 0.5};
  const ThetaBox th = widened(options, r).theta;
  // theta5 times gamma in [0.5, 1]; theta4 theta5 times gamma g, g in [0.75, 1.5]; the upper
  // bounds by 1 + 1e-14 more.
  EXPECT_NEAR(th.theta5[0], 4.93 * 0.5, 1e-12);
  EXPECT_LE(th.theta5[0], 4.93 * 0.5);
  EXPECT_NEAR(th.theta5[1], 5.07, 1e-12);
  EXPECT_GT(th.theta5[1], 5.07);
  EXPECT_NEAR(th.theta4_theta5[0], 6.83 * 0.5 * 0.75, 1e-12);
  EXPECT_LE(th.theta4_theta5[0], 6.83 * 0.5 * 0.75);
  EXPECT_NEAR(th.theta4_theta5[1], 9.83 * 1.5, 1e-12);
  EXPECT_GE(th.theta4_theta5[1], 9.83 * 1.5);
}

TEST(BicycleRemainder, TheLagLowersOnlyTheLowerXBoundsByItsIntegral) {
  LongitudinalTrack track;
  track.x = {{0.0, 0.0}, {1.0, 2.0}, {2.0, 4.0}, {3.0, 6.0}};
  track.v = {{15.0, 15.0}, {15.0, 15.0}, {15.0, 15.0}, {15.0, 15.0}};
  track.x_tube = {{0.0, 2.0}, {1.0, 4.0}, {2.0, 6.0}};
  track.v_tube = track.v;
  track.v_tube.pop_back();
  const double dt = 0.5;
  apply_lag(track, {1.0, 2.0, 4.0}, dt);
  // L(t_k) = sum of lag dt: 0, 0.5, 1.5, 3.5; the tube of step k takes L(t_k+1).
  EXPECT_EQ(track.x[0][0], 0.0);  // no lag yet
  EXPECT_NEAR(track.x[1][0], 0.5, 1e-12);
  EXPECT_NEAR(track.x[2][0], 0.5, 1e-12);
  EXPECT_NEAR(track.x[3][0], -0.5, 1e-12);
  EXPECT_NEAR(track.x_tube[0][0], -0.5, 1e-12);
  EXPECT_NEAR(track.x_tube[2][0], -1.5, 1e-12);
  EXPECT_EQ(track.x[3][1], 6.0);  // upper bounds untouched: x' = v cos psi <= v
  EXPECT_LE(track.x[2][0], 0.5);  // rounded outward
}

TEST(BicycleRemainder, TheKinematicBoundGrowsAtTheTopSpeedAndTurnsBackAtAQuarterTurn) {
  LongitudinalTrack own;
  own.x.assign(4, {0.0, 0.0});
  own.v.assign(4, {10.0, 12.0});
  own.x_tube.assign(3, {0.0, 0.0});
  own.v_tube.assign(3, {10.0, 12.0});
  ObservedVehicle vehicle;
  vehicle.state = {0.0, 4.0, 11.0, 0.1};
  HighwayPredictionOptions options;  // a_max 6, dt 1/15, omega_y 0.5
  const KinematicRows rows = kinematic_rows(own, vehicle, options);
  // Top speed on a step: 12 + 6 / 15 = 12.4 m/s; y grows by (12.4 + 0.5) / 15 per step.
  const double grow = (12.4 + 0.5) / 15.0;
  EXPECT_NEAR(rows.y[3][1] - 4.0, 3.0 * grow, 1e-9);
  EXPECT_NEAR(4.0 - rows.y[3][0], 3.0 * grow, 1e-9);
  EXPECT_GE(rows.y[3][1] - 4.0, 3.0 * grow);
  EXPECT_NEAR(rows.heading[2][1], std::numbers::pi / 2.0, 1e-12);
  EXPECT_EQ(rows.heading[0][0], 0.1);
  EXPECT_NEAR(rows.lag_rate[0], 12.4, 1e-9);  // 1 - cos psi <= 1 for |psi| <= pi/2
}

}  // namespace
}  // namespace lpvbox::highway::detail
