// trajectories.json beyond the spec's keys (issue 6): "planner", "metrics" and, with a planner,
// "plans", on hand-built episodes whose every value is set here and read back through nlohmann.

#include <gtest/gtest.h>

#include <lpvbox/highway/episode/episode_metrics.hpp>
#include <lpvbox/highway/episode/simulation.hpp>
#include <lpvbox/highway/output/trajectories_writer.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace lpvbox::highway {
namespace {

using nlohmann::json;

constexpr double kDt = 1.0 / 15.0;

/// Two vehicles (the ego, id 0, and the target, id 7), two steps of truth, one prediction set at
/// t0 = 0: no planner.
Episode scripted_episode() {
  Episode episode;
  episode.scenario = "hand-built";
  episode.dt = kDt;
  episode.horizon = 2.0;
  episode.horizon_steps = 30;
  episode.decision_steps = 15;
  episode.lanes = 3;
  TrafficVehicle ego;
  ego.id = 0;
  ego.role = VehicleRole::ego;
  TrafficVehicle target;
  target.id = 7;
  target.role = VehicleRole::target;
  target.theta = DriverParameters{0.3, 0.3, 2.0, 1.6, 5.0};
  episode.vehicles = {ego, target};
  episode.t = {0.0, kDt};
  episode.states = {{{75.0, 4.0, 25.0, 0.0}, {100.0, 8.0, 23.0, 0.0}},
                    {{76.0, 4.0, 25.0, 0.0}, {101.0, 8.0, 23.0, 0.0}}};
  episode.decision_indices = {0};
  TrafficPrediction prediction;
  prediction.t0 = 0.0;
  prediction.dt = kDt;
  prediction.ids = {7};
  prediction.boxes = {{StateBox{{99.0, 101.0}, {7.5, 8.5}, {22.0, 24.0}, {-0.1, 0.1}}}};
  episode.predictions = {prediction};
  return episode;
}

/// The scripted episode with one decision of a planner at t0 = 2 s.
Episode planned_episode() {
  Episode episode = scripted_episode();
  episode.predictions.front().t0 = 2.0;
  PlanDecision decision;
  decision.t0 = 2.0;
  decision.action = MetaAction::faster;
  decision.sequence = {MetaAction::faster, MetaAction::lane_left, MetaAction::idle};
  decision.value = 1.25;
  decision.safe = true;
  // MetaAction's order: lane_left, idle, lane_right, faster, slower.
  decision.action_values = {-1.0, 0.5, -std::numeric_limits<double>::infinity(), 1.25, 0.125};
  ConstrainingBox lane_right;
  lane_right.sequence = {MetaAction::lane_right, MetaAction::idle, MetaAction::slower};
  lane_right.vehicle_id = 7;
  lane_right.step = 12;
  lane_right.box = StateBox{{110.0, 112.5}, {6.0, 8.75}, {22.5, 23.5}, {-0.25, 0.0625}};
  ConstrainingBox lane_left;
  lane_left.sequence = {MetaAction::lane_left, MetaAction::lane_left, MetaAction::idle};
  lane_left.vehicle_id = 7;
  lane_left.step = 0;
  lane_left.box = StateBox{{100.0, std::numeric_limits<double>::quiet_NaN()}, {1.0, 2.0}, {3.0, 4.0},
                           {5.0, 6.0}};
  decision.constraints = {lane_right, lane_left};
  decision.plan.id = 0;
  decision.plan.states = {{125.0, 4.0, 25.0, 0.0}, {126.75, 4.0, 26.5, 0.015625}};
  decision.prediction.t0 = 2.0;
  decision.prediction.dt = kDt;
  decision.sequences = 31;
  decision.distinct_plans = 95;
  decision.latency = 0.003;
  episode.plans = {decision};
  return episode;
}

EpisodeMetrics full_metrics() {
  EpisodeMetrics metrics;
  metrics.collisions = 2;
  metrics.first_collision_time = 4.5;
  metrics.overtake_time = 7.25;
  metrics.overtake_side = "left";
  metrics.average_speed = 26.5;
  metrics.decisions = 1;
  metrics.latency_median = 0.003;
  metrics.latency_max = 0.004;
  return metrics;
}

TEST(TrajectoriesWriter, ScriptedEpisodeHasExactlyTheSpecKeys) {
  const json root = json::parse(trajectories_to_json(scripted_episode(), full_metrics()));
  std::set<std::string> keys;
  for (const auto& item : root.items()) keys.insert(item.key());
  EXPECT_EQ(keys, (std::set<std::string>{"scenario", "dt", "horizon", "predictor", "lanes",
                                         "vehicles", "truth", "predictions"}));
  EXPECT_EQ(root["predictions"][0]["boxes"]["7"][0]["x"], json::array({99.0, 101.0}));
  EXPECT_EQ(root["truth"]["states"]["7"][1], json::array({101.0, 8.0, 23.0, 0.0}));
}

TEST(TrajectoriesWriter, ModesOfTheVehiclesWithSeveralLaneHypotheses) {
  Episode episode = scripted_episode();
  // No vehicle with modes: the set has no "modes" key (the spec's keys only).
  EXPECT_FALSE(json::parse(trajectories_to_json(episode))["predictions"][0].contains("modes"));
  TrafficPrediction& prediction = episode.predictions.front();
  prediction.modes = {std::make_shared<const std::vector<PredictedMode>>(std::vector<PredictedMode>{
      PredictedMode{{2, 2}, {StateBox{{99.0, 101.0}, {7.5, 8.5}, {22.0, 24.0}, {-0.1, 0.1}}}},
      PredictedMode{{2, 1}, {StateBox{{99.0, 101.0}, {7.75, 8.25}, {22.0, 24.0}, {-0.1, 0.0}}}}})};
  const json set = json::parse(trajectories_to_json(episode))["predictions"][0];
  ASSERT_TRUE(set.contains("modes"));
  const json& modes = set["modes"]["7"];
  ASSERT_EQ(modes.size(), 2u);
  EXPECT_EQ(modes[0]["lanes"], json::array({2, 2}));
  EXPECT_EQ(modes[1]["lanes"], json::array({2, 1}));
  EXPECT_EQ(modes[1]["boxes"][0]["y"], json::array({7.75, 8.25}));
  EXPECT_EQ(modes[1]["boxes"][0]["heading"], json::array({-0.1, 0.0}));
  EXPECT_EQ(set["boxes"]["7"][0]["y"], json::array({7.5, 8.5}));  // the hull, as given
}

TEST(TrajectoriesWriter, MetricsOfEveryFieldWithNullWhereNothing) {
  const json empty = json::parse(trajectories_to_json(planned_episode(), EpisodeMetrics{}))["metrics"];
  EXPECT_EQ(empty.size(), 8U);
  EXPECT_EQ(empty["collisions"], 0);
  EXPECT_TRUE(empty["first_collision_time"].is_null());
  EXPECT_TRUE(empty["overtake_time"].is_null());
  EXPECT_TRUE(empty["overtake_side"].is_null());
  EXPECT_EQ(empty["average_speed"], 0.0);
  EXPECT_EQ(empty["decisions"], 0);
  EXPECT_TRUE(empty["latency_median"].is_null());
  EXPECT_TRUE(empty["latency_max"].is_null());

  const json full = json::parse(trajectories_to_json(planned_episode(), full_metrics()))["metrics"];
  EXPECT_EQ(full["collisions"], 2);
  EXPECT_EQ(full["first_collision_time"], 4.5);
  EXPECT_EQ(full["overtake_time"], 7.25);
  EXPECT_EQ(full["overtake_side"], "left");
  EXPECT_EQ(full["average_speed"], 26.5);
  EXPECT_EQ(full["decisions"], 1);
  EXPECT_EQ(full["latency_median"], 0.003);
  EXPECT_EQ(full["latency_max"], 0.004);
}

TEST(TrajectoriesWriter, PlansWithActionsValuesConstraintsAndThePlannedPath) {
  const json root = json::parse(trajectories_to_json(planned_episode(), full_metrics()));
  EXPECT_EQ(root["planner"], "robust");
  ASSERT_TRUE(root.contains("plans"));
  ASSERT_EQ(root["plans"].size(), 1U);
  const json& plan = root["plans"][0];
  EXPECT_EQ(plan["t0"], 2.0);
  EXPECT_EQ(plan["action"], "FASTER");
  EXPECT_EQ(plan["sequence"], json::array({"FASTER", "LANE_LEFT", "IDLE"}));
  EXPECT_EQ(plan["value"], 1.25);
  EXPECT_EQ(plan["safe"], true);
  EXPECT_EQ(plan["sequences"], 31);
  EXPECT_EQ(plan["distinct_plans"], 95);
  EXPECT_EQ(plan["latency"], 0.003);

  const json& values = plan["action_values"];
  ASSERT_EQ(values.size(), 5U);
  EXPECT_EQ(values["LANE_LEFT"], -1.0);
  EXPECT_EQ(values["IDLE"], 0.5);
  EXPECT_TRUE(values["LANE_RIGHT"].is_null());  // -infinity
  EXPECT_EQ(values["FASTER"], 1.25);
  EXPECT_EQ(values["SLOWER"], 0.125);

  ASSERT_EQ(plan["constraints"].size(), 2U);
  const json& first = plan["constraints"][0];
  EXPECT_EQ(first["sequence"], json::array({"LANE_RIGHT", "IDLE", "SLOWER"}));
  EXPECT_EQ(first["id"], 7);
  EXPECT_NEAR(first["t"].get<double>(), 2.0 + 12.0 / 15.0, 1e-12);
  EXPECT_EQ(first["box"]["x"], json::array({110.0, 112.5}));
  EXPECT_EQ(first["box"]["y"], json::array({6.0, 8.75}));
  EXPECT_EQ(first["box"]["v"], json::array({22.5, 23.5}));
  EXPECT_EQ(first["box"]["heading"], json::array({-0.25, 0.0625}));
  const json& second = plan["constraints"][1];
  EXPECT_EQ(second["sequence"][0], "LANE_LEFT");
  EXPECT_EQ(second["t"], 2.0);
  EXPECT_EQ(second["box"]["x"][0], 100.0);
  EXPECT_TRUE(second["box"]["x"][1].is_null());  // NaN

  ASSERT_EQ(plan["plan"].size(), 2U);
  EXPECT_EQ(plan["plan"][0], json::array({125.0, 4.0, 25.0, 0.0}));
  EXPECT_EQ(plan["plan"][1], json::array({126.75, 4.0, 26.5, 0.015625}));
}

}  // namespace
}  // namespace lpvbox::highway
