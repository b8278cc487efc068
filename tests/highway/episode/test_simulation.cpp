// The true traffic simulation: closed forms where the traffic is trivial, the cut-in of
// scenario B by hand, lane changes, the ego's plan equal to the truth, determinism for a seed,
// the containment check, and trajectories.json with exactly the fields of spec/highway.md.

#include <gtest/gtest.h>

#include <lpvbox/errors.hpp>
#include <lpvbox/highway/episode/containment.hpp>
#include <lpvbox/highway/episode/prediction_callback.hpp>
#include <lpvbox/highway/traffic/scenarios.hpp>
#include <lpvbox/highway/episode/simulation.hpp>
#include <lpvbox/highway/output/trajectories_writer.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <set>
#include <string>

namespace lpvbox::highway {
namespace {

using nlohmann::json;

constexpr double kDt = 1.0 / 15.0;

/// Boxes of half-width `slack` around a vehicle driving straight at constant speed from its
/// observed state: x0 + v k dt, y0, v, heading (the exact motion of a lone vehicle at v = v0 on
/// its lane centre).
TrafficPrediction straight_line_boxes(const TrafficSnapshot& snapshot, double slack,
                                      long long steps) {
  TrafficPrediction prediction;
  prediction.t0 = snapshot.t0;
  prediction.dt = kDt;
  for (const ObservedVehicle& vehicle : snapshot.vehicles) {
    prediction.ids.push_back(vehicle.id);
    std::vector<StateBox> boxes;
    for (long long k = 0; k <= steps; ++k) {
      const double x = vehicle.state.x + vehicle.state.v * static_cast<double>(k) * kDt;
      StateBox box;
      box.x = {x - slack, x + slack};
      box.y = {vehicle.state.y - slack, vehicle.state.y + slack};
      box.v = {vehicle.state.v - slack, vehicle.state.v + slack};
      box.heading = {vehicle.state.heading - slack, vehicle.state.heading + slack};
      boxes.push_back(box);
    }
    prediction.boxes.push_back(boxes);
  }
  return prediction;
}

TEST(Simulation, LoneVehiclesDriveStraightAtConstantSpeed) {
  // Scenario A: the target (lane 2, v = v0 = 23, on its centre) has no front vehicle, so
  // a = 0 and psi' = 0: x = 100 + 23 t, y = 8. The ego (lane 1, 25 m/s = its target speed)
  // likewise: x = 75 + 25 t, y = 4.
  const Episode episode = simulate(scenario_lone_target(), {});
  ASSERT_EQ(episode.t.size(), 301U);  // 20 s of 1/15 s
  EXPECT_NEAR(episode.t.back(), 20.0, 1e-12);
  for (std::size_t s = 0; s < episode.t.size(); s += 37) {
    const double t = episode.t[s];
    EXPECT_NEAR(episode.states[s][1].x, 100.0 + 23.0 * t, 1e-9);
    EXPECT_EQ(episode.states[s][1].y, 8.0);
    EXPECT_EQ(episode.states[s][1].v, 23.0);
    EXPECT_NEAR(episode.states[s][0].x, 75.0 + 25.0 * t, 1e-9);
    EXPECT_EQ(episode.states[s][0].y, 4.0);
  }
  // Decisions at t = 0, 1, ..., 19 s.
  ASSERT_EQ(episode.decision_indices.size(), 20U);
  EXPECT_EQ(episode.decision_indices[3], 45);
  EXPECT_TRUE(episode.predictions.empty());
  EXPECT_EQ(episode.vehicles[0].role, VehicleRole::ego);
  EXPECT_EQ(episode.vehicles[1].role, VehicleRole::target);
}

TEST(Simulation, CutInMakesTheTargetBrake) {
  // Scenario B: at t = 0 the ego targets lane 2, so it is the target's front vehicle: with
  // gap 10 m and speeds 20 < 23, a = 0 + theta2 (-3) + theta3 (10 - (10 + 57.5)) <= -3 (0.15) -
  // 57.5 (1) < -6 for every theta in Pi: saturated at -6 for as long as the gap term stays below
  // -6 / theta3 (the first step at least), so v(dt) = 23 - 6 dt.
  const Episode episode = simulate(scenario_cut_in(), {});
  EXPECT_EQ(episode.target_lanes[0][0], 2);
  EXPECT_NEAR(episode.states[1][1].v, 23.0 - 6.0 * kDt, 1e-9);
  EXPECT_LT(episode.states[15][1].v, 23.0 - 3.0);
  // The ego reaches its new lane: within 0.1 m of y = 8 after 5 s.
  EXPECT_NEAR(episode.states[75][0].y, 8.0, 0.1);
}

TEST(Simulation, TheEgoPlanIsTheTruth) {
  // B changes the ego's lane at t = 0; a script with later actions checks the plan applies
  // them at the decision times inside the horizon.
  Scenario scenario = scenario_cut_in();
  scenario.ego.actions = {MetaAction::idle, MetaAction::lane_right, MetaAction::faster,
                          MetaAction::lane_left, MetaAction::slower};
  const Episode episode = simulate(scenario, {});
  ASSERT_EQ(episode.snapshots.size(), episode.decision_indices.size());
  for (std::size_t p = 0; p < episode.snapshots.size(); ++p) {
    const EgoPlan& plan = episode.snapshots[p].ego;
    ASSERT_EQ(plan.states.size(), 31U);
    ASSERT_EQ(plan.target_lanes.size(), 31U);
    for (std::size_t k = 0; k < plan.states.size(); ++k) {
      const auto s = static_cast<std::size_t>(episode.decision_indices[p]) + k;
      if (s >= episode.states.size()) break;
      EXPECT_EQ(plan.states[k].x, episode.states[s][0].x) << p << " " << k;
      EXPECT_EQ(plan.states[k].y, episode.states[s][0].y) << p << " " << k;
      EXPECT_EQ(plan.states[k].v, episode.states[s][0].v) << p << " " << k;
      EXPECT_EQ(plan.states[k].heading, episode.states[s][0].heading) << p << " " << k;
      EXPECT_EQ(plan.target_lanes[k], episode.target_lanes[s][0]) << p << " " << k;
    }
  }
  // The script: lane 1 until t = 1, lane 2 from t = 1, lane 1 from t = 3.
  EXPECT_EQ(episode.target_lanes[14][0], 1);
  EXPECT_EQ(episode.target_lanes[15][0], 2);
  EXPECT_EQ(episode.target_lanes[45][0], 1);
}

TEST(Simulation, WithAPlannerTheEgoFollowsItsDecisions) {
  // Scenario A with the robust planner: one decision per second; the ego's truth over each
  // decision period is the decision's plan bit for bit (step_ego, the same integration), the
  // target lane in force is the plan's, and the snapshot's ego plan (for the prediction
  // callback) follows the planned sequence: the decision's plan over the 2 s horizon.
  const Scenario scenario = scenario_lone_target();
  const RobustPlanner planner(planner_options(scenario));
  const Episode episode = simulate(scenario, {}, {}, &planner);
  ASSERT_EQ(episode.plans.size(), 20U);
  ASSERT_EQ(episode.snapshots.size(), 20U);
  for (std::size_t p = 0; p < episode.plans.size(); ++p) {
    const PlanDecision& decision = episode.plans[p];
    EXPECT_DOUBLE_EQ(decision.t0, static_cast<double>(p));
    ASSERT_EQ(decision.plan.states.size(), 46U);
    EXPECT_EQ(decision.action, decision.sequence.front());
    const auto s0 = static_cast<std::size_t>(episode.decision_indices[p]);
    for (std::size_t k = 0; k <= 15 && s0 + k < episode.states.size(); ++k) {
      EXPECT_EQ(decision.plan.states[k].x, episode.states[s0 + k][0].x) << p << " " << k;
      EXPECT_EQ(decision.plan.states[k].y, episode.states[s0 + k][0].y) << p << " " << k;
      EXPECT_EQ(decision.plan.states[k].v, episode.states[s0 + k][0].v) << p << " " << k;
      EXPECT_EQ(decision.plan.states[k].heading, episode.states[s0 + k][0].heading)
          << p << " " << k;
      if (k < 15) {
        EXPECT_EQ(decision.plan.target_lanes[k], episode.target_lanes[s0 + k][0]);
      }
    }
    const EgoPlan& snapshot_plan = episode.snapshots[p].ego;
    ASSERT_EQ(snapshot_plan.states.size(), 31U);
    for (std::size_t k = 0; k < snapshot_plan.states.size(); ++k) {
      EXPECT_EQ(snapshot_plan.states[k].x, decision.plan.states[k].x) << p << " " << k;
      EXPECT_EQ(snapshot_plan.states[k].y, decision.plan.states[k].y) << p << " " << k;
      EXPECT_EQ(snapshot_plan.target_lanes[k], decision.plan.target_lanes[k]) << p << " " << k;
    }
  }
  // The script is ignored: A's is empty (IDLE), the planner does not idle at t = 0 behind a
  // slower target (it speeds up).
  EXPECT_NE(episode.plans[0].action, MetaAction::idle);
}

TEST(Simulation, APlannerMustIntegrateTheEgoAsTheSimulation) {
  const Scenario scenario = scenario_lone_target();
  PlannerOptions options = planner_options(scenario);
  options.substeps = 5;
  const RobustPlanner planner(options);
  EXPECT_THROW((void)simulate(scenario, {}, {}, &planner), InputError);
}

TEST(Simulation, SnapshotDescribesTheOthers) {
  const Episode episode = simulate(scenario_lone_target(), {});
  const TrafficSnapshot& snap = episode.snapshots[2];
  EXPECT_DOUBLE_EQ(snap.t0, 2.0);
  EXPECT_EQ(snap.lanes, 3);
  ASSERT_EQ(snap.vehicles.size(), 1U);
  EXPECT_EQ(snap.vehicles[0].id, 1);
  EXPECT_EQ(snap.vehicles[0].target_lane, 2);
  EXPECT_EQ(snap.vehicles[0].desired_speed, 23.0);
  EXPECT_FALSE(snap.vehicles[0].lane_changes);
  EXPECT_EQ(snap.vehicles[0].state.x, episode.states[30][1].x);
  EXPECT_EQ(snap.ego.id, 0);
}

TEST(Simulation, TheEgoMovesAlongTheScenariosTargetSpeeds) {
  // spec/highway.md "Ego vehicle": target speeds {12, 17, 22}; the start speed 19 snaps to 17
  // (|19 - 17| = 2 < |19 - 22| = 3). SLOWER at t = 0 targets 12, SLOWER at t = 1 keeps the
  // lowest; the ego brakes at 6 m/s^2 to 15.6 m/s (t = 0.57 s), then v = 12 + 3.6
  // e^{-(t - 0.57)/0.6}: 12 within 1e-6 at t = 10. FASTER at t = 10, 11, 12: 17, 22, then the
  // highest kept; at t = 20 the speed is 22 within 5 e^{-8/0.6} < 1e-5.
  Scenario scenario;
  scenario.lanes = 1;
  scenario.ego = EgoSpec{0, 0.0, 19.0, {}};
  scenario.ego.target_speeds = {12.0, 17.0, 22.0};
  scenario.ego.actions.assign(13, MetaAction::idle);
  scenario.ego.actions[0] = MetaAction::slower;
  scenario.ego.actions[1] = MetaAction::slower;
  scenario.ego.actions[10] = MetaAction::faster;
  scenario.ego.actions[11] = MetaAction::faster;
  scenario.ego.actions[12] = MetaAction::faster;
  const Episode episode = simulate(scenario, {});
  EXPECT_EQ(episode.vehicles[0].desired_speed, 17.0);
  ASSERT_EQ(episode.states.size(), 301U);
  EXPECT_NEAR(episode.states[1][0].v, 19.0 - 6.0 * kDt, 1e-9);  // saturated braking
  EXPECT_NEAR(episode.states[150][0].v, 12.0, 1e-6);
  EXPECT_NEAR(episode.states[300][0].v, 22.0, 1e-5);
  // The snapshot at t = 10 plans FASTER at t = 11 and 12 along the list: its speed at t0 + 2 s
  // (17 for 1 s from 12, then 22 for 1 s) is above 17.
  EXPECT_GT(episode.snapshots[10].ego.states.back().v, 17.0);
  EXPECT_EQ(episode.snapshots[10].ego.states.back().v, episode.states[180][0].v);
}

TEST(Simulation, LaneChangeAroundASlowVehicle) {
  // Vehicle 1 (v = 25, v0 = 30) behind the slow vehicle 2 (x = 40, v = v0 = 20) in lane 1,
  // lanes 0 and 2 free (the ego far behind in lane 2): at t = 0 it gains 1.5 + 65 on either side
  // (test_lane_change.cpp, nominal theta) and takes the left one, lane 0.
  Scenario scenario;
  scenario.duration = 3.0;
  scenario.ego = EgoSpec{2, -500.0, 25.0, {}};
  scenario.vehicles = {VehicleSpec{1, 0.0, 25.0, 30.0, kNominalTheta, true},
                       VehicleSpec{1, 40.0, 20.0, 20.0, kNominalTheta, false}};
  const Episode episode = simulate(scenario, {});
  EXPECT_EQ(episode.target_lanes[0][1], 0);
  EXPECT_EQ(episode.target_lanes[0][2], 1);
  EXPECT_EQ(episode.snapshots[0].vehicles[0].target_lane, 0);
  EXPECT_TRUE(episode.snapshots[0].vehicles[0].lane_changes);
  EXPECT_LT(episode.states.back()[1].y, 1.0);  // in lane 0 after 3 s
}

TEST(Simulation, RandomTrafficIsDeterministicForASeed) {
  const Scenario d = scenario_dense_traffic();
  const Episode first = simulate(d, {});
  const Episode second = simulate(d, {});
  ASSERT_EQ(first.vehicles.size(), 11U);
  ASSERT_EQ(first.states.size(), second.states.size());
  for (std::size_t s = 0; s < first.states.size(); ++s) {
    for (std::size_t i = 0; i < first.vehicles.size(); ++i) {
      ASSERT_EQ(first.states[s][i].x, second.states[s][i].x);
      ASSERT_EQ(first.states[s][i].y, second.states[s][i].y);
      ASSERT_EQ(first.states[s][i].v, second.states[s][i].v);
    }
  }
  EXPECT_EQ(trajectories_to_json(first), trajectories_to_json(second));
  Scenario other = d;
  other.seed = 8;
  const std::vector<TrafficVehicle> a = build_traffic(d);
  const std::vector<TrafficVehicle> b = build_traffic(other);
  EXPECT_NE(a[1].theta, b[1].theta);
}

TEST(Simulation, RandomTrafficAsDocumented) {
  const std::vector<TrafficVehicle> vehicles = build_traffic(scenario_dense_traffic());
  ASSERT_EQ(vehicles.size(), 11U);
  std::vector<double> last(3, 0.0);  // the ego's x
  for (std::size_t i = 1; i < vehicles.size(); ++i) {
    const TrafficVehicle& v = vehicles[i];
    EXPECT_EQ(v.id, static_cast<int>(i));
    ASSERT_TRUE(v.theta.has_value());
    EXPECT_TRUE(ParameterBox::contains(*v.theta));
    EXPECT_TRUE(v.lane_changes);
    EXPECT_GE(v.desired_speed, 20.0);
    EXPECT_LE(v.desired_speed, 28.0);
    EXPECT_EQ(v.initial.v, v.desired_speed);
    ASSERT_TRUE(v.lane >= 0 && v.lane < 3);
    EXPECT_EQ(v.initial.y, 4.0 * v.lane);
    // Gap to the previous vehicle of the lane: D's 80 m times [0.8, 1.2].
    const double gap = v.initial.x - last[static_cast<std::size_t>(v.lane)];
    EXPECT_GE(gap, 64.0 - 1e-9);
    EXPECT_LE(gap, 96.0 + 1e-9);
    last[static_cast<std::size_t>(v.lane)] = v.initial.x;
  }
  EXPECT_EQ(vehicles[1].role, VehicleRole::target);
  EXPECT_EQ(vehicles[2].role, VehicleRole::other);
}

TEST(Containment, CountsAndLocatesMisses) {
  // A's target moves exactly along x = x0 + 23 t: boxes of half-width 1e-6 around that contain
  // it; boxes shifted by 0.5 m in x miss it by 0.5 m minus the half-width.
  const long long steps = 30;
  const Episode good = simulate(scenario_lone_target(), [](const TrafficSnapshot& s) {
    return straight_line_boxes(s, 1e-6, steps);
  });
  const ContainmentReport ok = check_containment(good);
  // 20 decisions of 31 boxes, except the last: t0 = 19 s reaches only 16 steps (to 20 s).
  EXPECT_EQ(ok.checked, 19 * 31 + 16);
  EXPECT_EQ(ok.outside, 0);
  EXPECT_FALSE(ok.worst.has_value());

  const Episode bad = simulate(scenario_lone_target(), [](const TrafficSnapshot& s) {
    TrafficPrediction p = straight_line_boxes(s, 1e-6, steps);
    for (auto& box : p.boxes[0]) {
      box.x[0] += 0.5;
      box.x[1] += 0.5;
    }
    return p;
  });
  const ContainmentReport miss = check_containment(bad);
  EXPECT_EQ(miss.outside, miss.checked);
  ASSERT_TRUE(miss.worst.has_value());
  EXPECT_EQ(miss.worst->component, "x");
  EXPECT_EQ(miss.worst->id, 1);
  EXPECT_NEAR(miss.worst->excess, 0.5 - 1e-6, 1e-8);
}

TEST(Containment, WithAPlannerOnlyUpToTheNextDecision) {
  // A with the robust planner and the novel predictor: each prediction assumes the sequence just
  // planned, followed until the next decision (15 steps later): boxes k = 0..15 of 20
  // decisions, the last (t0 = 19 s) reaching exactly to 20 s; and the truth inside all of them.
  const Scenario scenario = scenario_lone_target();
  const RobustPlanner planner(planner_options(scenario));
  const Episode episode = simulate(scenario, make_prediction_callback(scenario), {}, &planner);
  const ContainmentReport report = check_containment(episode);
  EXPECT_EQ(report.checked, 20 * 16);
  EXPECT_EQ(report.outside, 0) << (report.worst ? report.worst->component : "");
}

TEST(TrajectoriesWriter, ExactlyTheFieldsOfTheSpec) {
  const Episode episode = simulate(
      scenario_cut_in(), [](const TrafficSnapshot& s) { return straight_line_boxes(s, 0.5, 30); });
  const json root = json::parse(trajectories_to_json(episode));
  const auto keys = [](const json& object) {
    std::set<std::string> out;
    for (const auto& item : object.items()) out.insert(item.key());
    return out;
  };
  using Keys = std::set<std::string>;
  EXPECT_EQ(keys(root), (Keys{"scenario", "dt", "horizon", "predictor", "lanes", "vehicles",
                              "truth", "predictions"}));
  EXPECT_EQ(root["scenario"], "B");
  EXPECT_DOUBLE_EQ(root["dt"].get<double>(), kDt);
  EXPECT_EQ(root["horizon"], 2.0);
  EXPECT_EQ(root["predictor"], "novel");
  EXPECT_EQ(root["lanes"], 3);
  ASSERT_EQ(root["vehicles"].size(), 2U);
  for (const json& v : root["vehicles"]) EXPECT_EQ(keys(v), (Keys{"id", "role", "theta"}));
  EXPECT_EQ(root["vehicles"][0]["role"], "ego");
  EXPECT_TRUE(root["vehicles"][0]["theta"].is_null());
  EXPECT_EQ(root["vehicles"][1]["role"], "target");
  EXPECT_EQ(root["vehicles"][1]["theta"].size(), 5U);
  EXPECT_EQ(keys(root["truth"]), (Keys{"t", "states"}));
  EXPECT_EQ(root["truth"]["t"].size(), 301U);
  EXPECT_EQ(keys(root["truth"]["states"]), (Keys{"0", "1"}));
  const json& row = root["truth"]["states"]["1"][1];
  ASSERT_EQ(row.size(), 4U);
  EXPECT_EQ(row[2].get<double>(), episode.states[1][1].v);
  ASSERT_EQ(root["predictions"].size(), 20U);
  const json& prediction = root["predictions"][1];
  EXPECT_EQ(keys(prediction), (Keys{"t0", "boxes"}));
  EXPECT_DOUBLE_EQ(prediction["t0"].get<double>(), 1.0);
  EXPECT_EQ(keys(prediction["boxes"]), (Keys{"1"}));
  ASSERT_EQ(prediction["boxes"]["1"].size(), 31U);
  const json& box = prediction["boxes"]["1"][0];
  EXPECT_EQ(keys(box), (Keys{"x", "y", "v", "heading"}));
  EXPECT_EQ(box["x"].size(), 2U);
  EXPECT_EQ(box["x"][0].get<double>(), episode.predictions[1].boxes[0][0].x[0]);
}

}  // namespace
}  // namespace lpvbox::highway
