// Reader of highway scenario files (spec/highway.md "Scenario file").
//
// Every malformed scenario is an InputError "SOURCE: PATH: expected ..., got ...", with PATH the
// JSON path of the offending field, with the message pieces of io/model_reader.cpp
// (src/io/json_messages.hpp).

#include <lpvbox/errors.hpp>
#include <lpvbox/highway/traffic/scenario.hpp>

#include "../../io/json_messages.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace lpvbox::highway {

std::string_view to_string(LaneModel model) {
  switch (model) {
    case LaneModel::model:
      return "model";
    case LaneModel::right:
      return "right";
    case LaneModel::all:
      return "all";
  }
  LPVBOX_DEMAND(false);
  return {};
}

std::optional<Method> method_from_string(std::string_view name) {
  for (const auto method : {Method::novel, Method::naive, Method::subdivision})
    if (lpvbox::to_string(method) == name) return method;
  return std::nullopt;
}

std::optional<LaneModel> lane_model_from_string(std::string_view name) {
  for (const auto model : {LaneModel::model, LaneModel::right, LaneModel::all})
    if (to_string(model) == name) return model;
  return std::nullopt;
}

std::string_view to_string(BicycleRemainders remainders) {
  switch (remainders) {
    case BicycleRemainders::off:
      return "off";
    case BicycleRemainders::first_period:
      return "first-period";
    case BicycleRemainders::on:
      return "on";
  }
  LPVBOX_DEMAND(false);
  return {};
}

std::optional<BicycleRemainders> bicycle_remainders_from_string(std::string_view name) {
  for (const auto remainders :
       {BicycleRemainders::off, BicycleRemainders::first_period, BicycleRemainders::on})
    if (to_string(remainders) == name) return remainders;
  return std::nullopt;
}

std::optional<long long> whole_steps(double seconds, double dt) {
  if (!(seconds > 0.0) || !(dt > 0.0) || !std::isfinite(seconds / dt)) return std::nullopt;
  const double ratio = seconds / dt;
  if (ratio > 1e12) return std::nullopt;
  const double rounded = std::round(ratio);
  if (rounded < 1.0 || std::abs(ratio - rounded) > 1e-9 * std::max(1.0, ratio)) return std::nullopt;
  return static_cast<long long>(rounded);
}

namespace {

using namespace io::detail;  // JsonPath, quote, describe, ... (src/io/json_messages.hpp)
constexpr int kMaxLanes = 20;
constexpr double kMaxSpeed = 100.0;          // [m/s]: beyond, the scenario is surely a typo
constexpr double kMaxDuration = 3600.0;      // [s]
constexpr double kMaxHorizon = 60.0;         // [s]
constexpr long long kMaxSteps = 1000000;     // truth rows kept in memory
constexpr long long kMaxHorizonSteps = 10000;  // boxes per vehicle and decision
constexpr double kMaxPosition = 1e7;         // [m]
constexpr int kMaxTraffic = 1000;
constexpr double kMinSpacing = 2.0 * 5.0;    // twice a vehicle's length [m]
constexpr double kMaxSpacing = 1e4;          // [m]

std::string range_text(double low, double high) {
  return "[" + format_number(low) + ", " + format_number(high) + "]";
}

/// Reads one scenario; holds the source name for messages and the lane count once known.
class Reader : public JsonReader {
 public:
  using JsonReader::JsonReader;

  [[nodiscard]] Scenario scenario(const json& root);

 private:
  double number_in(const json& value, const JsonPath& path, double low, double high,
                   bool open_low) const;
  long long integer_in(const json& value, const JsonPath& path, long long low,
                       long long high) const;
  bool boolean(const json& value, const JsonPath& path) const;
  int lane(const json& value, const JsonPath& path) const;
  double speed(const json& value, const JsonPath& path) const {
    return number_in(value, path, 0.0, kMaxSpeed, true);
  }
  double position(const json& value, const JsonPath& path) const {
    return number_in(value, path, -kMaxPosition, kMaxPosition, false);
  }
  double steps_of(const json& value, const JsonPath& path, double high, double dt) const;

  EgoSpec read_ego(const json& root) const;
  std::vector<double> read_target_speeds(const json& value, const JsonPath& path) const;
  VehicleSpec read_vehicle(const json& value, const JsonPath& path) const;
  DriverParameters read_theta(const json& value, const JsonPath& path) const;
  TrafficSpec read_traffic(const json& value, const JsonPath& path) const;

