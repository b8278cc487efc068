// The kinematic bicycle model and its Runge-Kutta integration against closed forms: a straight
// line at constant speed, constant acceleration (a parabola in time), a constant-curvature
// circle, and the road's lanes.

#include <gtest/gtest.h>

#include <lpvbox/highway/traffic/road.hpp>
#include <lpvbox/highway/traffic/vehicle_model.hpp>

#include <cmath>
#include <numbers>
#include <span>
#include <vector>

namespace lpvbox::highway {
namespace {

TEST(BicycleModel, DerivativeIsThePapersKinematics) {
  // x' = v cos psi, y' = v sin psi, v' = a, psi' = v / l tan beta with l = 2.5.
  const VehicleState z{3.0, -1.0, 20.0, 0.25};
  const VehicleState dz = bicycle_derivative(z, Control{1.5, 0.1});
  EXPECT_DOUBLE_EQ(dz.x, 20.0 * std::cos(0.25));
  EXPECT_DOUBLE_EQ(dz.y, 20.0 * std::sin(0.25));
  EXPECT_DOUBLE_EQ(dz.v, 1.5);
  EXPECT_DOUBLE_EQ(dz.heading, 20.0 / 2.5 * std::tan(0.1));
}

TEST(BicycleModel, StraightLineAtConstantSpeed) {
  const double psi = 0.3;
  const VehicleState start{10.0, 4.0, 22.0, psi};
  const double t = 2.0;
  const VehicleState end = integrate_constant_control(start, Control{}, t, 30);
  EXPECT_NEAR(end.x, 10.0 + 22.0 * t * std::cos(psi), 1e-12);
  EXPECT_NEAR(end.y, 4.0 + 22.0 * t * std::sin(psi), 1e-12);
  EXPECT_DOUBLE_EQ(end.v, 22.0);
  EXPECT_DOUBLE_EQ(end.heading, psi);
}

TEST(BicycleModel, ConstantAccelerationAlongTheRoad) {
  // psi = 0: x = x0 + v0 t + a t^2 / 2 (RK4 is exact on this quadratic), v = v0 + a t.
  const VehicleState start{0.0, 8.0, 20.0, 0.0};
  const double t = 1.5;
  const VehicleState end = integrate_constant_control(start, Control{-3.0, 0.0}, t, 15);
  EXPECT_NEAR(end.x, 20.0 * t - 1.5 * t * t, 1e-12);
  EXPECT_DOUBLE_EQ(end.y, 8.0);
  EXPECT_NEAR(end.v, 20.0 - 3.0 * t, 1e-12);
}

TEST(BicycleModel, ConstantCurvatureCircle) {
  // a = 0, beta fixed: omega = v tan(beta) / l, and the centre moves on a circle of radius
  // R = v / omega: x = x0 + R (sin(psi0 + omega t) - sin psi0),
  // y = y0 - R (cos(psi0 + omega t) - cos psi0).
  const double v = 15.0;
  const double beta = 0.2;
  const double psi0 = -0.4;
  const double omega = v * std::tan(beta) / 2.5;
  const double radius = v / omega;
  const VehicleState start{5.0, 2.0, v, psi0};
  const double t = 3.0;
  // 10 steps per 1/15 s, as the simulation: h = 1/150 s, omega h ~ 0.008.
  const VehicleState end = integrate_constant_control(start, Control{0.0, beta}, t, 450);
  EXPECT_NEAR(end.x, 5.0 + radius * (std::sin(psi0 + omega * t) - std::sin(psi0)), 1e-8);
  EXPECT_NEAR(end.y, 2.0 - radius * (std::cos(psi0 + omega * t) - std::cos(psi0)), 1e-8);
  EXPECT_DOUBLE_EQ(end.v, v);
  EXPECT_NEAR(end.heading, psi0 + omega * t, 1e-12);
  // A full turn returns to the start.
  const VehicleState turn =
      integrate_constant_control(start, Control{0.0, beta}, 2.0 * std::numbers::pi / omega, 2000);
  EXPECT_NEAR(turn.x, start.x, 1e-8);
  EXPECT_NEAR(turn.y, start.y, 1e-8);
}

TEST(BicycleModel, SaturationOfTheCommands) {
  const Control c = saturate(Control{-9.0, 2.0}, 10.0);
  EXPECT_DOUBLE_EQ(c.acceleration, -6.0);
  EXPECT_DOUBLE_EQ(c.steering, std::numbers::pi / 3.0);
  const Control d = saturate(Control{7.0, -1.5}, 10.0);
  EXPECT_DOUBLE_EQ(d.acceleration, 6.0);
  EXPECT_DOUBLE_EQ(d.steering, -std::numbers::pi / 3.0);
  // No reversing: braking at v = 0 becomes 0, accelerating stays.
  EXPECT_DOUBLE_EQ(saturate(Control{-2.0, 0.0}, 0.0).acceleration, 0.0);
  EXPECT_DOUBLE_EQ(saturate(Control{2.0, 0.0}, 0.0).acceleration, 2.0);
}

TEST(BicycleModel, CoupledStepKeepsAnIndependentVehicleBitForBit) {
  // Vehicle 0 depends on itself only; vehicle 1 follows it. Integrated together or alone,
  // vehicle 0 gets the same doubles.
  const Control turn{0.5, 0.05};
  const TrafficDerivative both = [&](std::span<const VehicleState> z,
                                     std::span<VehicleState> dz) {
    dz[0] = bicycle_derivative(z[0], turn);
    dz[1] = bicycle_derivative(z[1], Control{0.3 * (z[0].v - z[1].v), 0.0});
  };
  const TrafficDerivative alone = [&](std::span<const VehicleState> z,
                                      std::span<VehicleState> dz) {
    dz[0] = bicycle_derivative(z[0], turn);
  };
  std::vector<VehicleState> pair{{0.0, 0.0, 20.0, 0.0}, {-30.0, 0.0, 25.0, 0.0}};
  std::vector<VehicleState> single{pair[0]};
  for (int k = 0; k < 100; ++k) {
    runge_kutta_step(pair, both, 0.01);
    runge_kutta_step(single, alone, 0.01);
  }
  EXPECT_EQ(pair[0].x, single[0].x);
  EXPECT_EQ(pair[0].y, single[0].y);
  EXPECT_EQ(pair[0].v, single[0].v);
  EXPECT_EQ(pair[0].heading, single[0].heading);
}

TEST(Road, LanesAreFourMetresWideFromTheLeft) {
  const Road road{3};
  EXPECT_DOUBLE_EQ(Road::lane_center(0), 0.0);
  EXPECT_DOUBLE_EQ(Road::lane_center(2), 8.0);
  EXPECT_TRUE(road.has_lane(0));
  EXPECT_TRUE(road.has_lane(2));
  EXPECT_FALSE(road.has_lane(3));
  EXPECT_FALSE(road.has_lane(-1));
  EXPECT_EQ(road.lane_of(0.0), 0);
  EXPECT_EQ(road.lane_of(1.99), 0);
  EXPECT_EQ(road.lane_of(2.0), 1);  // a marking counts in the lane on its right
  EXPECT_EQ(road.lane_of(5.9), 1);
  EXPECT_EQ(road.lane_of(6.1), 2);
  EXPECT_EQ(road.lane_of(-3.0), 0);  // beyond the outer markings: the outer lanes
  EXPECT_EQ(road.lane_of(40.0), 2);
}

}  // namespace
}  // namespace lpvbox::highway
