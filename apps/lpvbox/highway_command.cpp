// `lpvbox highway SCENARIO --output DIR` (spec/highway.md "Output"): the true traffic of a
// scenario, the ego's interval predictions at every decision time, DIR/trajectories.json; with
// `--planner robust` the ego's actions come from highway::RobustPlanner (issue 6,
// docs/planner.md) instead of the scenario's script.
#include "commands.hpp"

#include <lpvbox/errors.hpp>
#include <lpvbox/highway/episode/containment.hpp>
#include <lpvbox/highway/episode/episode_metrics.hpp>
#include <lpvbox/highway/episode/prediction_callback.hpp>
#include <lpvbox/highway/planning/robust_planner.hpp>
#include <lpvbox/highway/prediction/scenario_prediction_options.hpp>
#include <lpvbox/highway/traffic/scenario.hpp>
#include <lpvbox/highway/output/scene_picture.hpp>
#include <lpvbox/highway/episode/simulation.hpp>
#include <lpvbox/highway/output/trajectories_writer.hpp>
#include <lpvbox/io/atomic_file.hpp>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <charconv>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>

namespace lpvbox::cli {
namespace {

struct HighwayArguments {
  std::string scenario;
  std::string output;
  std::string predictor;
  double horizon = 0.0;
  std::uint64_t seed = 0;
  std::string lane_model;
  std::string planner = "script";
  std::string remainders = "off";
  CLI::App* sub = nullptr;  // to ask which options were given

