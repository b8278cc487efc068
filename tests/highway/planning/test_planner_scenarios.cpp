// The paper's qualitative results (section "Prediction for a self-driving vehicle", Fig. 3;
// issue 6 item 3) as properties of whole episodes over many seeds: the seed draws the true theta
// of every driver (and D's traffic), the ego runs the robust planner.
//
// A, novel: the ego overtakes the target and never collides; A, naive: its boxes cover the road,
// it does not overtake. C (right-hand traffic, 2 lanes): it never passes on the right, never
// collides. C with 3 lanes: it overtakes by the left. D: no collision over >= 50 seeds.

#include <gtest/gtest.h>

#include <lpvbox/highway/episode/containment.hpp>
#include <lpvbox/highway/episode/episode_metrics.hpp>
#include <lpvbox/highway/episode/prediction_callback.hpp>
#include <lpvbox/highway/episode/simulation.hpp>
#include <lpvbox/highway/planning/robust_planner.hpp>
#include <lpvbox/highway/traffic/scenarios.hpp>
#include <lpvbox/highway/traffic/traffic_families.hpp>

#include <cstdint>
#include <iostream>
#include <string>

namespace lpvbox::highway {
namespace {

// The sanitizer build runs about 10 times slower: fewer repetitions of the same property there
// (never fewer than the 50 seeds of D in the normal build).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

struct Outcome {
  EpisodeMetrics metrics;
  bool all_safe = true;  ///< every decision found a sequence with no possible overlap
};

Outcome run_planned(const Scenario& scenario) {
  const RobustPlanner planner(planner_options(scenario));
  const Episode episode = simulate(scenario, {}, {}, &planner);
  Outcome outcome;
  outcome.metrics = episode_metrics(episode);
  for (const PlanDecision& plan : episode.plans) outcome.all_safe = outcome.all_safe && plan.safe;
  return outcome;
}

std::string describe(std::uint64_t seed, const EpisodeMetrics& m) {
  std::string text =
      "seed " + std::to_string(seed) + ": collisions " + std::to_string(m.collisions);
  if (m.overtake_time) text += ", overtake at " + std::to_string(*m.overtake_time) + " s";
  if (m.overtake_side) text += " on the " + *m.overtake_side;
  text += ", average speed " + std::to_string(m.average_speed);
  return text;
}

/// Seeds 0..count-1 (fewer under the sanitizers).
int seeds(int count, int sanitized_count) { return kSanitized ? sanitized_count : count; }

TEST(PlannerScenarios, ANovelOvertakesAndNeverCollides) {
  // Fig. 3b: the novel predictor's boxes stay bounded, the ego (25 m/s, lane 1, 25 m behind the
  // target at 23 m/s in lane 2) passes it. With the target in lane 2 and the ego in lane 1 the
  // ego is on its left.
  for (int seed = 0; seed < seeds(10, 2); ++seed) {
    Scenario a = scenario_lone_target();
    a.seed = static_cast<std::uint64_t>(seed);
    const Outcome o = run_planned(a);
    SCOPED_TRACE(describe(a.seed, o.metrics));
    EXPECT_EQ(o.metrics.collisions, 0);
    ASSERT_TRUE(o.metrics.overtake_time.has_value());
    EXPECT_LT(*o.metrics.overtake_time, a.duration);
    EXPECT_EQ(o.metrics.overtake_side, "left");
    EXPECT_TRUE(o.all_safe);
    EXPECT_EQ(o.metrics.decisions, 20);
  }
}

TEST(PlannerScenarios, ANaiveDoesNotOvertake) {
  // Fig. 3a: the naive predictor's lateral box covers the road within about 1 s, so passing
  // the target is never provably safe: the ego stays behind.
  for (int seed = 0; seed < seeds(10, 2); ++seed) {
    Scenario a = scenario_lone_target();
    a.predictor = Method::naive;
    a.seed = static_cast<std::uint64_t>(seed);
    const Outcome o = run_planned(a);
    SCOPED_TRACE(describe(a.seed, o.metrics));
    EXPECT_FALSE(o.metrics.overtake_time.has_value());
    EXPECT_EQ(o.metrics.collisions, 0);
  }
}

TEST(PlannerScenarios, CRightHandTrafficNeverPassesOnTheRight) {
  // Fig. 3d: lane_model right, 2 lanes, the target (20 m/s) in lane 0, the ego (25 m/s) in lane
  // 1, 40 m behind: the target may move to lane 1 at any time, so passing it on its right is
  // never safe, and there is no lane on its left. The ego stays behind: no overtake at all.
  for (int seed = 0; seed < seeds(10, 2); ++seed) {
    Scenario c = scenario_right_hand_traffic();
    c.seed = static_cast<std::uint64_t>(seed);
    const Outcome o = run_planned(c);
    SCOPED_TRACE(describe(c.seed, o.metrics));
    EXPECT_NE(o.metrics.overtake_side, "right");
    EXPECT_FALSE(o.metrics.overtake_time.has_value());
    EXPECT_EQ(o.metrics.collisions, 0);
  }
}

TEST(PlannerScenarios, CWithoutTheRightHandAssumptionPassesOnTheRight) {
  // The contrast: the same road with lane_model model (the target keeps its lane), passing on
  // its right is safe and the ego does it — the right-hand assumption is what forbids it above.
  Scenario c = scenario_right_hand_traffic();
  c.lane_model = LaneModel::model;
  const Outcome o = run_planned(c);
  SCOPED_TRACE(describe(c.seed, o.metrics));
  EXPECT_EQ(o.metrics.overtake_side, "right");
  EXPECT_EQ(o.metrics.collisions, 0);
}

/// C on 3 lanes: the spec's "with 3 lanes it overtakes by the left" needs a lane left of the
/// target, so both vehicles move one lane to the right (target in lane 1, ego in lane 2): the
/// target may still move right into the ego's lane, and the left lane is free.
Scenario right_hand_traffic_three_lanes() {
  Scenario c = scenario_right_hand_traffic();
  c.name = "C3";
  c.lanes = 3;
  c.vehicles[0].lane = 1;
  c.ego.lane = 2;
  return c;
}

TEST(PlannerScenarios, CThreeLanesOvertakesByTheLeft) {
  for (int seed = 0; seed < seeds(10, 2); ++seed) {
    Scenario c = right_hand_traffic_three_lanes();
    c.seed = static_cast<std::uint64_t>(seed);
    const Outcome o = run_planned(c);
    SCOPED_TRACE(describe(c.seed, o.metrics));
    ASSERT_TRUE(o.metrics.overtake_time.has_value());
    EXPECT_EQ(o.metrics.overtake_side, "left");
    EXPECT_EQ(o.metrics.collisions, 0);
  }
}

TEST(PlannerScenarios, DNeverCollidesOverFiftySeeds) {
  // D's traffic at about the drivers' desired gap (scenarios.cpp): dense, with lane changes.
  int safe_decisions = 0;
  int decisions = 0;
  for (int seed = 0; seed < seeds(50, 10); ++seed) {
    Scenario d = scenario_dense_traffic();
    d.seed = static_cast<std::uint64_t>(seed);
    const RobustPlanner planner(planner_options(d));
    const Episode episode = simulate(d, {}, {}, &planner);
    const EpisodeMetrics m = episode_metrics(episode);
    EXPECT_EQ(m.collisions, 0) << describe(d.seed, m);
    for (const PlanDecision& plan : episode.plans) safe_decisions += plan.safe ? 1 : 0;
    decisions += static_cast<int>(episode.plans.size());
  }
  // Most decisions find a sequence that is safe against every predicted box.
  EXPECT_GT(safe_decisions, decisions * 9 / 10);
  std::cout << "D: " << safe_decisions << " of " << decisions
            << " decisions found a safe sequence\n";
}

TEST(PlannerScenarios, TheFirstPeriodWithTheRemaindersContainsTheBicycleTruth) {
  // Issue 19's D40 family (traffic_families.hpp, bench/measure_planner_families): 3 lanes, 10
  // vehicles 40 m apart per lane with lane changes, the ego in lane 1 at 25 m/s with target speeds
  // 10-30 m/s. Seeds 17, 42 and 47 hold every first-period box of the LPV form that misses the
  // nonlinear bicycle over seeds 0-49 (37 boxes: lane changes at low speed, docs/planner.md). With
  // the remainders over the first decision period (the steps the planner executes), every such box
  // contains the truth, and the planner, which checks those steps against them, does not collide.
  long long lpv_outside = 0;
  for (const std::uint64_t seed : {17U, 42U, 47U}) {
    Scenario d = traffic_family_scenario(TrafficFamily::d40, seed);
    for (const bool first_period : {false, true}) {
      d.remainders = first_period ? BicycleRemainders::first_period : BicycleRemainders::off;
      const RobustPlanner planner(planner_options(d));
      const Episode episode = simulate(d, make_prediction_callback(d), {}, &planner);
      const ContainmentReport report = check_containment(episode);  // k <= one period
      EXPECT_GT(report.checked, 0);
      if (!first_period) {
        lpv_outside += report.outside;
        continue;
      }
      const EpisodeMetrics m = episode_metrics(episode);
      EXPECT_EQ(report.outside, 0) << describe(seed, m);
      EXPECT_EQ(m.collisions, 0) << describe(seed, m);
    }
  }
  EXPECT_GT(lpv_outside, 0) << "the seeds must show the LPV form's misses";
}

TEST(PlannerScenarios, WhenEveryPlanMayTouchAWideBoxTheOnsetsAfterItDecide) {
  // With the remainders over the first decision period, a slow vehicle whose speed box is wide
  // takes the interval sweep there, whose box covers the lanes beside it. D40 seed 32: the ego at
  // 21 m/s, 23 m behind a vehicle of its lane at 11.5 m/s; L42 seed 12: the ego passes such a
  // vehicle of the next lane while one of its own lane, ahead, is slower. Every plan may touch
  // the wide box within the period, at the same step and for as many steps (V = -1 for all), so
  // the tie went to IDLE, which held its speed into the slower vehicle ahead (a collision in
  // both). The vehicles' later onsets of contact rank those plans: the ego brakes instead.
  for (const auto& [family, seed] :
       {std::pair{TrafficFamily::d40, 32U}, std::pair{TrafficFamily::l42, 12U}}) {
    Scenario s = traffic_family_scenario(family, seed);
    s.remainders = BicycleRemainders::first_period;
    const RobustPlanner planner(planner_options(s));
    const Episode episode = simulate(s, make_prediction_callback(s), {}, &planner);
    const EpisodeMetrics m = episode_metrics(episode);
    EXPECT_EQ(m.collisions, 0) << describe(seed, m);
    EXPECT_EQ(check_containment(episode).outside, 0) << describe(seed, m);
  }
}

TEST(PlannerScenarios, DISABLED_DBrakingStartAtFortyMetres) {
  // A measurement, not a requirement (docs/planner.md): D's traffic 40 m apart per lane, every
  // driver 20-40 m inside its desired gap, braking at the clip to about 11 m/s. The ego's lowest
  // target speed is 20 m/s (spec), so behind such a vehicle it must change lanes, and the
  // lane-changing traffic's boxes often cover every lane: some episodes collide.
  int collisions = 0;
  int safe_decisions = 0;
  int decisions = 0;
  for (int seed = 0; seed < 50; ++seed) {
    Scenario d = scenario_dense_traffic();
    d.traffic->spacing = 40.0;
    d.seed = static_cast<std::uint64_t>(seed);
    const RobustPlanner planner(planner_options(d));
    const Episode episode = simulate(d, {}, {}, &planner);
    const EpisodeMetrics m = episode_metrics(episode);
    collisions += m.collisions > 0 ? 1 : 0;
    for (const PlanDecision& plan : episode.plans) safe_decisions += plan.safe ? 1 : 0;
    decisions += static_cast<int>(episode.plans.size());
  }
  std::cout << "D at 40 m: " << collisions << " of 50 episodes collide; " << safe_decisions << " of "
            << decisions << " decisions found a safe sequence\n";
}

}  // namespace
}  // namespace lpvbox::highway
