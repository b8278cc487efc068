// The drivers' linear controller and the ego's controller, by hand for a few configurations
// (each term on and off), and the admissible set Pi.

#include <gtest/gtest.h>

#include <lpvbox/errors.hpp>
#include <lpvbox/highway/traffic/driver.hpp>
#include <lpvbox/highway/traffic/ego_controller.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace lpvbox::highway {
namespace {

constexpr DriverParameters kTheta{0.3, 0.3, 2.0, 1.0 / 0.6, 5.0};

TEST(LinearController, NoFrontVehicleOnlySpeedTracking) {
  // a = theta1 (v0 - v) = 0.3 (25 - 20) = 1.5.
  const VehicleState self{0.0, 0.0, 20.0, 0.0};
  EXPECT_DOUBLE_EQ(linear_acceleration(kTheta, 25.0, self, nullptr), 0.3 * 5.0);
}

TEST(LinearController, FasterFarFrontVehicleLeavesBothTermsOff) {
  // v_f - v = 2 > 0 and gap 100 - (10 + 20 * 2.5) = 40 > 0: a = 1.5.
  const VehicleState self{0.0, 0.0, 20.0, 0.0};
  const VehicleState front{100.0, 0.0, 22.0, 0.0};
  EXPECT_DOUBLE_EQ(linear_acceleration(kTheta, 25.0, self, &front), 1.5);
}

TEST(LinearController, SlowerFrontVehicleTurnsOnTheSpeedTerm) {
  // theta2 min(18 - 20, 0) = -0.6; the distance term is off (gap 40 m beyond d0 + vT): 0.9.
  const VehicleState self{0.0, 0.0, 20.0, 0.0};
  const VehicleState front{100.0, 0.0, 18.0, 0.0};
  EXPECT_NEAR(linear_acceleration(kTheta, 25.0, self, &front), 1.5 - 0.6, 1e-15);
}

TEST(LinearController, CloseFrontVehicleTurnsOnTheDistanceTerm) {
  // Front faster (speed term off), gap 50 - (10 + 50) = -10: theta3 (-10) = -20; a = -18.5.
  const VehicleState self{0.0, 0.0, 20.0, 0.0};
  const VehicleState front{50.0, 0.0, 21.0, 0.0};
  EXPECT_DOUBLE_EQ(linear_acceleration(kTheta, 25.0, self, &front), 1.5 - 20.0);
  // Both terms on: front slower too; and the command is saturated at -6.
  const VehicleState slow{50.0, 0.0, 18.0, 0.0};
  EXPECT_NEAR(linear_acceleration(kTheta, 25.0, self, &slow), 1.5 - 0.6 - 20.0, 1e-14);
  EXPECT_DOUBLE_EQ(driver_control(kTheta, 25.0, self, &slow, 0.0).acceleration, -6.0);
}

TEST(LinearController, OtherThetaWeighsEachTerm) {
  const DriverParameters theta{0.2, 0.4, 1.5, 1.5, 5.0};
  // 0.2 (30 - 24) + 0.4 (20 - 24) + 1.5 (60 - (10 + 24 * 2.5)) = 1.2 - 1.6 - 15 = -15.4.
  const VehicleState self{0.0, 0.0, 24.0, 0.0};
  const VehicleState front{60.0, 4.0, 20.0, 0.0};
  EXPECT_NEAR(linear_acceleration(theta, 30.0, self, &front), -15.4, 1e-13);
}

TEST(LateralController, CascadeOnTheLaneCentre) {
  // On the centre, heading 0: nothing to correct.
  EXPECT_DOUBLE_EQ(lateral_heading_rate(1.0 / 0.6, 5.0, VehicleState{0.0, 4.0, 20.0, 0.0}, 4.0),
                   0.0);
  // y = 1 right of lane 0, v = 20: v~_y = -1/0.6, psi' = 5 asin(-1/12), beta = atan(l psi'/v).
  const VehicleState z{0.0, 1.0, 20.0, 0.0};
  const double rate = 5.0 * std::asin(-(1.0 / 0.6) / 20.0);
  EXPECT_DOUBLE_EQ(lateral_heading_rate(1.0 / 0.6, 5.0, z, 0.0), rate);
  const Control c = driver_control(kTheta, 20.0, z, nullptr, 0.0);
  EXPECT_DOUBLE_EQ(c.steering, std::atan(2.5 * rate / 20.0));
  EXPECT_DOUBLE_EQ(c.acceleration, 0.0);
  // With a heading: psi' = theta5 (asin(.) - psi).
  const VehicleState headed{0.0, 1.0, 20.0, 0.1};
  EXPECT_DOUBLE_EQ(lateral_heading_rate(1.0 / 0.6, 5.0, headed, 0.0), rate - 5.0 * 0.1);
}

TEST(LateralController, FarFromTheLaneTheRatioIsClipped) {
  // y = 30, lane 0: v~_y / v = -50 / 20 < -1, clipped: psi' = 5 (-pi / 2).
  const VehicleState z{0.0, 30.0, 20.0, 0.0};
  EXPECT_DOUBLE_EQ(lateral_heading_rate(1.0 / 0.6, 5.0, z, 0.0), -2.5 * std::numbers::pi);
  // At 5 m/s the steering atan(2.5 (-2.5 pi) / 5) = -1.32 is saturated at -pi/3.
  const VehicleState slow{0.0, 30.0, 5.0, 0.0};
  EXPECT_DOUBLE_EQ(driver_control(kTheta, 5.0, slow, nullptr, 0.0).steering,
                   -std::numbers::pi / 3.0);
}

TEST(ParameterBox, NominalInsideAndDrawsInside) {
  EXPECT_TRUE(ParameterBox::contains(kNominalTheta));
  EXPECT_FALSE(ParameterBox::contains({0.5, 0.3, 2.0, 1.0 / 0.6, 5.0}));   // theta1 > 0.45
  EXPECT_FALSE(ParameterBox::contains({0.3, 0.3, 0.9, 1.0 / 0.6, 5.0}));   // theta3 < 1
  EXPECT_FALSE(ParameterBox::contains({0.3, 0.3, 2.0, 1.0 / 0.6, 5.1}));   // theta5 > 5.07
  EXPECT_FALSE(ParameterBox::contains({0.3, 0.3, 2.0, 2.0, 5.0}));         // theta4 theta5 = 10
  EXPECT_FALSE(ParameterBox::contains({0.3, 0.3, 2.0, 1.3, 5.0}));         // 6.5 < 6.83
  std::mt19937_64 rng(42);
  double low3 = 3.0;
  double high3 = 1.0;
  for (int i = 0; i < 2000; ++i) {
    const DriverParameters theta = ParameterBox::draw(rng);
    ASSERT_TRUE(ParameterBox::contains(theta)) << i;
    low3 = std::min(low3, theta[2]);
    high3 = std::max(high3, theta[2]);
  }
  // Uniform on [1, 3]: 2000 draws come within 0.02 of both ends (probability 1 - 2e-9).
  EXPECT_LT(low3, 1.02);
  EXPECT_GT(high3, 2.98);
}

TEST(EgoController, MetaActions) {
  const Road road{3};
  EgoController ego(1, 24.0);  // nearest target speed: 25
  EXPECT_DOUBLE_EQ(ego.target_speed(), 25.0);
  ego.apply(MetaAction::faster, road);
  EXPECT_DOUBLE_EQ(ego.target_speed(), 30.0);
  ego.apply(MetaAction::faster, road);  // already the highest
  EXPECT_DOUBLE_EQ(ego.target_speed(), 30.0);
  ego.apply(MetaAction::slower, road);
  ego.apply(MetaAction::slower, road);
  ego.apply(MetaAction::slower, road);
  EXPECT_DOUBLE_EQ(ego.target_speed(), 20.0);
  ego.apply(MetaAction::lane_left, road);
  EXPECT_EQ(ego.target_lane(), 0);
  ego.apply(MetaAction::lane_left, road);  // no lane on the left
  EXPECT_EQ(ego.target_lane(), 0);
  ego.apply(MetaAction::lane_right, road);
  ego.apply(MetaAction::lane_right, road);
  ego.apply(MetaAction::lane_right, road);
  EXPECT_EQ(ego.target_lane(), 2);
  ego.apply(MetaAction::idle, road);
  EXPECT_EQ(ego.target_lane(), 2);
  EXPECT_DOUBLE_EQ(EgoController(0, 22.5).target_speed(), 20.0);  // a tie: the lower one
}

TEST(EgoController, MetaActionsAlongACustomList) {
  // spec/highway.md "Ego vehicle": FASTER/SLOWER move one step along the scenario's list, the
  // start speed snaps to the nearest entry.
  const Road road{3};
  const std::array<double, 5> speeds{10.0, 15.0, 20.0, 25.0, 30.0};
  EgoController ego(1, 20.0, speeds);
  EXPECT_DOUBLE_EQ(ego.target_speed(), 20.0);
  ego.apply(MetaAction::slower, road);
  EXPECT_DOUBLE_EQ(ego.target_speed(), 15.0);
  ego.apply(MetaAction::slower, road);
  EXPECT_DOUBLE_EQ(ego.target_speed(), 10.0);
  ego.apply(MetaAction::slower, road);  // already the lowest
  EXPECT_DOUBLE_EQ(ego.target_speed(), 10.0);
  for (int i = 0; i < 4; ++i) ego.apply(MetaAction::faster, road);
  EXPECT_DOUBLE_EQ(ego.target_speed(), 30.0);
  ego.apply(MetaAction::faster, road);  // already the highest
  EXPECT_DOUBLE_EQ(ego.target_speed(), 30.0);
  EXPECT_EQ(ego.target_speeds().size(), 5U);

  // Snapping: |13 - 15| = 2 < |13 - 10| = 3; 12.5 is a tie of 10 and 15 (the lower one); below
  // the list the lowest, above it the highest.
  EXPECT_DOUBLE_EQ(EgoController(0, 13.0, speeds).target_speed(), 15.0);
  EXPECT_DOUBLE_EQ(EgoController(0, 12.5, speeds).target_speed(), 10.0);
  EXPECT_DOUBLE_EQ(EgoController(0, 3.0, speeds).target_speed(), 10.0);
  EXPECT_DOUBLE_EQ(EgoController(0, 41.0, speeds).target_speed(), 30.0);
  // Uneven steps: from 17 the nearest of {5, 16, 18.5} is 16 (1 < 1.5); FASTER gives 18.5.
  const std::array<double, 3> uneven{5.0, 16.0, 18.5};
  EgoController u(0, 17.0, uneven);
  EXPECT_DOUBLE_EQ(u.target_speed(), 16.0);
  u.apply(MetaAction::faster, road);
  EXPECT_DOUBLE_EQ(u.target_speed(), 18.5);
  // A single speed: FASTER and SLOWER keep it, so they leave the controller as IDLE does.
  const std::array<double, 1> one{22.0};
  EgoController single(1, 30.0, one);
  const EgoController before = single;
  single.apply(MetaAction::faster, road);
  EXPECT_TRUE(single == before);
  single.apply(MetaAction::slower, road);
  EXPECT_TRUE(single == before);
  EXPECT_DOUBLE_EQ(single.target_speed(), 22.0);
  // a = (10 - 12) / 0.6 on the lowest entry of the list.
  EXPECT_DOUBLE_EQ(EgoController(1, 9.0, speeds).control(VehicleState{0.0, 4.0, 12.0, 0.0})
                       .acceleration,
                   kEgoSpeedGain * (10.0 - 12.0));
}

TEST(EgoController, RefusesABadList) {
  const std::vector<double> empty;
  EXPECT_THROW(EgoController(0, 20.0, empty), InputError);
  const std::array<double, 3> descending{30.0, 25.0, 20.0};
  EXPECT_THROW(EgoController(0, 20.0, descending), InputError);
  const std::array<double, 2> repeated{20.0, 20.0};
  EXPECT_THROW(EgoController(0, 20.0, repeated), InputError);
  const std::array<double, 2> zero{0.0, 20.0};
  EXPECT_THROW(EgoController(0, 20.0, zero), InputError);
  const std::array<double, 2> nan{10.0, std::nan("")};
  EXPECT_THROW(EgoController(0, 20.0, nan), InputError);
  const std::vector<double> many(kMaxEgoTargetSpeeds + 1, 1.0);
  EXPECT_THROW(EgoController(0, 20.0, many), InputError);
}

TEST(EgoController, ProportionalSpeedAndCascadeLateral) {
  EgoController ego(2, 25.0);
  // a = (25 - 22) / 0.6 = 5; lane 2 at y = 8 from y = 4: v~_y = 4 / 0.6.
  const VehicleState z{0.0, 4.0, 22.0, 0.0};
  const Control c = ego.control(z);
  EXPECT_DOUBLE_EQ(c.acceleration, 3.0 / 0.6);
  const double rate = 5.0 * std::asin((4.0 / 0.6) / 22.0);
  EXPECT_DOUBLE_EQ(c.steering, std::atan(2.5 * rate / 22.0));
  // (25 - 10) / 0.6 = 25 is saturated at 6.
  EXPECT_DOUBLE_EQ(ego.control(VehicleState{0.0, 8.0, 10.0, 0.0}).acceleration, 6.0);
}

TEST(EgoController, ActionNames) {
  for (const auto action : {MetaAction::lane_left, MetaAction::idle, MetaAction::lane_right,
                            MetaAction::faster, MetaAction::slower}) {
    EXPECT_EQ(meta_action_from_string(to_string(action)), action);
  }
  EXPECT_EQ(to_string(MetaAction::lane_left), "LANE_LEFT");
  EXPECT_FALSE(meta_action_from_string("lane_left").has_value());
}

}  // namespace
}  // namespace lpvbox::highway
