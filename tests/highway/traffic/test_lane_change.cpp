// Neighbours by target lane and the MOBIL-like rule (politeness 0, threshold 0.2 m/s², safe
// braking 2 m/s²), with every acceleration computed by hand from the linear controller.

#include <gtest/gtest.h>

#include <lpvbox/highway/traffic/driver.hpp>
#include <lpvbox/highway/traffic/lane_change.hpp>
#include <lpvbox/highway/traffic/neighbours.hpp>

#include <vector>

namespace lpvbox::highway {
namespace {

/// Every vehicle a nominal driver with desired speed v0[j].
AccelerationModel nominal(const std::vector<VehicleState>& states, std::vector<double> v0) {
  return [&states, v0](std::size_t j, const VehicleState* front) {
    return linear_acceleration(kNominalTheta, v0[j], states[j], front);
  };
}

VehicleState at(double x, int lane, double v) { return VehicleState{x, 4.0 * lane, v, 0.0}; }

TEST(Neighbours, FrontAndRearByTargetLane) {
  // Vehicle 2 is physically in lane 1 but targets lane 2: it is not vehicle 0's front vehicle.
  const std::vector<VehicleState> states{at(0, 1, 20), at(50, 1, 20), at(20, 1, 20),
                                         at(-10, 1, 20), at(-30, 1, 20)};
  const std::vector<int> lanes{1, 1, 2, 1, 1};
  EXPECT_EQ(front_vehicle(states, lanes, 0, 1), 1U);
  EXPECT_EQ(front_vehicle(states, lanes, 0, 2), 2U);
  EXPECT_EQ(rear_vehicle(states, lanes, 0, 1), 3U);
  EXPECT_FALSE(front_vehicle(states, lanes, 1, 1).has_value());
  EXPECT_FALSE(rear_vehicle(states, lanes, 4, 1).has_value());
  EXPECT_FALSE(front_vehicle(states, lanes, 0, 0).has_value());
}

TEST(LaneChange, LeavesASlowVehicleForAFreeLane) {
  // Vehicle 0 (v = 25, v0 = 30) behind vehicle 1 (x = 40, v = 20): before,
  // a = 0.3 (5) + 0.3 (-5) + 2 min(40 - (10 + 62.5), 0) = -65; lane 0 free: 1.5, gain 66.5.
  // Lane 2 has a slow vehicle at x = 100: 0.3 (5) + 0.3 (-5) + 2 min(100 - 72.5, 0) = 0,
  // gain 65. Lane 0 wins.
  const std::vector<VehicleState> states{at(0, 1, 25), at(40, 1, 20), at(100, 2, 20)};
  const std::vector<int> lanes{1, 1, 2};
  const Road road{3};
  EXPECT_EQ(lane_change_decision(states, lanes, 0, road, nominal(states, {30, 20, 20})), 0);
}

TEST(LaneChange, PicksTheLargerGain) {
  // As above but the slow vehicle in lane 0: lane 2 (gain 66.5) beats lane 0 (gain 65).
  const std::vector<VehicleState> states{at(0, 1, 25), at(40, 1, 20), at(100, 0, 20)};
  const std::vector<int> lanes{1, 1, 0};
  EXPECT_EQ(lane_change_decision(states, lanes, 0, Road{3}, nominal(states, {30, 20, 20})), 2);
}

TEST(LaneChange, TieGoesLeft) {
  const std::vector<VehicleState> states{at(0, 1, 25), at(40, 1, 20)};
  const std::vector<int> lanes{1, 1};
  EXPECT_EQ(lane_change_decision(states, lanes, 0, Road{3}, nominal(states, {30, 20})), 0);
}

TEST(LaneChange, UnsafeForTheNewFollower) {
  // Lane 0 has a follower at x = -5, v = 30, v0 = 30: behind vehicle 0 it would command
  // 0 + 0.3 min(25 - 30, 0) + 2 min(5 - (10 + 75), 0) = -1.5 - 160 < -2: unsafe.
  // Lane 2 has a follower at x = -60, v = 25, v0 = 25: 0 + 0 + 2 min(60 - 72.5, 0) = -25:
  // unsafe too. No change.
  const std::vector<VehicleState> states{at(0, 1, 25), at(40, 1, 20), at(-5, 0, 30),
                                         at(-60, 2, 25)};
  const std::vector<int> lanes{1, 1, 0, 2};
  EXPECT_FALSE(lane_change_decision(states, lanes, 0, Road{3}, nominal(states, {30, 20, 30, 25}))
                   .has_value());
  // A follower that would brake by exactly 1.5 m/s² is safe: v0 = 25 at v = 30 behind a
  // faster car far ahead gives 0.3 (25 - 30) = -1.5 >= -2.
  const std::vector<VehicleState> safe{at(0, 1, 35), at(40, 1, 20), at(-200, 0, 30)};
  const std::vector<int> safe_lanes{1, 1, 0};
  EXPECT_EQ(lane_change_decision(safe, safe_lanes, 0, Road{2}, nominal(safe, {35, 20, 25})), 0);
}

TEST(LaneChange, GainBelowTheThreshold) {
  // Free road ahead in every lane: a = 0.3 (30 - 25) everywhere, gain 0 < 0.2.
  const std::vector<VehicleState> states{at(0, 1, 25)};
  const std::vector<int> lanes{1};
  EXPECT_FALSE(lane_change_decision(states, lanes, 0, Road{3}, nominal(states, {30})).has_value());
  // A front vehicle whose only active term is theta2 min(24.5 - 25, 0) = -0.15: gain 0.15 < 0.2.
  const std::vector<VehicleState> close{at(0, 1, 25), at(200, 1, 24.5)};
  const std::vector<int> close_lanes{1, 1};
  EXPECT_FALSE(lane_change_decision(close, close_lanes, 0, Road{3}, nominal(close, {30, 30}))
                   .has_value());
  // theta2 min(24 - 25, 0) = -0.3: gain 0.3 >= 0.2, change (left on the tie).
  const std::vector<VehicleState> slower{at(0, 1, 25), at(200, 1, 24.0)};
  EXPECT_EQ(lane_change_decision(slower, close_lanes, 0, Road{3}, nominal(slower, {30, 30})), 0);
}

TEST(LaneChange, NotWhileStillChangingLanes) {
  // Vehicle 0 targets lane 1 but is still at y = 1 (in lane 0).
  std::vector<VehicleState> states{at(0, 1, 25), at(40, 1, 20)};
  states[0].y = 1.0;
  const std::vector<int> lanes{1, 1};
  EXPECT_FALSE(lane_change_decision(states, lanes, 0, Road{3}, nominal(states, {30, 20}))
                   .has_value());
}

}  // namespace
}  // namespace lpvbox::highway
