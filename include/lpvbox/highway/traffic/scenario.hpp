#pragma once
/// @file
/// A highway scenario (spec/highway.md "Scenario file"): the road, the ego and its script of
/// meta-actions, the other vehicles (and optional random traffic), the predictor to run and
/// its horizon. Read from JSON by parse_scenario(); every field the spec lists has the spec's
/// default, and an unknown key is an error, as for models.

#include <lpvbox/highway/traffic/driver.hpp>
#include <lpvbox/highway/traffic/ego_controller.hpp>
#include <lpvbox/highway/traffic/traffic_snapshot.hpp>
#include <lpvbox/prediction.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lpvbox::highway {

/// "model", "right", "all".
[[nodiscard]] std::string_view to_string(LaneModel model);
/// The scenario's "predictor" (spec/highway.md): the core's Method named as lpvbox::to_string
/// names it ("novel", "naive", "subdivision"); nothing for any other name.
[[nodiscard]] std::optional<Method> method_from_string(std::string_view name);
[[nodiscard]] std::optional<LaneModel> lane_model_from_string(std::string_view name);

/// Whether a scenario's predictions bound the nonlinear bicycle, not only its LPV form
/// (docs/highway.md, "The remainders of the nonlinear bicycle"): on which steps the boxes take
/// the bicycle's remainders (HighwayPredictionOptions::bicycle_remainders and bicycle_period).
enum class BicycleRemainders {
  off,           ///< none: every box contains the LPV form
  first_period,  ///< each prediction's first decision period; the LPV form after it
  on,            ///< the whole horizon
};
/// "off", "first-period", "on" (as `lpvbox highway --remainders`).
[[nodiscard]] std::string_view to_string(BicycleRemainders remainders);
[[nodiscard]] std::optional<BicycleRemainders> bicycle_remainders_from_string(
    std::string_view name);

/// The ego vehicle: where it starts, its script and its target speeds. actions[k] is taken at
/// the decision time t = k s (k = 0, 1, ...); after the script, IDLE.
struct EgoSpec {
  int lane = 1;
  double x = 0.0;   ///< [m]
  double v = 25.0;  ///< [m/s], > 0
  std::vector<MetaAction> actions;
  /// The speeds FASTER and SLOWER move along [m/s]: 1 to kMaxEgoTargetSpeeds entries, each in
  /// (0, 100], strictly ascending; the start speed v snaps to the nearest (EgoController).
  std::vector<double> target_speeds =
      std::vector<double>(kEgoTargetSpeeds.begin(), kEgoTargetSpeeds.end());

  bool operator==(const EgoSpec&) const = default;
};

/// One other vehicle, on the centre of its lane, heading along the road.
struct VehicleSpec {
  int lane = 0;
  double x = 0.0;   ///< [m]
  double v = 0.0;   ///< [m/s], > 0
  double v0 = 0.0;  ///< desired speed [m/s], > 0 (default in the file: v)
  std::optional<DriverParameters> theta;  ///< true theta in Pi; nothing: drawn from the seed
  bool lane_changes = false;              ///< MOBIL-like lane changes on

  bool operator==(const VehicleSpec&) const = default;
};

/// Random traffic drawn from the seed (simulation.hpp, build_traffic()).
struct TrafficSpec {
  int count = 0;         ///< vehicles added after the listed ones
  double spacing = 0.0;  ///< mean gap between consecutive vehicles of a lane [m], >= 10

  bool operator==(const TrafficSpec&) const = default;
};

/// A scenario; the defaults are those of spec/highway.md.
struct Scenario {
  std::string name = "unnamed";
  int lanes = 3;
  double duration = 20.0;    ///< [s], a whole number of steps
  double horizon = 2.0;      ///< prediction horizon [s], a whole number of steps
  double dt = 1.0 / 15.0;    ///< simulation step [s]; 1 s is a whole number of steps
  Method predictor = Method::novel;  ///< the interval predictor the ego runs
  LaneModel lane_model = LaneModel::model;
  std::uint64_t seed = 0;  ///< std::mt19937_64 seed of every random draw
  /// The drivers' theta is constant in time. lpvbox's true drivers always keep theta constant;
  /// false forbids the predictor to assume it (no subdivision).
  bool theta_constant = true;
  /// The steps whose boxes take the nonlinear bicycle's remainders as inputs, so that they
  /// contain the nonlinear bicycle, not only its LPV form. With `first_period` the robust
  /// planner checks the steps it executes before it decides again against those boxes. Not a
  /// field of the scenario file (spec/highway.md defines none); `lpvbox highway --remainders`
  /// sets it.
  BicycleRemainders remainders = BicycleRemainders::off;
  EgoSpec ego;
  std::vector<VehicleSpec> vehicles;
  std::optional<TrafficSpec> traffic;

  bool operator==(const Scenario&) const = default;
};

/// The number of steps of length dt in `seconds` when it is a whole number (relative slack
/// 1e-9), or nothing.
[[nodiscard]] std::optional<long long> whole_steps(double seconds, double dt);

/// Parses a scenario from JSON text; `source` names the origin in messages.
/// @throws InputError "SOURCE: PATH: expected ..., got ..." for every malformed scenario: not
///   JSON, unknown or missing fields, wrong types, a lane outside the road, a speed <= 0, a theta
///   outside Pi, target speeds that are not an ascending list of 1 to kMaxEgoTargetSpeeds speeds, an action or predictor name that does not exist, a duration, horizon or dt that
///   is not a whole number of steps.
[[nodiscard]] Scenario parse_scenario(std::string_view json_text, std::string_view source);

/// Reads and parses a scenario file.
/// @throws InputError when the file cannot be read or is malformed.
[[nodiscard]] Scenario read_scenario_file(const std::filesystem::path& path);

}  // namespace lpvbox::highway
