#pragma once
/// @file
/// The prediction the ego makes at each decision time of `lpvbox highway`: the per-vehicle
/// interval predictor (vehicle_predictor.hpp) with the options a scenario sets.

#include <lpvbox/highway/episode/simulation.hpp>
#include <lpvbox/highway/prediction/scenario_prediction_options.hpp>
#include <lpvbox/highway/traffic/scenario.hpp>

namespace lpvbox::highway {

/// A callback running highway::predict_traffic with prediction_options(scenario)
/// (scenario_prediction_options.hpp).
[[nodiscard]] PredictionCallback make_prediction_callback(const Scenario& scenario);

}  // namespace lpvbox::highway
