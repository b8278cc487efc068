// Twins of python/tests/test_highway_twins.py (issue 21): the same tests, with the same names,
// through the C++ API of the highway application; the Python file checks that both name the
// same tests, and both check the same numbers.

#include <lpvbox/errors.hpp>
#include <lpvbox/highway/episode/containment.hpp>
#include <lpvbox/highway/episode/episode_metrics.hpp>
#include <lpvbox/highway/episode/prediction_callback.hpp>
#include <lpvbox/highway/episode/simulation.hpp>
#include <lpvbox/highway/planning/robust_planner.hpp>
#include <lpvbox/highway/prediction/scenario_prediction_options.hpp>
#include <lpvbox/highway/prediction/vehicle_predictor.hpp>
#include <lpvbox/highway/traffic/scenario.hpp>
#include <lpvbox/highway/traffic/scenarios.hpp>

#include <gtest/gtest.h>

#include <algorithm>

#include <array>
#include <cstddef>
#include <optional>
#include <string>

namespace lpvbox::highway {
namespace {

Episode run(const Scenario& scenario, const RobustPlanner* planner = nullptr) {
  return simulate(scenario, make_prediction_callback(scenario), {}, planner);
}

std::array<double, 4> components(const VehicleState& z) { return {z.x, z.y, z.v, z.heading}; }
std::array<std::array<double, 2>, 4> components(const StateBox& b) {
  return {b.x, b.y, b.v, b.heading};
}

TEST(HighwayTwins, test_lone_target_episode) {
  const Episode episode = run(scenario_lone_target());
  ASSERT_EQ(episode.states.size(), 301u);  // 20 s of 1/15 s
  ASSERT_EQ(episode.states[0].size(), 2u);
  ASSERT_EQ(episode.predictions.size(), 20u);
  ASSERT_EQ(episode.predictions[0].boxes.size(), 1u);
  ASSERT_EQ(episode.predictions[0].boxes[0].size(), 31u);
  // Independently of check_containment: every true state of the target in its boxes, and the
  // novel predictor's lateral width below 1 m over 2 s (spec/highway.md, scenario A).
  long long checked = 0;
  for (std::size_t d = 0; d < episode.predictions.size(); ++d) {
    const auto s0 = static_cast<std::size_t>(episode.decision_indices[d]);
    const auto& boxes = episode.predictions[d].boxes[0];
    for (std::size_t k = 0; k < boxes.size() && s0 + k < episode.states.size(); ++k) {
      const auto z = components(episode.states[s0 + k][1]);
      const auto b = components(boxes[k]);
      for (std::size_t c = 0; c < 4; ++c) {
        EXPECT_LE(b[c][0], z[c] + 1e-9) << d << " " << k << " " << c;
        EXPECT_GE(b[c][1], z[c] - 1e-9) << d << " " << k << " " << c;
      }
      EXPECT_LT(b[1][1] - b[1][0], 1.0);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 605);
  // The overtake from the truth: the first sample at which the ego's rear (x - 2.5) is ahead of
  // the target's front (x + 2.5).
  std::optional<double> overtake;
  for (std::size_t s = 0; s < episode.states.size() && !overtake; ++s) {
    if (episode.states[s][0].x - 2.5 > episode.states[s][1].x + 2.5) overtake = episode.t[s];
  }
  const EpisodeMetrics metrics = episode_metrics(episode);
  ASSERT_TRUE(overtake && metrics.overtake_time);
  EXPECT_EQ(*metrics.overtake_time, *overtake);
  EXPECT_NEAR(*overtake, 15.0, 1e-9);
  EXPECT_EQ(metrics.overtake_side, std::optional<std::string>("left"));
  EXPECT_EQ(metrics.collisions, 0);
  EXPECT_NEAR(metrics.average_speed, 25.0, 1e-9);
}

TEST(HighwayTwins, test_unknown_scenario_key_message) {
  try {
    (void)parse_scenario(R"({"name": "x", "lanez": 3})", "bad.json");
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              "bad.json: lanez: unknown field (expected one of name, lanes, duration, horizon, "
              "dt, predictor, lane_model, seed, theta_constant, ego, vehicles, traffic)");
  }
}

TEST(HighwayTwins, test_predict_traffic_from_snapshot_equals_episode) {
  Scenario scenario = scenario_dense_traffic();
  scenario.seed = 1;
  const Episode episode = run(scenario);
  ASSERT_GT(episode.snapshots.size(), 3u);
  // The snapshot rebuilt field by field, as the Python twin builds it from arrays.
  const TrafficSnapshot& original = episode.snapshots[3];
  TrafficSnapshot snapshot;
  snapshot.t0 = original.t0;
  snapshot.lanes = original.lanes;
  snapshot.lanes_decided = original.lanes_decided;  // taken after t0's lane changes
  for (const ObservedVehicle& v : original.vehicles) {
    ObservedVehicle copy;
    copy.id = v.id;
    copy.state = v.state;
    copy.target_lane = v.target_lane;
    copy.desired_speed = v.desired_speed;
    copy.lane_changes = v.lane_changes;
    snapshot.vehicles.push_back(copy);
  }
  snapshot.ego.id = original.ego.id;
  snapshot.ego.states = original.ego.states;
  snapshot.ego.target_lanes = original.ego.target_lanes;
  const TrafficPrediction prediction = predict_traffic(snapshot, prediction_options(scenario));
  const TrafficPrediction& expected = episode.predictions[3];
  ASSERT_EQ(prediction.ids, expected.ids);
  ASSERT_EQ(prediction.boxes.size(), 10u);
  for (std::size_t i = 0; i < prediction.boxes.size(); ++i) {
    ASSERT_EQ(prediction.boxes[i].size(), 31u);
    for (std::size_t k = 0; k < prediction.boxes[i].size(); ++k) {
      EXPECT_EQ(components(prediction.boxes[i][k]), components(expected.boxes[i][k]));
    }
  }
}

TEST(HighwayTwins, test_robust_planner_first_decision) {
  const Scenario scenario = scenario_lone_target();
  const RobustPlanner planner(planner_options(scenario));
  const Episode episode = run(scenario, &planner);
  ASSERT_EQ(episode.plans.size(), 20u);
  // At t = 0 the ego's targets are the scenario's (lane 1, 25 m/s) and scenario A has no lane
  // changes: the first snapshot is what the planner saw.
  const EgoController ego(scenario.ego.lane, scenario.ego.v, scenario.ego.target_speeds);
  const PlanDecision decision = planner.decide(episode.snapshots[0], ego, episode.states[0][0]);
  EXPECT_EQ(decision.action, MetaAction::faster);
  EXPECT_EQ(decision.action, episode.plans[0].action);
  EXPECT_EQ(decision.sequence, episode.plans[0].sequence);
  EXPECT_EQ(decision.action_values, episode.plans[0].action_values);
  EXPECT_TRUE(decision.safe);
  // The chosen action has the largest value.
  EXPECT_EQ(decision.action_values[3],
            *std::max_element(decision.action_values.begin(), decision.action_values.end()));
  const EpisodeMetrics metrics = episode_metrics(episode);
  EXPECT_EQ(metrics.collisions, 0);
  EXPECT_EQ(metrics.decisions, 20);
  ASSERT_TRUE(metrics.overtake_time);
  EXPECT_NEAR(*metrics.overtake_time, 4.8, 1e-9);
}

TEST(HighwayTwins, test_dense_traffic_robust_seed_5) {
  Scenario scenario = scenario_dense_traffic();
  scenario.seed = 5;
  const RobustPlanner planner(planner_options(scenario));
  const Episode episode = run(scenario, &planner);
  const EpisodeMetrics metrics = episode_metrics(episode);
  const ContainmentReport report = check_containment(episode);
  EXPECT_EQ(metrics.collisions, 0);
  // The time average of the ego's speed, by the trapezoid rule over the truth (by hand here).
  double area = 0.0;
  for (std::size_t k = 0; k + 1 < episode.states.size(); ++k)
    area += 0.5 * (episode.states[k][0].v + episode.states[k + 1][0].v) * (episode.t[k + 1] - episode.t[k]);
  EXPECT_NEAR(metrics.average_speed, area / (episode.t.back() - episode.t.front()), 1e-9);
  EXPECT_GT(metrics.average_speed, 15.0);  // it keeps moving in dense traffic
  EXPECT_EQ(report.checked, 3200);
  EXPECT_EQ(report.outside, 0);
  long long safe = 0;
  for (const PlanDecision& plan : episode.plans) safe += plan.safe ? 1 : 0;
  EXPECT_EQ(safe, 20);
}

}  // namespace
}  // namespace lpvbox::highway
