#pragma once
// The prediction options shared by the subcommands that predict (spec/cli.md).

#include <lpvbox/prediction.hpp>

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace lpvbox::cli {

struct PredictionFlags {
  std::string method = "novel";
  std::string integrator = "guaranteed";
  std::string aggregation = "max-lemma1";
  std::optional<double> dt;
  std::optional<double> horizon;
  int split = 2;
  std::string coordinates = "intersect";

  /// Registers --method, --integrator, --aggregation, --dt, --horizon, --split, --coordinates
  /// on `command`.
  void add_to(CLI::App& command);
  /// @throws InputError for an unknown method, integrator, aggregation or coordinates.
  PredictionOptions to_options() const;
};

}  // namespace lpvbox::cli
