// `lpvbox validate MODEL` (spec/cli.md): the prediction checked against exact trajectories of the
// true system.
#include "commands.hpp"
#include "prediction_flags.hpp"

#include <lpvbox/errors.hpp>
#include <lpvbox/io/model_reader.hpp>
#include <lpvbox/validation/validate.hpp>

#include <unistd.h>

#include <cstdint>
#include <iostream>
#include <memory>
#include <string>

namespace lpvbox::cli {
namespace {

struct ValidateArguments {
  std::string model;
  PredictionFlags flags;
  int runs = 200;
  std::uint64_t seed = 1;
  int interior_points = 3;
  bool extremal_runs = false;
};

int run_validate(const ValidateArguments& args) {
  // Checked here so that the message names the option the user typed.
  if (args.runs < 1) {
    throw InputError("--runs: expected an integer >= 1, got " + std::to_string(args.runs));
  }
  if (args.interior_points < 0) {
    throw InputError("--interior-points: expected an integer >= 0, got " +
                     std::to_string(args.interior_points));
  }
  const PredictionOptions options = args.flags.to_options();
  const LpvSystem system = io::read_model_file(args.model);
  validation::ValidationOptions validation;
  validation.runs = args.runs;
  validation.seed = args.seed;
  validation.interior_points = args.interior_points;
  validation.extremal_runs = args.extremal_runs;
  const bool show_progress = isatty(STDERR_FILENO) == 1;
  if (show_progress) {
    validation.progress = [](int done, int total) {
      std::cerr << "\rlpvbox validate: run " << done << "/" << total << std::flush;
      if (done == total) std::cerr << "\n";
    };
  }
  const validation::ValidationReport report = validation::validate(system, options, validation);
  std::cout << validation::validation_to_json(report);
  return report.violations > 0 ? 1 : 0;
}

}  // namespace

Command add_validate_command(CLI::App& app) {
  auto args = std::make_shared<ValidateArguments>();
  CLI::App* sub = app.add_subcommand(
      "validate",
      "Check the prediction of MODEL against exact trajectories of the true system "
      "(piecewise-constant extreme theta and d switching at random times, plus runs holding one "
      "extreme, solved with the matrix exponential); exit 1 when a trajectory leaves the bounds");
  sub->add_option("MODEL", args->model, "model file (JSON, spec/model-format.md)")->required();
  args->flags.add_to(*sub);
  sub->add_option("--runs", args->runs, "number of exact trajectories")->capture_default_str();
  sub->add_option("--seed", args->seed, "seed of the random trajectories (same seed, same runs)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--interior-points", args->interior_points,
                  "points inside each step where the tube is checked (guaranteed integrator)")
      ->capture_default_str();
  sub->add_flag("--extremal-runs", args->extremal_runs,
               "add two runs per state that push it farthest at the final time (a forward-backward "
               "sweep of Pontryagin's principle): a hull nearer the true reachable set");
  return [args] { return run_validate(*args); };
}

}  // namespace lpvbox::cli