  [[nodiscard]] bool given(const std::string& option) const { return sub->count(option) > 0; }
};

std::string number_text(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

/// The scenario file with the command line's overrides, checked as the reader checks the file.
highway::Scenario scenario_with_overrides(const HighwayArguments& args) {
  highway::Scenario scenario = highway::read_scenario_file(args.scenario);
  if (args.given("--predictor")) {
    // CLI::IsMember has checked the spelling.
    scenario.predictor = *highway::method_from_string(args.predictor);
  }
  if (args.given("--lane-model")) scenario.lane_model = *highway::lane_model_from_string(args.lane_model);
  if (args.given("--seed")) scenario.seed = args.seed;
  // CLI::IsMember: "on", "first-period" or "off".
  scenario.remainders = *highway::bicycle_remainders_from_string(args.remainders);
  if (args.given("--horizon")) {
    // The limits of the scenario file's "horizon" (scenario_reader.cpp).
    const auto steps = highway::whole_steps(args.horizon, scenario.dt);
    if (!(args.horizon > 0.0 && args.horizon <= 60.0) || !steps || *steps > 10000) {
      throw InputError("--horizon: expected a number of seconds in (0, 60] that is a whole "
                       "number of steps of dt = " +
                       number_text(scenario.dt) + " s (at most 10000), got " +
                       number_text(args.horizon));
    }
    scenario.horizon = args.horizon;
  }
  if (scenario.predictor == Method::subdivision && !scenario.theta_constant) {
    throw InputError("--predictor: expected novel or naive for " + args.scenario +
                     " (theta_constant is false; subdivision assumes theta constant in time), "
                     "got subdivision");
  }
  return scenario;
}

/// Creates DIR (and its parents) once the run has succeeded.
void make_output_directory(const std::string& output) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::exists(output, error) && !fs::is_directory(output, error)) {
    throw InputError(output + ": --output: expected a directory, got an existing file");
  }
  fs::create_directories(output, error);
  if (error) {
    throw InputError(output + ": --output: cannot create the directory (" + error.message() + ")");
  }
}

/// `value` with `digits` digits after the point.
std::string fixed_text(double value, int digits) {
  std::ostringstream out;
  out << std::fixed;
  out.precision(digits);
  out << value;
  return out.str();
}

/// What the ego achieved (issue 6): collisions, the overtake, its speed, the planner's latency.
void print_metrics(const highway::EpisodeMetrics& metrics, bool planned) {
  std::cout << "ego (" << (planned ? "robust planner" : "scripted") << "): ";
  if (metrics.collisions == 0) {
    std::cout << "no collision";
  } else {
    std::cout << metrics.collisions << (metrics.collisions == 1 ? " collision" : " collisions");
    if (metrics.first_collision_time) {
      std::cout << " (first at t = " << number_text(*metrics.first_collision_time) << " s)";
    }
  }
  if (metrics.overtake_time) {
    std::cout << ", overtook the target at t = " << number_text(*metrics.overtake_time) << " s";
    if (metrics.overtake_side) std::cout << " on the " << *metrics.overtake_side;
  } else {
    std::cout << ", no overtake";
  }
  std::cout << ", average speed " << fixed_text(metrics.average_speed, 2) << " m/s\n";
  if (planned) {
    std::cout << metrics.decisions << " planner decisions, latency";
    if (metrics.latency_median && metrics.latency_max) {
      std::cout << " median " << fixed_text(*metrics.latency_median * 1e3, 2) << " ms, max "
                << fixed_text(*metrics.latency_max * 1e3, 2) << " ms\n";
    } else {
      std::cout << " not measured\n";
    }
  }
}

void print_summary(const highway::Episode& episode, const highway::ContainmentReport& report,
                   const highway::EpisodeMetrics& metrics,
                   const highway::HighwayPredictionOptions& prediction,
                   const std::filesystem::path& written) {
  const auto others = episode.vehicles.size() - 1;
  const auto steps = episode.states.size() - 1;
  std::cout << "scenario " << episode.scenario << ": the ego and " << others
            << (others == 1 ? " other vehicle" : " other vehicles") << ", " << steps
            << " steps of " << number_text(episode.dt) << " s ("
            << number_text(static_cast<double>(steps) * episode.dt) << " s)\n";
  std::cout << episode.decision_indices.size() << " decisions, predictor "
            << to_string(episode.predictor) << ", lane model "
            << highway::to_string(episode.lane_model) << ", horizon "
            << number_text(episode.horizon) << " s, planner "
            << (episode.plans.empty() ? "script" : "robust") << "\n";
  print_metrics(metrics, !episode.plans.empty());
  std::cout << report.checked << " predicted boxes checked against the truth: ";
  if (report.outside == 0) {
    std::cout << "every one contains it\n";
  } else {
    const highway::ContainmentMiss& worst = *report.worst;
    std::cout << report.outside << " do not contain it (largest miss " << number_text(worst.excess)
              << " in " << worst.component << " of vehicle " << worst.id << " at t = "
              << number_text(worst.t) << " s, predicted at t0 = " << number_text(worst.t0)
              << " s: " << number_text(worst.value) << " not in [" << number_text(worst.lower)
              << ", " << number_text(worst.upper) << "])\n";
  }
  // What the boxes promise, and what the line above only measures (docs/highway.md).
  if (prediction.bicycle_remainders) {
    std::cout << "guaranteed: the nonlinear bicycle (theta in Pi, lane switches at decision "
                 "instants, the order along x)\n";
  } else if (prediction.bicycle_period > 0.0) {
    std::cout << "guaranteed: the nonlinear bicycle over each prediction's first "
              << number_text(prediction.bicycle_period)
              << " s, each vehicle's LPV form after (theta in Pi, lane switches at decision "
                 "instants, the order along x)\n";
  } else {
    std::cout << "guaranteed: each vehicle's LPV form (theta in Pi, lane switches at decision "
                 "instants, the order along x); the nonlinear bicycle's containment is "
                 "measured above, not guaranteed\n";
  }
  std::cout << "wrote " << written.string() << "\n";
}

int run_highway(const HighwayArguments& args) {
  const highway::Scenario scenario = scenario_with_overrides(args);
  const highway::PredictionCallback predict = highway::make_prediction_callback(scenario);
  highway::SimulationOptions options;
  if (isatty(STDERR_FILENO) == 1) {
    options.progress = [](long long done, long long total) {
      if (done % 15 != 0 && done != total) return;  // about once per simulated second
      std::cerr << "\rlpvbox highway: step " << done << "/" << total << std::flush;
      if (done == total) std::cerr << "\n";
    };
  }
  // CLI::IsMember has checked the spelling: "script" or "robust".
  std::optional<highway::RobustPlanner> planner;
  if (args.planner == "robust") planner.emplace(highway::planner_options(scenario));
  const highway::Episode episode =
      highway::simulate(scenario, predict, options, planner ? &*planner : nullptr);
  const highway::ContainmentReport report = highway::check_containment(episode);
  const highway::EpisodeMetrics metrics = highway::episode_metrics(episode);
  // Everything is built before the directory is made: a failure leaves no partial output.
  const std::string trajectories = highway::trajectories_to_json(episode, metrics);
  const nlohmann::json document = nlohmann::json::parse(trajectories);
  make_output_directory(args.output);
  io::write_file_atomically(std::filesystem::path(args.output) / "trajectories.json", trajectories);
  // scene.svg, scene.png (the first decision, as the paper's Fig. 3) and viewer.html, from the
  // document just written, so that the pictures show exactly what trajectories.json holds.
  highway::write_scene_pictures(args.output, document);
  print_summary(episode, report, metrics, highway::prediction_options(scenario),
                std::filesystem::path(args.output) / "trajectories.json");
  std::cout << "wrote " << (std::filesystem::path(args.output) / "scene.svg").string() << ", "
            << (std::filesystem::path(args.output) / "scene.png").string() << ", "
            << (std::filesystem::path(args.output) / "viewer.html").string() << "\n";
  return 0;
}

}  // namespace

