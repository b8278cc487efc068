// The scenario reader against spec/highway.md "Scenario file": defaults, every malformed
// scenario an InputError naming the file, the JSON path and expected-versus-got, and the
// example files equal to the built-in scenarios A-E.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <lpvbox/errors.hpp>
#include <lpvbox/highway/traffic/scenario.hpp>
#include <lpvbox/highway/traffic/scenarios.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#ifndef LPVBOX_SOURCE_DIR
#error "LPVBOX_SOURCE_DIR must be defined (as a string literal) to find examples/scenarios/"
#endif

namespace lpvbox::highway {
namespace {

using nlohmann::json;
using testing::ContainsRegex;
using testing::ThrowsMessage;

constexpr const char* kBase = R"({
  "name": "base", "lanes": 3, "duration": 10, "horizon": 2, "predictor": "novel",
  "lane_model": "model", "seed": 3, "theta_constant": true,
  "ego": {"lane": 1, "x": 0, "v": 25, "actions": ["IDLE", "LANE_LEFT"]},
  "vehicles": [{"lane": 2, "x": 30, "v": 23, "v0": 24, "theta": [0.3, 0.3, 2, 1.6, 5],
                "lane_changes": true}],
  "traffic": {"count": 2, "spacing": 30}
})";

std::string patched(const char* patch) {
  json base = json::parse(kBase);
  base.merge_patch(json::parse(patch));
  return base.dump();
}

/// Parsing `text` (as file "s.json") throws an InputError matching `pattern`.
void expect_error(const std::string& text, const std::string& pattern) {
  EXPECT_THAT([&] { static_cast<void>(parse_scenario(text, "s.json")); },
              ThrowsMessage<InputError>(ContainsRegex(pattern)))
      << text;
}

TEST(ScenarioReader, ReadsEveryField) {
  const Scenario s = parse_scenario(kBase, "s.json");
  EXPECT_EQ(s.name, "base");
  EXPECT_EQ(s.lanes, 3);
  EXPECT_DOUBLE_EQ(s.duration, 10.0);
  EXPECT_DOUBLE_EQ(s.horizon, 2.0);
  EXPECT_EQ(s.seed, 3U);
  EXPECT_EQ(s.ego.lane, 1);
  ASSERT_EQ(s.ego.actions.size(), 2U);
  EXPECT_EQ(s.ego.actions[1], MetaAction::lane_left);
  ASSERT_EQ(s.vehicles.size(), 1U);
  EXPECT_DOUBLE_EQ(s.vehicles[0].v0, 24.0);
  ASSERT_TRUE(s.vehicles[0].theta.has_value());
  EXPECT_DOUBLE_EQ((*s.vehicles[0].theta)[3], 1.6);
  EXPECT_TRUE(s.vehicles[0].lane_changes);
  ASSERT_TRUE(s.traffic.has_value());
  EXPECT_EQ(s.traffic->count, 2);
}

TEST(ScenarioReader, DefaultsOfTheSpec) {
  const Scenario s = parse_scenario(R"({"ego": {"lane": 0, "x": 5, "v": 20}})", "s.json");
  EXPECT_EQ(s.lanes, 3);
  EXPECT_DOUBLE_EQ(s.duration, 20.0);
  EXPECT_DOUBLE_EQ(s.horizon, 2.0);
  EXPECT_DOUBLE_EQ(s.dt, 1.0 / 15.0);
  EXPECT_EQ(s.predictor, Method::novel);
  EXPECT_EQ(s.lane_model, LaneModel::model);
  EXPECT_EQ(s.remainders, BicycleRemainders::off);  // not a field of the file
  EXPECT_TRUE(s.vehicles.empty());
  EXPECT_FALSE(s.traffic.has_value());
  // v0 defaults to v, theta to a draw, lane changes off.
  const Scenario t = parse_scenario(
      R"({"ego": {"lane": 0, "x": 5, "v": 20}, "vehicles": [{"lane": 1, "x": 9, "v": 21}]})",
      "s.json");
  EXPECT_DOUBLE_EQ(t.vehicles[0].v0, 21.0);
  EXPECT_FALSE(t.vehicles[0].theta.has_value());
  EXPECT_FALSE(t.vehicles[0].lane_changes);
}

TEST(ScenarioReader, TheRemaindersAreNamedAsTheCommandLineNamesThem) {
  // As lpvbox highway --remainders off|first-period|on names them
  // (apps/lpvbox/highway_command.cpp).
  EXPECT_EQ(bicycle_remainders_from_string("off"), BicycleRemainders::off);
  EXPECT_EQ(bicycle_remainders_from_string("first-period"), BicycleRemainders::first_period);
  EXPECT_EQ(bicycle_remainders_from_string("on"), BicycleRemainders::on);
  EXPECT_EQ(bicycle_remainders_from_string("first_period"), std::nullopt);
  EXPECT_EQ(bicycle_remainders_from_string("On"), std::nullopt);
  EXPECT_EQ(to_string(BicycleRemainders::first_period), "first-period");
}

