#include "commands.hpp"

#include <lpvbox/io/model_reader.hpp>
#include <lpvbox/io/transform_writer.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace lpvbox::cli {

Command add_transform_command(CLI::App& app) {
  auto model = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "transform", "Print the change of coordinates that brings A0 of MODEL to Metzler form "
                   "(lemmas 2-3), or exit 3 with the reason");
  sub->add_option("MODEL", *model, "model file (JSON, spec/model-format.md)")->required();
  return [model] {
    const LpvSystem system = io::read_model_file(*model);
    // The chosen basis, and the further ones predict's default (--coordinates intersect) runs.
    const std::vector<MetzlerTransform> bases = intersection_bases(system.dynamics().A0());
    std::vector<TransformMethod> further;
    for (std::size_t j = 1; j < bases.size(); ++j) further.push_back(bases[j].method);
    std::cout << io::transform_to_json(bases.front(), further);
    return 0;
  };
}

}  // namespace lpvbox::cli
