// Episode metrics on hand-built episodes: footprints that touch at a known time, a rotated
// pair whose axis-aligned hulls overlap but the rectangles do not (the separating axis test),
// the overtake time and side, the time-averaged speed and the latency statistics.

#include <gtest/gtest.h>

#include <lpvbox/highway/episode/episode_metrics.hpp>

#include <cmath>
#include <numbers>

namespace lpvbox::highway {
namespace {

TrafficVehicle make_vehicle(int id, VehicleRole role) {
  TrafficVehicle v;
  v.id = id;
  v.role = role;
  return v;
}

/// Samples every 0.5 s (exact in binary) for t = 0..5 s; the ego (id 0) at x = 20 t in lane 1,
/// 20 m/s; `others` filled by `place(t, i)`.
template <typename Place>
Episode build(int others, Place place) {
  Episode e;
  e.dt = 0.5;
  e.lanes = 3;
  e.vehicles.push_back(make_vehicle(0, VehicleRole::ego));
  for (int i = 1; i <= others; ++i)
    e.vehicles.push_back(make_vehicle(i, i == 1 ? VehicleRole::target : VehicleRole::other));
  for (int s = 0; s <= 10; ++s) {
    const double t = 0.5 * s;
    e.t.push_back(t);
    std::vector<VehicleState> states{{20.0 * t, 4.0, 20.0, 0.0}};
    for (int i = 1; i <= others; ++i) states.push_back(place(t, i));
    e.states.push_back(states);
  }
  return e;
}

TEST(EpisodeMetrics, TouchingFootprintsCollideOnceAtTheKnownTime) {
  // Vehicle 2 in the ego's lane, 40 m ahead at 10 m/s: centres 40 - 10 t apart, the 5 m long
  // footprints touch at t = 3.5 s (a sample) and overlap after; counted once. Vehicle 1 in
  // lane 2 (side by side at 4 m between centres, 2 m of clearance) never touches.
  const Episode e = build(2, [](double t, int i) {
    return i == 1 ? VehicleState{20.0 * t, 8.0, 20.0, 0.0}
                  : VehicleState{40.0 + 10.0 * t, 4.0, 10.0, 0.0};
  });
  const EpisodeMetrics m = episode_metrics(e);
  EXPECT_EQ(m.collisions, 1);
  ASSERT_TRUE(m.first_collision_time.has_value());
  EXPECT_EQ(*m.first_collision_time, 3.5);
}

TEST(EpisodeMetrics, SeparatingAxisOfARotatedVehicle) {
  // The ego at (20 t, 4) heading 0; the other at 45 degrees, centre offset d from the ego's.
  // Its half extents along x and y are (2.5 + 1) / sqrt 2 = 2.475, so the axis-aligned hulls
  // overlap when |dx| < 2.5 + 2.475 and |dy| < 1 + 2.475. Along its own length axis
  // u = (1, 1)/sqrt 2 the radii are 2.475 (ego) + 2.5 (other) = 4.975:
  //   d = (3.7, 3.4): d.u = 7.1/sqrt 2 = 5.020 > 4.975, separated (hulls overlap, no collision);
  //   d = (3.5, 3.3): d.u = 4.808, and along (-1, 1)/sqrt 2 |d.n| = 0.141 < 2.475 + 1, and
  //   along x and y 3.5 < 4.975, 3.3 < 3.475: no separating axis, a collision.
  const double quarter = std::numbers::pi / 4.0;
  const Episode apart = build(1, [&](double t, int) {
    return VehicleState{20.0 * t + 3.7, 4.0 + 3.4, 20.0, quarter};
  });
  EXPECT_EQ(episode_metrics(apart).collisions, 0);
  const Episode touching = build(1, [&](double t, int) {
    return VehicleState{20.0 * t + 3.5, 4.0 + 3.3, 20.0, quarter};
  });
  const EpisodeMetrics m = episode_metrics(touching);
  EXPECT_EQ(m.collisions, 1);
  EXPECT_EQ(m.first_collision_time, 0.0);
}

TEST(EpisodeMetrics, OvertakeTimeAndSide) {
  // The target (id 1) in lane 2 at x = 30 + 10 t: the ego's rear 20 t - 2.5 is ahead of its
  // front 32.5 + 10 t when t > 3.5: first at the sample t = 4 (at 3.5 they are level). The ego
  // is in lane 1, left of lane 2.
  Episode e = build(1, [](double t, int) { return VehicleState{30.0 + 10.0 * t, 8.0, 10.0, 0.0}; });
  EpisodeMetrics m = episode_metrics(e);
  ASSERT_TRUE(m.overtake_time.has_value());
  EXPECT_EQ(*m.overtake_time, 4.0);
  EXPECT_EQ(m.overtake_side, "left");
  EXPECT_EQ(m.collisions, 0);
  // The same with the target in lane 0: on its right.
  e = build(1, [](double t, int) { return VehicleState{30.0 + 10.0 * t, 0.0, 10.0, 0.0}; });
  m = episode_metrics(e);
  EXPECT_EQ(m.overtake_side, "right");
  // Never ahead: nothing.
  e = build(1, [](double t, int) { return VehicleState{30.0 + 25.0 * t, 8.0, 25.0, 0.0}; });
  m = episode_metrics(e);
  EXPECT_FALSE(m.overtake_time.has_value());
  EXPECT_FALSE(m.overtake_side.has_value());
  // Ahead from the start (scenario B): nothing to overtake.
  e = build(1, [](double t, int) { return VehicleState{-10.0 + 10.0 * t, 8.0, 10.0, 0.0}; });
  EXPECT_FALSE(episode_metrics(e).overtake_time.has_value());
  // No target at all.
  e = build(0, [](double, int) { return VehicleState{}; });
  EXPECT_FALSE(episode_metrics(e).overtake_time.has_value());
}

TEST(EpisodeMetrics, AverageSpeedIsTheTimeAverage) {
  // Speed 20 m/s on samples 0..5, 30 m/s on 6..10 (every 0.5 s): joined by straight lines the
  // area is 0.5 (5 x 20 + (20 + 30)/2 + 4 x 30) = 122.5 m over 5 s: 24.5 m/s (the mean of the
  // samples would be 270/11 = 24.55).
  Episode e = build(0, [](double, int) { return VehicleState{}; });
  for (std::size_t s = 6; s < e.states.size(); ++s) e.states[s][0].v = 30.0;
  const EpisodeMetrics m = episode_metrics(e);
  EXPECT_DOUBLE_EQ(m.average_speed, 24.5);
  EXPECT_EQ(m.decisions, 0);
  EXPECT_FALSE(m.latency_median.has_value());
  EXPECT_FALSE(m.latency_max.has_value());
}

TEST(EpisodeMetrics, LatencyMedianAndMax) {
  Episode e = build(0, [](double, int) { return VehicleState{}; });
  for (const double latency : {0.003, 0.001, 0.010, 0.002}) {
    PlanDecision plan;
    plan.latency = latency;
    e.plans.push_back(plan);
  }
  EpisodeMetrics m = episode_metrics(e);
  EXPECT_EQ(m.decisions, 4);
  EXPECT_DOUBLE_EQ(*m.latency_median, 0.0025);  // (0.002 + 0.003) / 2
  EXPECT_EQ(*m.latency_max, 0.010);
  e.plans.pop_back();  // 0.003, 0.001, 0.010: the middle one
  m = episode_metrics(e);
  EXPECT_EQ(*m.latency_median, 0.003);
}

}  // namespace
}  // namespace lpvbox::highway