  int lanes_ = 3;
};



double Reader::number_in(const json& value, const JsonPath& path, double low, double high,
                         bool open_low) const {
  const std::string expected = "a number in " + std::string(open_low ? "(" : "[") +
                               format_number(low) + ", " + format_number(high) + "]";
  if (!value.is_number()) fail(path, expected, describe(value));
  const double result = value.get<double>();
  const bool above_low = open_low ? result > low : result >= low;
  if (!std::isfinite(result) || !above_low || !(result <= high))
    fail(path, expected, format_number(result));
  return result;
}

long long Reader::integer_in(const json& value, const JsonPath& path, long long low,
                             long long high) const {
  const std::string expected =
      "an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "]";
  if (value.is_number_integer()) {  // signed or unsigned
    if (value.is_number_unsigned()) {
      const auto u = value.get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(high) || static_cast<long long>(u) < low)
        fail(path, expected, std::to_string(u));
      return static_cast<long long>(u);
    }
    const auto i = value.get<std::int64_t>();
    if (i < low || i > high) fail(path, expected, std::to_string(i));
    return i;
  }
  if (value.is_number_float()) {
    // 2.0 is an integer written as a float: accepted; 2.5 is not.
    const double d = value.get<double>();
    if (std::isfinite(d) && d == std::floor(d) && d >= static_cast<double>(low) &&
        d <= static_cast<double>(high)) {
      return static_cast<long long>(d);
    }
    fail(path, expected, format_number(d));
  }
  fail(path, expected, describe(value));
}

bool Reader::boolean(const json& value, const JsonPath& path) const {
  if (!value.is_boolean()) fail(path, "true or false", describe(value));
  return value.get<bool>();
}


int Reader::lane(const json& value, const JsonPath& path) const {
  const std::string expected = "a lane index in [0, " + std::to_string(lanes_ - 1) +
                               "] (the road has " + std::to_string(lanes_) +
                               (lanes_ == 1 ? " lane)" : " lanes)");
  if (!value.is_number()) fail(path, expected, describe(value));
  const double d = value.get<double>();
  if (!(d == std::floor(d)) || d < 0.0 || d > static_cast<double>(lanes_ - 1))
    fail(path, expected, format_number(d));
  return static_cast<int>(d);
}

double Reader::steps_of(const json& value, const JsonPath& path, double high, double dt) const {
  const double seconds = number_in(value, path, 0.0, high, true);
  if (!whole_steps(seconds, dt)) {
    fail(path, "a whole number of steps of dt = " + format_number(dt) + " s",
         format_number(seconds) + " s (" + format_number(seconds / dt) + " steps)");
  }
  return seconds;
}


EgoSpec Reader::read_ego(const json& root) const {
  const JsonPath path = JsonPath{}.key("ego");
  constexpr std::string_view what = "an object {lane, x, v[, actions, target_speeds]}";
  const json& ego = require(root, JsonPath{}, "ego", what);
  expect_object(ego, path, what);
  check_keys(ego, path, {"lane", "x", "v", "actions", "target_speeds"});
  EgoSpec spec;
  spec.lane = lane(require(ego, path, "lane", "a lane index"), path.key("lane"));
  spec.x = position(require(ego, path, "x", "a position [m]"), path.key("x"));
  spec.v = speed(require(ego, path, "v", "a speed [m/s]"), path.key("v"));
  if (const auto found = ego.find("actions"); found != ego.end()) {
    const JsonPath actions_path = path.key("actions");
    constexpr std::string_view names =
        "\"LANE_LEFT\", \"IDLE\", \"LANE_RIGHT\", \"FASTER\" or \"SLOWER\"";
    if (!found->is_array())
      fail(actions_path, "an array of actions (one per decision, every 1 s)", describe(*found));
    for (std::size_t k = 0; k < found->size(); ++k) {
      const json& item = (*found)[k];
      if (!item.is_string()) fail(actions_path.index(k), names, describe(item));
      const auto action = meta_action_from_string(item.get_ref<const std::string&>());
      if (!action) fail(actions_path.index(k), names, describe(item));
      spec.actions.push_back(*action);
    }
  }
  if (const auto found = ego.find("target_speeds"); found != ego.end())
    spec.target_speeds = read_target_speeds(*found, path.key("target_speeds"));
  return spec;
}