TEST(ScenarioReader, UnknownKeysAreErrors) {
  expect_error(patched(R"({"speed": 3})"), R"(^s\.json: speed: unknown field \(expected one of)");
  expect_error(patched(R"({"ego": {"heading": 0}})"), R"(^s\.json: ego\.heading: unknown field)");
  expect_error(patched(R"({"traffic": {"density": 1}})"), R"(^s\.json: traffic\.density: unknown)");
  json base = json::parse(kBase);
  base["vehicles"][0]["speed"] = 3;
  expect_error(base.dump(), R"(^s\.json: vehicles\[0\]\.speed: unknown field \(expected one of lane, x, v, v0, theta, lane_changes\))");
}

TEST(ScenarioReader, NotJsonIsLocated) {
  expect_error("{\"lanes\": 3,\n \"dt\": }",
               R"(^s\.json: \(root\): expected JSON, got parse error at line 2, column 8: )");
  // nlohmann refuses 1e400 (it would be infinity); the reader locates the literal.
  expect_error("{\"name\": \"1e400\",\n \"duration\": 1e400}",
               R"(^s\.json: \(root\): expected JSON with finite numbers, got number overflow at )"
               R"(line 2, column 14: 1e400)");
}

TEST(ScenarioReader, WrongTypes) {
  expect_error(patched(R"({"lanes": "3"})"),
               R"(^s\.json: lanes: expected an integer in \[1, 20\], got "3"$)");
  expect_error(patched(R"({"lanes": 2.5})"), R"(^s\.json: lanes: expected an integer .*got 2\.5$)");
  expect_error(patched(R"({"ego": {"x": true}})"),
               R"(^s\.json: ego\.x: expected a number in \[-1e\+07, 1e\+07\], got true$)");
  expect_error(patched(R"({"ego": {"actions": "IDLE"}})"),
               R"(^s\.json: ego\.actions: expected an array of actions .*got "IDLE"$)");
  expect_error(patched(R"({"ego": {"actions": ["IDLE", "JUMP"]}})"),
               R"(^s\.json: ego\.actions\[1\]: expected "LANE_LEFT", .*got "JUMP"$)");
  expect_error(patched(R"({"vehicles": {"lane": 0}})"),
               R"(^s\.json: vehicles: expected an array of vehicles, got an object$)");
  expect_error(patched(R"({"theta_constant": 1})"),
               R"(^s\.json: theta_constant: expected true or false, got 1$)");
  expect_error(patched(R"({"predictor": "exact"})"),
               R"(^s\.json: predictor: expected "novel", "naive" or "subdivision", got "exact"$)");
  expect_error(patched(R"({"lane_model": 2})"),
               R"(^s\.json: lane_model: expected "model", "right" or "all", got 2$)");
  expect_error(patched(R"({"seed": -1})"), R"(^s\.json: seed: expected an integer .*got -1$)");
  expect_error("[1, 2]", R"(^s\.json: \(root\): expected a JSON object \(a highway scenario\))");
  expect_error("{\"ego\": ", R"(^s\.json: \(root\): expected JSON, got parse error at line 1)");
}

TEST(ScenarioReader, MissingFields) {
  expect_error(R"({"lanes": 2})", R"(^s\.json: ego: expected .*got nothing \(missing field\)$)");
  expect_error(patched(R"({"ego": {"v": null}})"),
               R"(^s\.json: ego\.v: expected a speed \[m/s\], got nothing \(missing field\)$)");
}

TEST(ScenarioReader, OutOfRangeValues) {
  expect_error(patched(R"({"ego": {"lane": 3}})"),
               R"(^s\.json: ego\.lane: expected a lane index in \[0, 2\] \(the road has 3 lanes\), got 3$)");
  json base = json::parse(kBase);
  base["vehicles"][0]["lane"] = -1;
  expect_error(base.dump(), R"(^s\.json: vehicles\[0\]\.lane: expected a lane index in \[0, 2\].*got -1$)");
  // The lane count read first bounds the lanes.
  expect_error(patched(R"({"lanes": 2})"), R"(^s\.json: vehicles\[0\]\.lane: .*\[0, 1\] \(the road has 2 lanes\), got 2$)");
  expect_error(patched(R"({"ego": {"v": 0}})"),
               R"(^s\.json: ego\.v: expected a number in \(0, 100\], got 0$)");
  expect_error(patched(R"({"lanes": 0})"), R"(^s\.json: lanes: expected an integer in \[1, 20\], got 0$)");
  expect_error(patched(R"({"duration": 0.01})"),
               R"(^s\.json: duration: expected a whole number of steps of dt = 0\.0666)");
  expect_error(patched(R"({"dt": 0.3})"), R"(^s\.json: dt: expected a step that divides 1 s)");
  expect_error(patched(R"({"horizon": -2})"), R"(^s\.json: horizon: expected a number in \(0, 60\], got -2$)");
  expect_error(patched(R"({"traffic": {"spacing": 5}})"),
               R"(^s\.json: traffic\.spacing: expected a number in \[10, 10000\], got 5$)");
  expect_error(patched(R"({"predictor": "subdivision", "theta_constant": false})"),
               R"(^s\.json: predictor: expected "novel" or "naive" when theta_constant is false)");
}

