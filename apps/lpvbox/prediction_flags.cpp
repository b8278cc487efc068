#include "prediction_flags.hpp"

#include <lpvbox/errors.hpp>
#include <lpvbox/unavailable.hpp>

#include <string>

namespace lpvbox::cli {

void PredictionFlags::add_to(CLI::App& command) {
  command
      .add_option("--method", method,
                  "novel: Theorem 1, eq. IP_main, after the change of coordinates of lemmas 2-3; "
                  "naive: eq. IP_direct on the elementwise hull of the admissible set; "
                  "subdivision: not available in this version")
      ->check(CLI::IsMember({"novel", "naive", "subdivision"}))
      ->capture_default_str();
  command
      .add_option("--integrator", integrator,
                  "euler: x_{k+1} = x_k + dt f(x_k, t_k), the paper's discretisation, NOT sound "
                  "for the continuous-time system; guaranteed: not available in this version")
      ->check(CLI::IsMember({"euler", "guaranteed"}))
      ->capture_default_str();
  command.add_option("--dt", dt, "time step [s] (default: the model's dt)")
      ->check(CLI::PositiveNumber);
  command.add_option("--horizon", horizon, "prediction horizon [s] (default: the model's)")
      ->check(CLI::PositiveNumber);
  command.add_option("--split", split, "sub-boxes per uncertain dimension, for subdivision")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

PredictionOptions PredictionFlags::to_options() const {
  PredictionOptions options;
  if (method == "subdivision") {
    throw InputError(std::string(messages::subdivision_unavailable));
  }
  options.method = method == "naive" ? Method::naive : Method::novel;
  if (integrator == "guaranteed") {
    throw InputError(std::string(messages::guaranteed_integrator_unavailable));
  }
  options.integrator = IntegratorKind::euler;
  options.dt = dt;
  options.horizon = horizon;
  return options;
}

}  // namespace lpvbox::cli
