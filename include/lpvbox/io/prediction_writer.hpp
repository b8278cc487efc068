#pragma once
/// @file
/// Prediction outputs of spec/cli.md: JSON and CSV.

#include <lpvbox/prediction.hpp>

#include <string>

namespace lpvbox::io {

/// The JSON object of `lpvbox predict` (spec/cli.md): name, states, method, integrator, dt,
/// t, lower, upper, plus "transform" (method and condition number) for the novel method.
/// Numbers are written with round-trip precision; a non-finite bound (a diverged naive
/// prediction) is written as null.
std::string prediction_to_json(const Prediction& prediction);

/// CSV: header `t,<state>_lower,...,<state>_upper,...`, then one row per time, round-trip precision.
std::string prediction_to_csv(const Prediction& prediction);

}  // namespace lpvbox::io
