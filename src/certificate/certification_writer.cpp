#include <lpvbox/certificate/certification_writer.hpp>

#include <nlohmann/json.hpp>

#include <cmath>

namespace lpvbox {
namespace {

nlohmann::ordered_json number(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

}  // namespace

std::string certification_to_json(const CertificationResult& result) {
  nlohmann::ordered_json out;
  out["feasible"] = result.feasible;
  out["solver"] = result.solver;
  out["margin"] = result.margin ? number(*result.margin) : nlohmann::ordered_json(nullptr);
  if (result.feasible && result.certificate) {
    nlohmann::ordered_json certificate;
    for (std::size_t k = 0; k < Theorem1Certificate::matrix_count; ++k) {
      nlohmann::ordered_json diagonal = nlohmann::ordered_json::array();
      for (const double v : result.certificate->diagonal(k)) diagonal.push_back(number(v));
      certificate[std::string(Theorem1Certificate::names[k])] = std::move(diagonal);
    }
    out["certificate"] = std::move(certificate);
  }
  if (result.check) {
    out["check"] = {{"max_eig_upsilon", number(result.check->max_eig_upsilon)},
                    {"min_positivity", number(result.check->min_positivity)}};
  }
  if (!result.feasible) out["diagnosis"] = result.diagnosis;
  return out.dump() + "\n";
}

}  // namespace lpvbox
