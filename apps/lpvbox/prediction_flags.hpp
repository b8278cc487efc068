#pragma once
// The prediction options shared by the subcommands that predict (spec/cli.md).

#include <lpvbox/prediction.hpp>

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace lpvbox::cli {

struct PredictionFlags {
  std::string method = "novel";
  std::string integrator = "euler";
  std::optional<double> dt;
  std::optional<double> horizon;
  int split = 2;

  /// Registers --method, --integrator, --dt, --horizon, --split on `command`.
  void add_to(CLI::App& command);
  /// @throws InputError for a method or integrator this version does not provide.
  PredictionOptions to_options() const;
};

}  // namespace lpvbox::cli
