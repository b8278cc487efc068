#pragma once
// The subcommands of the lpvbox command line (spec/cli.md). Each `add_*` registers its options
// on `app` and returns the function that runs it once the command line is parsed; the function
// returns the exit status and reports errors by throwing lpvbox::InputError (2) or
// lpvbox::NumericalError (3).

#include <CLI/CLI.hpp>

#include <functional>

namespace lpvbox::cli {

using Command = std::function<int()>;

Command add_predict_command(CLI::App& app);
Command add_transform_command(CLI::App& app);
Command add_demo_command(CLI::App& app);
Command add_certify_command(CLI::App& app);
Command add_validate_command(CLI::App& app);
Command add_highway_command(CLI::App& app);

}  // namespace lpvbox::cli
