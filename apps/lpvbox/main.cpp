// lpvbox: guaranteed interval prediction for uncertain LPV systems (spec/cli.md).
//
// Exit status: 0 success; 1 the check came out negative; 2 bad usage or bad input;
// 3 a numerical failure the user must act on; 4 an internal error (a bug: please report it).

#include "commands.hpp"
#include "flag_names.hpp"

#include <lpvbox/errors.hpp>
#include <lpvbox/version.hpp>

#include <CLI/CLI.hpp>

#include <iostream>
#include <map>
#include <string>

int main(int argc, char** argv) {
  CLI::App app{"lpvbox: guaranteed interval predictions for uncertain linear parameter-varying "
               "systems\n(Leurent, Efimov, Raissi, Perruquetti, CDC 2019)"};
  // The first line, "lpvbox X.Y.Z", is what scripts read (tests/cli/test_cli.sh); then the
  // license and how to cite (CITATION.cff, README "Citing lpvbox").
  const char* how_to_cite =
      "License: BSD-3-Clause (LICENSE; third-party licenses: THIRD-PARTY.md)\n"
      "To cite lpvbox, cite the paper whose predictors it implements (CITATION.cff):\n"
      "  E. Leurent, D. Efimov, T. Raissi and W. Perruquetti, \"Interval Prediction for\n"
      "  Continuous-Time Systems with Parametric Uncertainties\", in Proc. 58th IEEE Conference\n"
      "  on Decision and Control (CDC), Nice, France, 2019.";
  app.set_version_flag("--version", std::string("lpvbox ") + lpvbox::version + "\n" + how_to_cite);
  app.require_subcommand(1);
  app.footer(
      "Exit status: 0 success, 1 check negative, 2 bad usage or input, 3 numerical failure, "
      "4 internal error.");
  std::map<CLI::App*, lpvbox::cli::Command> commands;
  for (auto add : {lpvbox::cli::add_predict_command, lpvbox::cli::add_transform_command,
                   lpvbox::cli::add_demo_command, lpvbox::cli::add_certify_command,
                   lpvbox::cli::add_validate_command, lpvbox::cli::add_highway_command}) {
    const std::size_t before = app.get_subcommands({}).size();
    lpvbox::cli::Command run = add(app);
    commands[app.get_subcommands({}).at(before)] = std::move(run);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (const auto& [sub, run] : commands) {
      if (sub->parsed()) return run();
    }
    return 2;
  } catch (const lpvbox::InputError& e) {
    // The library names its options' fields; the user typed flags.
    std::cerr << "lpvbox: error: " << lpvbox::cli::with_flag_names(e.what()) << "\n";
    return 2;
  } catch (const lpvbox::NumericalError& e) {
    std::cerr << "lpvbox: numerical failure: " << lpvbox::cli::with_flag_names(e.what()) << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "lpvbox: internal error: " << e.what() << "\n";
    return 4;
  }
}
