// The robust planner on hand-built snapshots: the footprint inflation against a hand
// computation and a dense sampling, the overlap test at known gaps, a stopped vehicle ahead, the
// number of distinct plans counted by hand, the value of the best sequence on an empty road from
// the closed-form speed of the ego, determinism, the pruned search against the exhaustive one,
// and the plan and prediction against their definitions (follow_actions, predict_traffic).

#include <gtest/gtest.h>

#include <cstdio>

#include <lpvbox/errors.hpp>
#include <lpvbox/highway/episode/prediction_callback.hpp>
#include <lpvbox/highway/episode/simulation.hpp>
#include <lpvbox/highway/planning/robust_planner.hpp>
#include <lpvbox/highway/prediction/vehicle_predictor.hpp>
#include <lpvbox/highway/traffic/scenarios.hpp>
#include <lpvbox/highway/traffic/traffic_families.hpp>

#include "../snapshot_builders.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <span>

namespace lpvbox::highway {
namespace {

constexpr double kDt = 1.0 / 15.0;

PlannerOptions default_options() {
  PlannerOptions options;
  options.prediction.dt = kDt;
  options.prediction.decision_period = 1.0;
  return options;
}

TrafficSnapshot empty_road(int lanes) {
  TrafficSnapshot snap;
  snap.lanes = lanes;
  snap.ego.id = 0;
  return snap;
}

ObservedVehicle vehicle(int id, int lane, double x, double v) { return testing::on_lane(id, lane, x, v); }

TEST(PlannerFootprint, HalfExtentsByHand) {
  // Heading 0: the rectangle itself, 2.5 m x 1 m.
  HalfExtents e = footprint_half_extents({0.0, 0.0});
  EXPECT_NEAR(e.x, 2.5, 2e-9);
  EXPECT_NEAR(e.y, 1.0, 2e-9);
  EXPECT_GE(e.x, 2.5);
  EXPECT_GE(e.y, 1.0);
  // [0.1, 0.2]: below the maximiser atan(1/2.5) = 0.3805 of 2.5 cos + sin (increasing there)
  // and of 2.5 sin + cos (atan 2.5 = 1.19): both at 0.2.
  e = footprint_half_extents({0.1, 0.2});
  EXPECT_NEAR(e.x, 2.5 * std::cos(0.2) + std::sin(0.2), 2e-9);
  EXPECT_NEAR(e.y, 2.5 * std::sin(0.2) + std::cos(0.2), 2e-9);
  // [-0.5, -0.3] contains -0.3805: x reaches the half diagonal sqrt(2.5^2 + 1) = 2.6926; y at
  // -0.5 (|sin| largest).
  e = footprint_half_extents({-0.5, -0.3});
  EXPECT_NEAR(e.x, std::sqrt(7.25), 2e-9);
  EXPECT_NEAR(e.y, 2.5 * std::sin(0.5) + std::cos(0.5), 2e-9);
  // Around pi: the same as around 0 (period pi).
  e = footprint_half_extents({std::numbers::pi - 0.2, std::numbers::pi - 0.1});
  EXPECT_NEAR(e.x, 2.5 * std::cos(0.2) + std::sin(0.2), 2e-9);
  // A whole period, or more: the half diagonal both ways.
  e = footprint_half_extents({-std::numbers::pi, std::numbers::pi});
  EXPECT_NEAR(e.x, std::sqrt(7.25), 2e-9);
  EXPECT_NEAR(e.y, std::sqrt(7.25), 2e-9);
  e = footprint_half_extents({0.0, std::nan("")});
  EXPECT_NEAR(e.x, std::sqrt(7.25), 2e-9);
}

TEST(PlannerFootprint, HalfExtentsContainEverySampledHeading) {
  // Soundness against a dense sampling of the interval (an independent maximisation).
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> centre(-4.0, 4.0);
  std::uniform_real_distribution<double> width(0.0, 2.0);
  for (int trial = 0; trial < 300; ++trial) {
    const double lo = centre(rng);
    const double hi = lo + width(rng) * width(rng);
    const HalfExtents e = footprint_half_extents({lo, hi});
    double max_x = 0.0;
    double max_y = 0.0;
    for (int i = 0; i <= 2000; ++i) {
      const double psi = lo + (hi - lo) * i / 2000.0;
      max_x = std::max(max_x, 2.5 * std::abs(std::cos(psi)) + std::abs(std::sin(psi)));
      max_y = std::max(max_y, 2.5 * std::abs(std::sin(psi)) + std::abs(std::cos(psi)));
    }
    EXPECT_GE(e.x, max_x) << lo << " " << hi;
    EXPECT_GE(e.y, max_y) << lo << " " << hi;
    // And tight: the sampling's maximum is within its grid's resolution of the true one.
    EXPECT_LE(e.x, max_x + 1e-5) << lo << " " << hi;
    EXPECT_LE(e.y, max_y + 1e-5) << lo << " " << hi;
  }
}

TEST(PlannerFootprint, OverlapAtKnownGaps) {
  const VehicleState ego{0.0, 0.0, 25.0, 0.0};
  StateBox box;
  box.v = {20.0, 20.0};
  box.heading = {0.0, 0.0};
  box.y = {0.0, 0.0};
  // Centres 5 m apart along x touch (half lengths 2.5 + 2.5): a gap of 1 mm is apart.
  box.x = {5.001, 6.0};
  EXPECT_FALSE(may_overlap(ego, box, 0.0));
  box.x = {4.999, 6.0};
  EXPECT_TRUE(may_overlap(ego, box, 0.0));
  // The box's lower end counts: the vehicle may be anywhere in it.
  box.x = {-30.0, -5.001};
  EXPECT_FALSE(may_overlap(ego, box, 0.0));
  box.x = {-30.0, -4.999};
  EXPECT_TRUE(may_overlap(ego, box, 0.0));
  // Side by side: half widths 1 + 1.
  box.x = {0.0, 0.0};
  box.y = {2.001, 3.0};
  EXPECT_FALSE(may_overlap(ego, box, 0.0));
  box.y = {1.999, 3.0};
  EXPECT_TRUE(may_overlap(ego, box, 0.0));
  // A margin of 0.5 m on the ego: 2.4 m apart sideways may overlap, 2.6 m does not.
  box.y = {2.4, 3.0};
  EXPECT_TRUE(may_overlap(ego, box, 0.5));
  box.y = {2.6, 3.0};
  EXPECT_FALSE(may_overlap(ego, box, 0.5));
  // A heading interval reaching 0.3805 rad widens the other's hull to 2.6926 along x: centres
  // 5.1 m apart overlap, 5.2 m do not.
  box.y = {0.0, 0.0};
  box.heading = {0.3, 0.5};
  box.x = {5.1, 5.1};
  EXPECT_TRUE(may_overlap(ego, box, 0.0));
  box.x = {5.2, 5.2};
  EXPECT_FALSE(may_overlap(ego, box, 0.0));
  // A bound that is not a number may overlap.
  box.x = {std::nan(""), 100.0};
  EXPECT_TRUE(may_overlap(ego, box, 0.0));
}

TEST(RobustPlanner, NeverIdlesIntoASlowVehicle) {
  // The ego at 25 m/s in lane 1, a vehicle at 10 m/s 30 m ahead in its lane: the 25 m between
  // the footprints close at 15 m/s, in 1.67 s, before a lane change started at t = 1 s has moved
  // the ego 2 m sideways. IDLE and FASTER are unsafe whatever follows; a lane change now is
  // safe, and so is SLOWER (to 20 m/s) followed by a lane change at t = 1 s: the gap is then
  // still about 12 m and closes at at most 15 m/s while the ego moves aside (the vehicle's
  // lateral box is bounded: the Lyapunov bound of the lateral model), but it earns
  // less. (A vehicle below lateral_min_speed = 1 m/s has a heading in [-pi, pi] and a lateral
  // box growing at 1.5 m/s: it blocks every lane within 3 s.)
  TrafficSnapshot snap = empty_road(3);
  snap.vehicles.push_back(vehicle(1, 1, 30.0, 10.0));
  const RobustPlanner planner(default_options());
  const PlanDecision d = planner.decide(snap, EgoController(1, 25.0), {0.0, 4.0, 25.0, 0.0});
  EXPECT_TRUE(d.safe);
  EXPECT_TRUE(d.action == MetaAction::lane_left || d.action == MetaAction::lane_right)
      << to_string(d.action);
  EXPECT_LT(d.action_values[static_cast<std::size_t>(MetaAction::slower)], d.value);
  EXPECT_GT(d.action_values[static_cast<std::size_t>(MetaAction::slower)], 0.0);  // safe
  for (const MetaAction first : {MetaAction::idle, MetaAction::faster}) {
    EXPECT_LT(d.action_values[static_cast<std::size_t>(first)], d.value) << to_string(first);
    const auto it =
        std::find_if(d.constraints.begin(), d.constraints.end(),
                     [&](const ConstrainingBox& c) { return c.sequence.front() == first; });
    ASSERT_NE(it, d.constraints.end()) << to_string(first);
    EXPECT_EQ(it->vehicle_id, 1);
    EXPECT_LE(it->box.x[0], 30.0 + 10.0 * 3.0 + 3.0);  // where it can be within 3 s
  }
  EXPECT_EQ(d.constraints.size(), 2U);
  // IDLE: the crash comes in the second decision step (k in 16..30: t in (1, 2] s, before
  // 1.67 s + the box's spread), after a first step at exactly 25 m/s in lane 1, reward
  // (0.4 * 0.5 + 0.1 * 1/2) / 0.5 = 0.5: V = 0.5 + 0.8 (-1).
  const auto idle =
      std::find_if(d.constraints.begin(), d.constraints.end(),
                   [](const ConstrainingBox& c) { return c.sequence.front() == MetaAction::idle; });
  ASSERT_NE(idle, d.constraints.end());
  EXPECT_GT(idle->step, 15);
  EXPECT_LE(idle->step, 30);
  EXPECT_NEAR(d.action_values[static_cast<std::size_t>(MetaAction::idle)], 0.5 - 0.8, 1e-12);
  // Along the chosen sequence no predicted box touches the ego.
  ASSERT_EQ(d.plan.states.size(), 46U);
  ASSERT_EQ(d.prediction.boxes.size(), 1U);
  for (std::size_t k = 1; k < d.plan.states.size(); ++k)
    EXPECT_FALSE(may_overlap(d.plan.states[k], d.prediction.boxes[0][k], 0.0)) << k;
}

TEST(RobustPlanner, DistinctPlansCountedByHand) {
  // Lane 0 of 3 at the top speed: a state (lane, speed) has 1 + (lane neighbours) + (speed
  // neighbours) distinct successors n, 3 from the corners, 4 on an edge, 5 in the middle. Paths
  // of three decisions from (0, 30): s1 in {(0,30), (1,30), (0,25)}, then
  //   (0,30): n(0,30) + n(1,30) + n(0,25)                    = 3 + 4 + 4     = 11
  //   (1,30): n(1,30) + n(0,30) + n(2,30) + n(1,25)          = 4 + 3 + 3 + 5 = 15
  //   (0,25): n(0,25) + n(1,25) + n(0,30) + n(0,20)          = 4 + 5 + 3 + 3 = 15,
  // 41 in all (of 125 sequences).
  TrafficSnapshot snap = empty_road(3);
  snap.vehicles.push_back(vehicle(1, 2, 200.0, 25.0));
  PlannerOptions options = default_options();
  options.exhaustive = true;
  const RobustPlanner planner(options);
  const PlanDecision d = planner.decide(snap, EgoController(0, 30.0), {0.0, 0.0, 30.0, 0.0});
  EXPECT_EQ(d.distinct_plans, 41);
  EXPECT_EQ(d.sequences, 41);  // each predicted once
  // The pruned search predicts fewer: here every first action's best plan is safe.
  options.exhaustive = false;
  const PlanDecision pruned =
      RobustPlanner(options).decide(snap, EgoController(0, 30.0), {0.0, 0.0, 30.0, 0.0});
  EXPECT_EQ(pruned.distinct_plans, 41);
  // Three distinct first actions (IDLE = LANE_LEFT = FASTER, LANE_RIGHT, SLOWER).
  EXPECT_EQ(pruned.sequences, 3);
  // Aliases share their value.
  EXPECT_EQ(pruned.action_values[0], pruned.action_values[1]);
  EXPECT_EQ(pruned.action_values[3], pruned.action_values[1]);
}

TEST(RobustPlanner, EmptyRoadValueFromTheClosedFormSpeed) {
  // 3 lanes, nobody. The ego in lane 1 at 25 m/s. Speed is independent of the lateral motion:
  // FASTER (target 30) gives a = min(6, (30 - v)/0.6): a = 6 until v = 26.4 at t1 = 1.4/6 s,
  // then v = 30 - 3.6 exp(-(t - t1)/0.6). Step rewards (normalised, r_v = 0.4, r_L = 0.1):
  // r = (0.4 clip((v - 20)/10) + 0.1 lane/2) / 0.5. The best is FASTER, LANE_RIGHT, then
  // anything that keeps 30 m/s and lane 2 (IDLE first in the tie order):
  //   V = r(v(1), 1) + 0.8 r(v(2), 2) + 0.64 r(v(3), 2),
  // better than LANE_RIGHT first (speed reward 0.5 at step 1 instead of 0.9) or than a later
  // lane change (a lane reward of 0.5 instead of 1 at step 2).
  const TrafficSnapshot snap = empty_road(3);
  const RobustPlanner planner(default_options());
  const PlanDecision d = planner.decide(snap, EgoController(1, 25.0), {0.0, 4.0, 25.0, 0.0});
  const double t1 = 1.4 / 6.0;
  const auto speed = [t1](double t) { return 30.0 - 3.6 * std::exp(-(t - t1) / 0.6); };
  const auto reward = [](double v, int lane) {
    return (0.4 * std::clamp((v - 20.0) / 10.0, 0.0, 1.0) + 0.1 * lane / 2.0) / 0.5;
  };
  // The lane change is done (nearer lane 2's centre) by the end of its second.
  ASSERT_GT(d.plan.states[30].y, 6.0);
  const double expected =
      reward(speed(1.0), 1) + 0.8 * reward(speed(2.0), 2) + 0.64 * reward(speed(3.0), 2);
  EXPECT_NEAR(d.value, expected, 1e-6);
  EXPECT_EQ(d.sequence, (std::vector<MetaAction>{MetaAction::faster, MetaAction::lane_right,
                                                 MetaAction::idle}));
  EXPECT_EQ(d.action, MetaAction::faster);
  EXPECT_TRUE(d.safe);
  EXPECT_TRUE(d.constraints.empty());
  EXPECT_LT(d.action_values[static_cast<std::size_t>(MetaAction::lane_right)], d.value);
  EXPECT_NEAR(d.plan.states[15].v, speed(1.0), 1e-6);
}

/// A snapshot of scenario D at decision `k` (the ego scripted idle, 10 vehicles around).
struct DenseCase {
  TrafficSnapshot snapshot;
  EgoController ego{1, 20.0};
  VehicleState state;
};

DenseCase dense_case(std::size_t k) {
  Scenario d = scenario_dense_traffic();
  d.traffic->spacing = 40.0;  // the braking start: many unsafe sequences, the hardest pruning
  d.duration = static_cast<double>(k + 1);
  d.ego.actions = {MetaAction::faster, MetaAction::faster};
  const Episode episode = simulate(d, {});
  DenseCase c;
  c.snapshot = episode.snapshots[k];
  c.state = c.snapshot.ego.states.front();
  // The controller after the script's actions up to k.
  const Road road{d.lanes};
  for (std::size_t i = 0; i <= k && i < d.ego.actions.size(); ++i)
    c.ego.apply(d.ego.actions[i], road);
  return c;
}

void expect_same_decision(const PlanDecision& a, const PlanDecision& b) {
  EXPECT_EQ(a.action, b.action);
  EXPECT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.value, b.value);
  EXPECT_EQ(a.safe, b.safe);
  EXPECT_EQ(a.action_values, b.action_values);
  EXPECT_EQ(a.distinct_plans, b.distinct_plans);
  ASSERT_EQ(a.constraints.size(), b.constraints.size());
  for (std::size_t i = 0; i < a.constraints.size(); ++i) {
    EXPECT_EQ(a.constraints[i].sequence, b.constraints[i].sequence);
    EXPECT_EQ(a.constraints[i].vehicle_id, b.constraints[i].vehicle_id);
    EXPECT_EQ(a.constraints[i].step, b.constraints[i].step);
    EXPECT_EQ(a.constraints[i].box.x, b.constraints[i].box.x);
  }
  ASSERT_EQ(a.plan.states.size(), b.plan.states.size());
  for (std::size_t k = 0; k < a.plan.states.size(); ++k)
    EXPECT_EQ(a.plan.states[k].x, b.plan.states[k].x);
  ASSERT_EQ(a.prediction.boxes.size(), b.prediction.boxes.size());
  for (std::size_t i = 0; i < a.prediction.boxes.size(); ++i)
    for (std::size_t k = 0; k < a.prediction.boxes[i].size(); ++k)
      EXPECT_EQ(a.prediction.boxes[i][k].x, b.prediction.boxes[i][k].x);
}

/// Issue 19's densest family: 4 lanes, 50 vehicles 42 m apart per lane, the ego at 25 m/s in
/// lane 1 with the target speeds {10, ..., 30}.
Scenario fifty_at_42_metres(std::uint64_t seed) {
  return traffic_family_scenario(TrafficFamily::l42, seed);
}

TEST(RobustPlanner, PruningIsExactWithFiftyVehicles) {
  // Issue 19's dense road: 4 lanes, 50 vehicles 42 m apart per lane, at t = 3 s, from the
  // planner's view (before the others' lane changes of that instant); the pruned search (plans
  // surely worse than the best so far by the vehicles that do not depend on them are skipped)
  // against every plan predicted.
  Scenario s = fifty_at_42_metres(16);
  s.ego.actions = {MetaAction::slower, MetaAction::slower};
  s.duration = 4.0;
  const Episode episode = simulate(s, {});
  TrafficSnapshot snapshot = episode.snapshots[3];
  snapshot.lanes_decided = false;
  EgoController ego(1, 25.0, s.ego.target_speeds);
  ego.apply(MetaAction::slower, Road{4});
  ego.apply(MetaAction::slower, Road{4});
  const VehicleState state = snapshot.ego.states.front();
  const PlanDecision pruned = RobustPlanner(default_options()).decide(snapshot, ego, state);
  PlannerOptions all = default_options();
  all.exhaustive = true;
  const PlanDecision exhaustive = RobustPlanner(all).decide(snapshot, ego, state);
  expect_same_decision(pruned, exhaustive);
  EXPECT_LT(pruned.sequences, exhaustive.sequences);
  std::printf("[fifty] %lld of %lld plans predicted, action %d, safe %d\n", pruned.sequences,
              exhaustive.sequences, static_cast<int>(pruned.action), pruned.safe ? 1 : 0);
}

TEST(RobustPlanner, SharedEvaluationsGiveOneThreadsDecision) {
  // Issue 19's densest family (4 lanes, 50 vehicles 42 m apart per lane), seed 0, at t = 1 s:
  // no plan is safe, so every search meets unsafe plans, and a worker whose searches are done
  // evaluates plans of the others (SharedEvaluations). The decision and its counts are those of
  // one thread.
  Scenario s = fifty_at_42_metres(0);
  s.duration = 2.0;
  PlannerOptions options = planner_options(s);
  const RobustPlanner planner(options);
  const Episode episode = simulate(s, make_prediction_callback(s), {}, &planner);
  ASSERT_GE(episode.snapshots.size(), 2U);
  TrafficSnapshot snapshot = episode.snapshots[1];
  snapshot.lanes_decided = false;  // the planner's view, before the others' lane changes
  EgoController ego(1, 25.0, s.ego.target_speeds);
  ego.apply(episode.plans[0].action, Road{4});
  const VehicleState state = snapshot.ego.states.front();
  options.threads = 1;
  const PlanDecision one = RobustPlanner(options).decide(snapshot, ego, state);
  EXPECT_FALSE(one.safe);
  EXPECT_GE(one.sequences, 50);
  for (const int threads : {2, 3, 5}) {
    options.threads = threads;
    const PlanDecision other = RobustPlanner(options).decide(snapshot, ego, state);
    expect_same_decision(one, other);
    EXPECT_EQ(one.sequences, other.sequences) << threads << " threads";
  }
}

TEST(RobustPlanner, DeterministicAndPruningIsExact) {
  for (const std::size_t k : {0U, 4U, 8U}) {
    const DenseCase c = dense_case(k);
    ASSERT_EQ(c.snapshot.vehicles.size(), 10U);
    const RobustPlanner pruned(default_options());
    const PlanDecision first = pruned.decide(c.snapshot, c.ego, c.state);
    const PlanDecision again = pruned.decide(c.snapshot, c.ego, c.state);
    expect_same_decision(first, again);
    EXPECT_EQ(first.sequences, again.sequences);
    PlannerOptions all = default_options();
    all.exhaustive = true;
    const PlanDecision exhaustive = RobustPlanner(all).decide(c.snapshot, c.ego, c.state);
    expect_same_decision(first, exhaustive);
    // The plans' integration and the first actions' searches spread over threads: the same
    // decision, the same plan bit for bit.
    for (const int threads : {1, 3}) {
      PlannerOptions threaded = default_options();
      threaded.threads = threads;
      const PlanDecision other = RobustPlanner(threaded).decide(c.snapshot, c.ego, c.state);
      expect_same_decision(first, other);
      EXPECT_EQ(first.sequences, other.sequences);
      ASSERT_EQ(first.plan.states.size(), other.plan.states.size());
      for (std::size_t s = 0; s < first.plan.states.size(); ++s) EXPECT_EQ(first.plan.states[s].y, other.plan.states[s].y);
    }
    EXPECT_EQ(exhaustive.sequences, exhaustive.distinct_plans);
    EXPECT_LE(first.sequences, exhaustive.sequences);
    EXPECT_GE(first.latency, 0.0);
  }
}

TEST(RobustPlanner, PlanAndPredictionAreTheirDefinitions) {
  // The plan is follow_actions() along the sequence (hence the truth, simulation.hpp), and the
  // prediction is predict_traffic() with the ego on that plan, over depth seconds.
  const DenseCase c = dense_case(5);
  const PlannerOptions options = default_options();
  const PlanDecision d = RobustPlanner(options).decide(c.snapshot, c.ego, c.state);
  EgoController first = c.ego;
  first.apply(d.sequence.front(), Road{3});
  const EgoPlan plan = follow_actions(0, first, c.state, std::span(d.sequence).subspan(1), 45, 15,
                                      kDt, options.substeps, Road{3});
  ASSERT_EQ(d.plan.states.size(), plan.states.size());
  for (std::size_t k = 0; k < plan.states.size(); ++k) {
    EXPECT_EQ(d.plan.states[k].x, plan.states[k].x) << k;
    EXPECT_EQ(d.plan.states[k].y, plan.states[k].y) << k;
    EXPECT_EQ(d.plan.states[k].v, plan.states[k].v) << k;
    EXPECT_EQ(d.plan.states[k].heading, plan.states[k].heading) << k;
    EXPECT_EQ(d.plan.target_lanes[k], plan.target_lanes[k]) << k;
  }
  TrafficSnapshot with_plan = c.snapshot;
  with_plan.ego = plan;
  HighwayPredictionOptions prediction = options.prediction;
  prediction.horizon = 3.0;
  const TrafficPrediction expected = predict_traffic(with_plan, prediction);
  ASSERT_EQ(d.prediction.boxes.size(), expected.boxes.size());
  // A vehicle more than two half diagonals of a footprint (2 sqrt(2.5^2 + 1^2) = 5.385 m) from
  // the plan along x at every step cannot touch it: its y is not predicted ([-inf, inf]).
  int unpredicted = 0;
  for (std::size_t i = 0; i < expected.boxes.size(); ++i) {
    ASSERT_EQ(d.prediction.boxes[i].size(), 46U);
    const bool far = std::isinf(d.prediction.boxes[i][0].y[1]);
    unpredicted += far ? 1 : 0;  // (counted below)
    for (std::size_t k = 0; k < 46; ++k) {
      EXPECT_EQ(d.prediction.boxes[i][k].x, expected.boxes[i][k].x);
      if (far) {
        const Bounds& x = expected.boxes[i][k].x;
        EXPECT_GT(std::max(x[0] - d.plan.states[k].x, d.plan.states[k].x - x[1]),
                  5.385 + options.margin)
            << i << " " << k;
        EXPECT_EQ(d.prediction.boxes[i][k].y, (Bounds{-INFINITY, INFINITY}));
      } else {
        EXPECT_EQ(d.prediction.boxes[i][k].y, expected.boxes[i][k].y);
      }
    }
  }
  std::printf("[plan] %d of %zu vehicles far from the plan (not predicted laterally)\n",
              unpredicted, expected.boxes.size());
  // The value is the discounted reward of the plan's own states when safe.
  if (d.safe) {
    const double v = step_reward(d.plan.states[15], 3, options) +
                     0.8 * step_reward(d.plan.states[30], 3, options) +
                     0.64 * step_reward(d.plan.states[45], 3, options);
    EXPECT_NEAR(d.value, v, 1e-12);
  }
}

TEST(RobustPlanner, CrashValueAndLatestCrashWhenEverythingIsUnsafe) {
  // One lane, a vehicle 4 m ahead at the ego's speed: the footprints overlap by 1 m and stay
  // within 1 m/s of relative motion over the first step, whatever the ego does: every sequence
  // crashes at step k = 1 (decision step 1), value -1, and the tie goes to IDLE.
  TrafficSnapshot snap = empty_road(1);
  snap.vehicles.push_back(vehicle(1, 0, 4.0, 20.0));
  const RobustPlanner planner(default_options());
  const PlanDecision d = planner.decide(snap, EgoController(0, 20.0), {0.0, 0.0, 20.0, 0.0});
  EXPECT_FALSE(d.safe);
  EXPECT_EQ(d.value, -1.0);
  for (const double v : d.action_values) EXPECT_EQ(v, -1.0);
  EXPECT_EQ(d.constraints.size(), 5U);
  EXPECT_EQ(d.constraints.front().step, 1);
  EXPECT_EQ(d.action, MetaAction::idle);
}

TEST(RobustPlanner, UnsafeEverywhereBrakesToDelayTheContact) {
  // One lane, the ego at 30 m/s, a vehicle at 10 m/s 21 m ahead (16 m between the footprints,
  // its box growing at |omega_x| = 1 m/s): holding 30 m/s closes 16 m at 21 m/s, contact at
  // t = 0.76 s; SLOWER brakes at 6 m/s^2 towards 25 m/s, 21 t - 3 t^2 = 16 at t = 0.87 s.
  // Both crash within the first decision period (same level, value -1): the crash step decides,
  // and the ego brakes.
  TrafficSnapshot snap = empty_road(1);
  snap.vehicles.push_back(vehicle(1, 0, 21.0, 10.0));
  const RobustPlanner planner(default_options());
  const PlanDecision d = planner.decide(snap, EgoController(0, 30.0), {0.0, 0.0, 30.0, 0.0});
  EXPECT_FALSE(d.safe);
  for (const double v : d.action_values) EXPECT_EQ(v, -1.0);
  EXPECT_EQ(d.action, MetaAction::slower);
  const auto step_of = [&](MetaAction first) {
    for (const ConstrainingBox& c : d.constraints) {
      if (c.sequence.front() == first) return c.step;
    }
    return -1LL;
  };
  const long long idle = step_of(MetaAction::idle), slower = step_of(MetaAction::slower);
  EXPECT_GE(idle, 10);  // 0.76 s is step 11.4
  EXPECT_LE(idle, 12);
  EXPECT_GT(slower, idle);
  EXPECT_LE(slower, 15);  // within the first second
}

TEST(RobustPlanner, AtTheSameFirstContactFewerStepsOfContactWin) {
  // One lane, the ego at 10 m/s 0.02 m behind the footprint of a vehicle at v = v0 = 10 m/s,
  // whose box's rear moves at no less than 10 - 1 = 9 m/s (|omega_x| <= 1 m/s): every sequence
  // may touch it at step 1 (closing at >= 1 m/s over 1/15 s covers 0.02 m), value -1. Holding
  // 10 m/s keeps closing: every step of the first period may touch. SLOWER (target 5 m/s) brakes
  // at 6 m/s^2: the gap 0.02 - t + 3 t^2 is negative only for t < 0.31 s, about 4 steps. By
  // the first contact alone they tie, and the tie went to IDLE; with the steps of contact the
  // ego brakes away.
  TrafficSnapshot snap = empty_road(1);
  snap.vehicles.push_back(vehicle(1, 0, 5.02, 10.0));
  const RobustPlanner planner(default_options());
  const std::array<double, 5> speeds{5.0, 10.0, 15.0, 20.0, 25.0};
  const PlanDecision d =
      planner.decide(snap, EgoController(0, 10.0, speeds), {0.0, 0.0, 10.0, 0.0});
  EXPECT_FALSE(d.safe);
  for (const double v : d.action_values) EXPECT_EQ(v, -1.0);
  for (const ConstrainingBox& c : d.constraints) EXPECT_EQ(c.step, 1);
  EXPECT_EQ(d.action, MetaAction::slower);
}

TEST(RobustPlanner, TargetSpeedsBelowTwentyLetTheEgoFollowSlowTraffic) {
  // One lane, the ego at 20 m/s, a vehicle at v = v0 = 12 m/s 27 m ahead (22 m between the
  // footprints); the rear of its box moves at no less than about 12 - 1 = 11 m/s (|omega_x| <=
  // 1 m/s; a looser speed bound only helps the conclusions below by less than 3 m).
  // - Default list {20, 25, 30}: the ego never targets less than 20 m/s, so over the 3 s search
  //   it closes in by at least (20 - 11) 3 = 27 m > 22 m: every sequence is unsafe.
  // - {10, 15, 20, 25, 30}: SLOWER, SLOWER brakes at 6 m/s^2 to 18.6 m/s (t = 0.23 s), then
  //   v(1) = 15 + 3.6 e^{-0.767/0.6} = 16.0, v(2) = 10 + 3.6 e^{-0.6/0.6} = 11.3 (the same from
  //   16 towards 10): the ego drives at most 20 + 16 + 11.3 = 47.3 m in 3 s, the box's rear at
  //   least 33 m: it closes in by at most 14.3 m < 22 m. A safe sequence exists, below 20 m/s.
  TrafficSnapshot snap = empty_road(1);
  snap.vehicles.push_back(vehicle(1, 0, 27.0, 12.0));
  const RobustPlanner planner(default_options());
  const VehicleState start{0.0, 0.0, 20.0, 0.0};
  const PlanDecision fixed = planner.decide(snap, EgoController(0, 20.0), start);
  EXPECT_FALSE(fixed.safe);
  for (const VehicleState& z : fixed.plan.states) EXPECT_GE(z.v, 20.0 - 1e-9);

  const std::array<double, 5> speeds{10.0, 15.0, 20.0, 25.0, 30.0};
  const PlanDecision slow = planner.decide(snap, EgoController(0, 20.0, speeds), start);
  EXPECT_TRUE(slow.safe);
  EXPECT_NE(std::find(slow.sequence.begin(), slow.sequence.end(), MetaAction::slower),
            slow.sequence.end());
  EXPECT_LT(slow.plan.states.back().v, 19.0);
  // The plan is the controller's motion along the list: follow_actions with the same sequence.
  EgoController first(0, 20.0, speeds);
  first.apply(slow.sequence.front(), Road{1});
  const EgoPlan expected =
      follow_actions(0, first, start, std::span<const MetaAction>(slow.sequence).subspan(1), 45,
                     15, kDt, 10, Road{1});
  ASSERT_EQ(slow.plan.states.size(), expected.states.size());
  for (std::size_t k = 0; k < expected.states.size(); ++k)
    EXPECT_EQ(slow.plan.states[k].v, expected.states[k].v) << k;
  // Distinct plans on one lane: the sequences of target-speed indices, each step -1, 0 or +1
  // clamped to the list. From 20 m/s in {20, 25, 30} (index 0 of 0..2): after one decision
  // {0, 1}, after two (0,0) (0,1) (1,0) (1,1) (1,2), after three 2 + 3 + 2 + 3 + 2 = 12. From
  // index 2 of 0..4: after two decisions the end indices 0 and 4 once each, 1..3 seven times,
  // after three 2 + 2 + 7 * 3 = 25.
  EXPECT_EQ(fixed.distinct_plans, 12);
  EXPECT_EQ(slow.distinct_plans, 25);
}

TEST(RobustPlanner, RejectsBadOptions) {
  PlannerOptions options = default_options();
  options.depth = 0;
  EXPECT_THROW(RobustPlanner{options}, InputError);
  options = default_options();
  options.discount = 1.5;
  EXPECT_THROW(RobustPlanner{options}, InputError);
  options = default_options();
  options.prediction.decision_period = 0.55;
  EXPECT_THROW(RobustPlanner{options}, InputError);
  options = default_options();
  options.threads = 0;
  EXPECT_THROW(RobustPlanner{options}, InputError);
}

TEST(RobustPlanner, OptionsOfAScenario) {
  Scenario c = scenario_right_hand_traffic();
  c.predictor = Method::naive;
  const PlannerOptions options = planner_options(c);
  EXPECT_EQ(options.prediction.method, Method::naive);
  EXPECT_EQ(options.prediction.lane_model, LaneModel::right);
  EXPECT_EQ(options.prediction.dt, c.dt);
  EXPECT_EQ(options.depth, 3);
  EXPECT_DOUBLE_EQ(options.prediction.horizon, 3.0);
}

}  // namespace
}  // namespace lpvbox::highway
