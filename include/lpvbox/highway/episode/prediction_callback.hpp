#pragma once
/// @file
/// The prediction the ego makes at each decision time of `lpvbox highway`: the per-vehicle
/// interval predictor (vehicle_predictor.hpp) with the options a scenario sets.

#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/highway/traffic/scenario.hpp>
#include <lpvbox/highway/episode/simulation.hpp>

namespace lpvbox::highway {

/// The predictor options of `scenario`: its predictor, horizon, dt, lane model and
/// theta_constant, the driver constants d0 and T of driver.hpp, decisions every 1 s and the
/// ego's acceleration bound of vehicle_model.hpp; everything else the predictor's defaults
/// (Pi of spec/highway.md, |omega_x| <= 1 m/s, |omega_y| <= 0.5 m/s).
[[nodiscard]] HighwayPredictionOptions prediction_options(const Scenario& scenario);

/// A callback running highway::predict_traffic with prediction_options(scenario).
[[nodiscard]] PredictionCallback make_prediction_callback(const Scenario& scenario);

}  // namespace lpvbox::highway