Command add_highway_command(CLI::App& app) {
  auto args = std::make_shared<HighwayArguments>();
  CLI::App* sub = app.add_subcommand(
      "highway",
      "Simulate the traffic of SCENARIO (spec/highway.md) and, at every decision time, predict "
      "the boxes of every other vehicle over the horizon; write DIR/trajectories.json and report "
      "whether the truth stays in its boxes, collisions, the overtake and the ego's speed");
  args->sub = sub;
  sub->add_option("SCENARIO", args->scenario, "scenario file (JSON, spec/highway.md)")
      ->required();
  sub->add_option("--output", args->output, "output directory (created if needed)")->required();
  sub->add_option("--predictor", args->predictor, "interval predictor (default: the scenario's)")
      ->check(CLI::IsMember({"novel", "naive", "subdivision"}));
  sub->add_option("--horizon", args->horizon, "prediction horizon [s] (default: the scenario's)");
  sub->add_option("--seed", args->seed, "seed of the random draws (default: the scenario's)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--lane-model", args->lane_model,
                  "followed lanes: model, right or all (default: the scenario's)")
      ->check(CLI::IsMember({"model", "right", "all"}));
  sub->add_option("--planner", args->planner,
                  "the ego's actions: script (the scenario's scripted meta-actions) or robust "
                  "(a depth-3 search whose value is the worst case over the interval "
                  "predictions, docs/planner.md)")
      ->check(CLI::IsMember({"script", "robust"}))
      ->capture_default_str();
  sub->add_option("--remainders", args->remainders,
                  "on: the predictions take the nonlinear bicycle's remainders as inputs, so that "
                  "every box contains the nonlinear bicycle, not only its LPV form (slower; the "
                  "boxes of lane changes are wider, docs/highway.md); first-period: only the "
                  "boxes of each prediction's first decision period do, the ones the robust "
                  "planner executes (docs/planner.md)")
      ->check(CLI::IsMember({"on", "first-period", "off"}))
      ->capture_default_str();
  return [args] { return run_highway(*args); };
}

}  // namespace lpvbox::cli
