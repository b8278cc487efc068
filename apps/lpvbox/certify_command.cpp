// `lpvbox certify MODEL` (spec/cli.md): the LMIs of Theorem 1, solved by CSDP and re-checked.
#include "commands.hpp"

#include <lpvbox/certificate/certification_writer.hpp>
#include <lpvbox/certificate/theorem1_certificate.hpp>
#include <lpvbox/io/model_reader.hpp>

#include <iostream>
#include <memory>
#include <string>

namespace lpvbox::cli {

Command add_certify_command(CLI::App& app) {
  auto model = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand(
      "certify",
      "Search a Theorem 1 certificate (input-to-state stability of the novel predictor) for "
      "MODEL, in the coordinates predict uses; exit 0 when found, 1 when not (with a diagnosis)");
  sub->add_option("MODEL", *model, "model file (JSON, spec/model-format.md)")->required();
  return [model] {
    const LpvSystem system = io::read_model_file(*model);
    const CertificationResult result = certify(system);
    std::cout << certification_to_json(result);
    return result.feasible ? 0 : 1;
  };
}

}  // namespace lpvbox::cli
