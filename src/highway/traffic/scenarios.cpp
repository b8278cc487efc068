#include <lpvbox/highway/traffic/scenarios.hpp>

namespace lpvbox::highway {

namespace {

/// The target of A and B: lane 2, x = 100 m, v = v0 = 23 m/s, theta from the seed.
VehicleSpec lone_target() {
  VehicleSpec target;
  target.lane = 2;
  target.x = 100.0;
  target.v = 23.0;
  target.v0 = 23.0;
  return target;
}

}  // namespace

Scenario scenario_lone_target() {
  Scenario s;
  s.name = "A";
  s.lanes = 3;
  s.ego = EgoSpec{1, 75.0, 25.0, {}};
  s.vehicles = {lone_target()};
  return s;
}

Scenario scenario_cut_in() {
  Scenario s;
  s.name = "B";
  s.lanes = 3;
  s.ego = EgoSpec{1, 110.0, 20.0, {MetaAction::lane_right}};
  s.vehicles = {lone_target()};
  return s;
}

Scenario scenario_right_hand_traffic() {
  Scenario s;
  s.name = "C";
  s.lanes = 2;
  s.lane_model = LaneModel::right;
  s.ego = EgoSpec{1, 60.0, 25.0, {}};
  VehicleSpec target;
  target.lane = 0;
  target.x = 100.0;
  target.v = 20.0;
  target.v0 = 20.0;
  s.vehicles = {target};
  return s;
}

Scenario scenario_dense_traffic() {
  Scenario s;
  s.name = "D";
  s.lanes = 3;
  s.seed = 7;
  // The ego reacts to nobody: at 20 m/s, the lowest target speed, it stays behind traffic that
  // wants 20-28 m/s. Gaps of 80 m per lane (times 0.8-1.2: 64-96 m) are about the drivers'
  // desired gap d0 + v0 T = 60-80 m and highway-env's density for 3 lanes (about 25 m between
  // consecutive vehicles, 74 m per lane): dense, with the theta2 and theta3 terms active for the
  // vehicles drawn inside their gap. At 40 m every driver starts 20-40 m inside its gap and
  // brakes at the clip, down to about 11 m/s, below the ego's lowest target speed (the tests of
  // the predictor use that start as a stress case; docs/highway.md "Scenario D").
  s.ego = EgoSpec{1, 0.0, 20.0, {}};
  s.traffic = TrafficSpec{10, 80.0};
  return s;
}

Scenario scenario_dense_traffic_slow_ego() {
  Scenario s = scenario_dense_traffic();
  s.name = "E";
  // highway-env's density 2: every driver starts 20-40 m inside its desired gap and brakes, down
  // to about 11 m/s (see D); with target speeds down to 10 m/s the ego can follow such traffic
  // instead of having to change lanes or close in on it at 20 m/s.
  s.traffic->spacing = 40.0;
  s.ego.target_speeds = {10.0, 15.0, 20.0, 25.0, 30.0};
  return s;
}

std::vector<std::string_view> builtin_scenario_names() { return {"A", "B", "C", "D", "E"}; }

std::optional<Scenario> builtin_scenario(std::string_view name) {
  if (name == "A") return scenario_lone_target();
  if (name == "B") return scenario_cut_in();
  if (name == "C") return scenario_right_hand_traffic();
  if (name == "D") return scenario_dense_traffic();
  if (name == "E") return scenario_dense_traffic_slow_ego();
  return std::nullopt;
}

}  // namespace lpvbox::highway