TEST(ScenarioReader, ThetaOutsidePi) {
  const auto with_theta = [](const char* theta) {
    json base = json::parse(kBase);
    base["vehicles"][0]["theta"] = json::parse(theta);
    return base.dump();
  };
  expect_error(with_theta("[0.5, 0.3, 2, 1.6, 5]"),
               R"(^s\.json: vehicles\[0\]\.theta\[0\]: expected theta1 in Pi, \[0\.15, 0\.45\], got 0\.5$)");
  expect_error(with_theta("[0.3, 0.3, 3.5, 1.6, 5]"),
               R"(^s\.json: vehicles\[0\]\.theta\[2\]: expected theta3 in Pi, \[1, 3\], got 3\.5$)");
  expect_error(with_theta("[0.3, 0.3, 2, 1.6, 5.2]"),
               R"(^s\.json: vehicles\[0\]\.theta\[4\]: expected theta5 in Pi, \[4\.93, 5\.07\], got 5\.2$)");
  expect_error(with_theta("[0.3, 0.3, 2, 2, 5]"),
               R"(^s\.json: vehicles\[0\]\.theta\[3\]: expected theta4 theta5 in Pi, \[6\.83, 9\.83\], got 2 \* 5 = 10$)");
  expect_error(with_theta("[0.3, 0.3, 2]"),
               R"(^s\.json: vehicles\[0\]\.theta: expected an array of 5 numbers)");
}

TEST(ScenarioReader, TargetSpeeds) {
  // spec/highway.md "Ego vehicle": default [20, 25, 30]; the ego's object takes its own list.
  EXPECT_EQ(parse_scenario(kBase, "s.json").ego.target_speeds, (std::vector<double>{20, 25, 30}));
  EXPECT_EQ(parse_scenario(patched(R"({"ego": {"target_speeds": [10, 12.5, 30]}})"), "s.json")
                .ego.target_speeds,
            (std::vector<double>{10, 12.5, 30}));
  EXPECT_EQ(parse_scenario(patched(R"({"ego": {"target_speeds": [22]}})"), "s.json")
                .ego.target_speeds,
            (std::vector<double>{22}));
  const std::string list = R"(expected a non-empty array of at most 16 target speeds \[m/s\], )"
                           R"(strictly ascending, got )";
  expect_error(patched(R"({"ego": {"target_speeds": 25}})"),
               R"(^s\.json: ego\.target_speeds: )" + list + "25$");
  expect_error(patched(R"({"ego": {"target_speeds": []}})"),
               R"(^s\.json: ego\.target_speeds: )" + list + "an empty array$");
  expect_error(patched(R"({"ego": {"target_speeds": {"low": 10}}})"),
               R"(^s\.json: ego\.target_speeds: )" + list + "an object$");
  json many = json::parse(kBase);
  for (int i = 1; i <= 17; ++i) many["ego"]["target_speeds"].push_back(i);
  expect_error(many.dump(), R"(^s\.json: ego\.target_speeds: )" + list + "an array of 17 elements$");
  expect_error(patched(R"({"ego": {"target_speeds": [20, 25, 25]}})"),
               R"(^s\.json: ego\.target_speeds\[2\]: expected a speed above )"
               R"(ego\.target_speeds\[1\] = 25 \(the list ascends strictly\), got 25$)");
  expect_error(patched(R"({"ego": {"target_speeds": [30, 20]}})"),
               R"(^s\.json: ego\.target_speeds\[1\]: expected a speed above )"
               R"(ego\.target_speeds\[0\] = 30 .*got 20$)");
  expect_error(patched(R"({"ego": {"target_speeds": [10, 0, 20]}})"),
               R"(^s\.json: ego\.target_speeds\[1\]: expected a number in \(0, 100\], got 0$)");
  expect_error(patched(R"({"ego": {"target_speeds": [-5]}})"),
               R"(^s\.json: ego\.target_speeds\[0\]: expected a number in \(0, 100\], got -5$)");
  expect_error(patched(R"({"ego": {"target_speeds": [10, 20, 150]}})"),
               R"(^s\.json: ego\.target_speeds\[2\]: expected a number in \(0, 100\], got 150$)");
  expect_error(patched(R"({"ego": {"target_speeds": [10, "fast"]}})"),
               R"(^s\.json: ego\.target_speeds\[1\]: expected a number in \(0, 100\], got "fast"$)");
  expect_error(patched(R"({"ego": {"target_speeds": [10, null]}})"),
               R"(^s\.json: ego\.target_speeds\[1\]: expected a number in \(0, 100\], got null$)");
  // The message names the key a typo missed.
  expect_error(patched(R"({"ego": {"target_speed": [10]}})"),
               R"(^s\.json: ego\.target_speed: unknown field \(expected one of lane, x, v, )"
               R"(actions, target_speeds\))");
}

