#include "commands.hpp"

#include <lpvbox/io/model_reader.hpp>
#include <lpvbox/io/transform_writer.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include <iostream>
#include <memory>
#include <string>

namespace lpvbox::cli {

Command add_transform_command(CLI::App& app) {
  auto model = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "transform", "Print the change of coordinates that brings A0 of MODEL to Metzler form "
                   "(lemmas 2-3), or exit 3 with the reason");
  sub->add_option("MODEL", *model, "model file (JSON, spec/model-format.md)")->required();
  return [model] {
    const LpvSystem system = io::read_model_file(*model);
    std::cout << io::transform_to_json(choose_metzler_transform(system.dynamics().A0()));
    return 0;
  };
}

}  // namespace lpvbox::cli