std::vector<double> Reader::read_target_speeds(const json& value, const JsonPath& path) const {
  // spec/highway.md "Ego vehicle": ascending, m/s; FASTER/SLOWER move one step along the list.
  // Speeds > 0 as every speed of a scenario (at 0 the lateral controller's l / v is undefined).
  const std::string what = "a non-empty array of at most " +
                           std::to_string(kMaxEgoTargetSpeeds) +
                           " target speeds [m/s], strictly ascending";
  if (!value.is_array() || value.empty()) fail(path, what, describe(value));
  if (value.size() > kMaxEgoTargetSpeeds) fail(path, what, describe(value));
  std::vector<double> speeds;
  for (std::size_t k = 0; k < value.size(); ++k) {
    const JsonPath item = path.index(k);
    const double v = speed(value[k], item);
    if (k > 0 && !(v > speeds.back()))
      fail(item,
           "a speed above " + path.index(k - 1).str() + " = " + format_number(speeds.back()) +
               " (the list ascends strictly)",
           format_number(v));
    speeds.push_back(v);
  }
  return speeds;
}

DriverParameters Reader::read_theta(const json& value, const JsonPath& path) const {
  if (!value.is_array() || value.size() != 5)
    fail(path, "an array of 5 numbers [theta1, ..., theta5]", describe(value));
  DriverParameters theta{};
  for (std::size_t i = 0; i < 5; ++i) {
    if (!value[i].is_number()) fail(path.index(i), "a number", describe(value[i]));
    theta[i] = value[i].get<double>();
  }
  // Pi of spec/highway.md: the predictor's guarantee holds only there.
  for (std::size_t i = 0; i < 3; ++i) {
    const double low = ParameterBox::kLow[i];
    const double high = ParameterBox::kHigh[i];
    if (!(low <= theta[i] && theta[i] <= high))
      fail(path.index(i), "theta" + std::to_string(i + 1) + " in Pi, " + range_text(low, high),
           format_number(theta[i]));
  }
  if (!(ParameterBox::kTheta5Low <= theta[4] && theta[4] <= ParameterBox::kTheta5High))
    fail(path.index(4),
         "theta5 in Pi, " + range_text(ParameterBox::kTheta5Low, ParameterBox::kTheta5High),
         format_number(theta[4]));
  if (!ParameterBox::contains(theta))
    fail(path.index(3),
         "theta4 theta5 in Pi, " +
             range_text(ParameterBox::kProductLow, ParameterBox::kProductHigh),
         format_number(theta[3]) + " * " + format_number(theta[4]) + " = " +
             format_number(theta[3] * theta[4]));
  return theta;
}

VehicleSpec Reader::read_vehicle(const json& value, const JsonPath& path) const {
  constexpr std::string_view what = "an object {lane, x, v[, v0, theta, lane_changes]}";
  expect_object(value, path, what);
  check_keys(value, path, {"lane", "x", "v", "v0", "theta", "lane_changes"});
  VehicleSpec spec;
  spec.lane = lane(require(value, path, "lane", "a lane index"), path.key("lane"));
  spec.x = position(require(value, path, "x", "a position [m]"), path.key("x"));
  spec.v = speed(require(value, path, "v", "a speed [m/s]"), path.key("v"));
  spec.v0 = spec.v;
  if (const auto found = value.find("v0"); found != value.end())
    spec.v0 = speed(*found, path.key("v0"));
  if (const auto found = value.find("theta"); found != value.end())
    spec.theta = read_theta(*found, path.key("theta"));
  if (const auto found = value.find("lane_changes"); found != value.end())
    spec.lane_changes = boolean(*found, path.key("lane_changes"));
  return spec;
}

TrafficSpec Reader::read_traffic(const json& value, const JsonPath& path) const {
  constexpr std::string_view what = "an object {count, spacing}";
  expect_object(value, path, what);
  check_keys(value, path, {"count", "spacing"});
  TrafficSpec spec;
  spec.count = static_cast<int>(integer_in(require(value, path, "count", "a number of vehicles"),
                                           path.key("count"), 0, kMaxTraffic));
  spec.spacing = number_in(require(value, path, "spacing", "a spacing [m]"), path.key("spacing"),
                           kMinSpacing, kMaxSpacing, false);
  return spec;
}