TEST(ScenarioReader, FileErrorsNameTheFile) {
  EXPECT_THAT([] { static_cast<void>(read_scenario_file("no/such/scenario.json")); },
              ThrowsMessage<InputError>(ContainsRegex(
                  R"(^no/such/scenario\.json: \(file\): expected a readable scenario file, got no such file$)")));
  const std::string dir = std::string(LPVBOX_SOURCE_DIR) + "/examples/scenarios";
  EXPECT_THAT([&] { static_cast<void>(read_scenario_file(dir)); },
              ThrowsMessage<InputError>(ContainsRegex("got a directory$")));
}

TEST(Scenarios, ExampleFilesEqualTheBuiltIns) {
  const std::filesystem::path dir = std::filesystem::path(LPVBOX_SOURCE_DIR) / "examples/scenarios";
  for (const auto name : builtin_scenario_names()) {
    const Scenario file = read_scenario_file(dir / (std::string(name) + ".json"));
    const Scenario builtin = *builtin_scenario(name);
    EXPECT_TRUE(file == builtin) << name;
    EXPECT_EQ(file.name, name);
  }
  EXPECT_EQ(builtin_scenario_names().size(), 5U);
  EXPECT_TRUE(builtin_scenario("E").has_value());
  EXPECT_FALSE(builtin_scenario("F").has_value());
}

TEST(Scenarios, AsTheSpecListsThem) {
  const Scenario a = scenario_lone_target();
  EXPECT_EQ(a.lanes, 3);
  ASSERT_EQ(a.vehicles.size(), 1U);
  EXPECT_EQ(a.vehicles[0].lane, 2);
  EXPECT_EQ(a.vehicles[0].x, 100.0);
  EXPECT_EQ(a.vehicles[0].v, 23.0);
  EXPECT_EQ(a.vehicles[0].v0, 23.0);
  EXPECT_EQ(a.ego.lane, 1);
  EXPECT_EQ(a.ego.x, 75.0);
  EXPECT_EQ(a.ego.v, 25.0);
  const Scenario b = scenario_cut_in();
  EXPECT_EQ(b.vehicles, a.vehicles);
  EXPECT_EQ(b.ego.x, 110.0);
  EXPECT_EQ(b.ego.v, 20.0);
  ASSERT_EQ(b.ego.actions.size(), 1U);
  EXPECT_EQ(b.ego.actions[0], MetaAction::lane_right);
  const Scenario c = scenario_right_hand_traffic();
  EXPECT_EQ(c.lane_model, LaneModel::right);
  EXPECT_EQ(c.lanes, 2);
  EXPECT_EQ(c.vehicles[0].lane, 0);
  EXPECT_EQ(c.vehicles[0].v, 20.0);
  EXPECT_EQ(c.ego.lane, 1);
  EXPECT_EQ(c.ego.x, 60.0);
  const Scenario d = scenario_dense_traffic();
  ASSERT_TRUE(d.traffic.has_value());
  EXPECT_EQ(d.traffic->count, 10);
  EXPECT_EQ(d.traffic->spacing, 80.0);
  EXPECT_EQ(d.lanes, 3);
  EXPECT_EQ(d.ego.target_speeds, (std::vector<double>{20.0, 25.0, 30.0}));
  // E: D at 40 m per lane, the ego with target speeds [10, 15, 20, 25, 30].
  const Scenario e = *builtin_scenario("E");
  EXPECT_EQ(e.name, "E");
  ASSERT_TRUE(e.traffic.has_value());
  EXPECT_EQ(e.traffic->count, 10);
  EXPECT_EQ(e.traffic->spacing, 40.0);
  EXPECT_EQ(e.ego.target_speeds, (std::vector<double>{10.0, 15.0, 20.0, 25.0, 30.0}));
  Scenario e_as_d = e;
  e_as_d.name = d.name;
  e_as_d.traffic->spacing = d.traffic->spacing;
  e_as_d.ego.target_speeds = d.ego.target_speeds;
  EXPECT_TRUE(e_as_d == d);
}

}  // namespace
}  // namespace lpvbox::highway
