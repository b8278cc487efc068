#include "prediction_flags.hpp"

#include <lpvbox/errors.hpp>

#include <string>

namespace lpvbox::cli {

void PredictionFlags::add_to(CLI::App& command) {
  command
      .add_option("--method", method,
                  "novel: Theorem 1, eq. IP_main, after the change of coordinates of lemmas 2-3; "
                  "naive: eq. IP_direct on the elementwise hull of the admissible set; "
                  "subdivision: eq. IP_direct on a grid of sub-boxes of the parameter set and of "
                  "the initial box, hull of the results (Leurent 2018) -- VALID ONLY WHEN THETA IS "
                  "CONSTANT IN TIME")
      ->check(CLI::IsMember({"novel", "naive", "subdivision"}))
      ->capture_default_str();
  command
      .add_option("--integrator", integrator,
                  "guaranteed: sound for the continuous-time system (every step enclosed, "
                  "rounding included; docs/soundness.md); euler: x_{k+1} = x_k + dt f(x_k, t_k), "
                  "the paper's discretisation, NOT sound (it can miss a true trajectory)")
      ->check(CLI::IsMember({"guaranteed", "euler"}))
      ->capture_default_str();
  command
      .add_option("--aggregation", aggregation,
                  "how the novel predictor bounds the vertex term sum_i lambda_i dA_i x: sum (the "
                  "paper's), max (elementwise max over the vertices), max-lemma1 (max over the "
                  "vertices of Lemma 1's exact bound per vertex; never looser than max)")
      ->check(CLI::IsMember({"sum", "max", "max-lemma1"}))
      ->capture_default_str();
  command
      .add_option("--coordinates", coordinates,
                  "which coordinates the novel method runs in: intersect (every stable change of "
                  "coordinates at once -- split, eigen, real-jordan, schur, rotating -- the boxes "
                  "intersected after every step; guaranteed integrator only), single (the one "
                  "basis of `lpvbox transform`)")
      ->check(CLI::IsMember({"intersect", "single"}))
      ->capture_default_str();
  command.add_option("--dt", dt, "time step [s] (default: the model's dt)")
      ->check(CLI::PositiveNumber);
  command.add_option("--horizon", horizon, "prediction horizon [s] (default: the model's)")
      ->check(CLI::PositiveNumber);
  command.add_option("--split", split, "sub-boxes per uncertain dimension, for subdivision")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
}

PredictionOptions PredictionFlags::to_options() const {
  PredictionOptions options;
  options.method = parse_method(method, "--method");
  options.integrator = parse_integrator(integrator, "--integrator");
  options.aggregation = parse_aggregation(aggregation, "--aggregation");
  options.dt = dt;
  options.horizon = horizon;
  options.split = split;
  options.coordinates = parse_coordinates(coordinates, "--coordinates");
  return options;
}

}  // namespace lpvbox::cli