Scenario Reader::scenario(const json& root) {
  if (!root.is_object()) fail(JsonPath{}, "a JSON object (a highway scenario)", describe(root));
  check_keys(root, JsonPath{},
             {"name", "lanes", "duration", "horizon", "dt", "predictor", "lane_model", "seed",
              "theta_constant", "ego", "vehicles", "traffic"});
  const JsonPath top;
  Scenario scenario;
  if (const auto found = root.find("name"); found != root.end())
    scenario.name = string(*found, top.key("name"));
  if (const auto found = root.find("lanes"); found != root.end())
    scenario.lanes = static_cast<int>(integer_in(*found, top.key("lanes"), 1, kMaxLanes));
  lanes_ = scenario.lanes;
  if (const auto found = root.find("dt"); found != root.end()) {
    scenario.dt = number_in(*found, top.key("dt"), 0.0, 1.0, true);
    if (!whole_steps(1.0, scenario.dt))
      fail(top.key("dt"), "a step that divides 1 s (decisions are taken every 1 s)",
           format_number(scenario.dt) + " (1 s = " + format_number(1.0 / scenario.dt) +
               " steps)");
  }
  if (const auto found = root.find("duration"); found != root.end())
    scenario.duration = steps_of(*found, top.key("duration"), kMaxDuration, scenario.dt);
  if (*whole_steps(scenario.duration, scenario.dt) > kMaxSteps)
    fail(top.key("duration"), "at most " + std::to_string(kMaxSteps) + " steps",
         std::to_string(*whole_steps(scenario.duration, scenario.dt)));
  if (const auto found = root.find("horizon"); found != root.end())
    scenario.horizon = steps_of(*found, top.key("horizon"), kMaxHorizon, scenario.dt);
  if (*whole_steps(scenario.horizon, scenario.dt) > kMaxHorizonSteps)
    fail(top.key("horizon"), "at most " + std::to_string(kMaxHorizonSteps) + " steps",
         std::to_string(*whole_steps(scenario.horizon, scenario.dt)));
  if (const auto found = root.find("predictor"); found != root.end()) {
    const auto kind = found->is_string() ? method_from_string(found->get_ref<const std::string&>())
                                         : std::nullopt;
    if (!kind) fail(top.key("predictor"), "\"novel\", \"naive\" or \"subdivision\"", describe(*found));
    scenario.predictor = *kind;
  }
  if (const auto found = root.find("lane_model"); found != root.end()) {
    const auto model = found->is_string()
                           ? lane_model_from_string(found->get_ref<const std::string&>())
                           : std::nullopt;
    if (!model) fail(top.key("lane_model"), "\"model\", \"right\" or \"all\"", describe(*found));
    scenario.lane_model = *model;
  }
  if (const auto found = root.find("seed"); found != root.end()) {
    const JsonPath path = top.key("seed");
    constexpr std::string_view expected = "an integer in [0, 2^64 - 1]";
    if (found->is_number_unsigned()) {
      scenario.seed = found->get<std::uint64_t>();
    } else if (found->is_number_integer() && found->get<std::int64_t>() >= 0) {
      scenario.seed = static_cast<std::uint64_t>(found->get<std::int64_t>());
    } else {
      fail(path, expected, describe(*found));
    }
  }
  if (const auto found = root.find("theta_constant"); found != root.end())
    scenario.theta_constant = boolean(*found, top.key("theta_constant"));
  scenario.ego = read_ego(root);
  if (const auto found = root.find("vehicles"); found != root.end()) {
    const JsonPath path = top.key("vehicles");
    if (!found->is_array()) fail(path, "an array of vehicles", describe(*found));
    for (std::size_t i = 0; i < found->size(); ++i)
      scenario.vehicles.push_back(read_vehicle((*found)[i], path.index(i)));
  }
  if (const auto found = root.find("traffic"); found != root.end())
    scenario.traffic = read_traffic(*found, top.key("traffic"));
  if (scenario.predictor == Method::subdivision && !scenario.theta_constant)
    fail(top.key("predictor"),
         "\"novel\" or \"naive\" when theta_constant is false (subdivision assumes theta "
         "constant in time)",
         "\"subdivision\"");
  return scenario;
}

}  // namespace

Scenario parse_scenario(std::string_view json_text, std::string_view source) {
  Reader reader(source);
  return reader.scenario(reader.parse(json_text));
}

Scenario read_scenario_file(const std::filesystem::path& path) {
  const std::string source = path.string();
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status))
    throw InputError(source + ": (file): expected a readable scenario file, got no such file");
  if (std::filesystem::is_directory(status))
    throw InputError(source + ": (file): expected a readable scenario file, got a directory");
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  if (!file.is_open() || file.bad())
    throw InputError(source + ": (file): expected a readable scenario file, got a read error");
  return parse_scenario(text.str(), source);
}

}  // namespace lpvbox::highway
