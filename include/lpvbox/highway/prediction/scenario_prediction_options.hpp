#pragma once
/// @file
/// The predictor options a scenario sets (spec/highway.md), for the prediction callback of an
/// episode and for the robust planner alike.

#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/highway/traffic/scenario.hpp>

namespace lpvbox::highway {

/// The predictor options of `scenario`: its predictor, horizon, dt, lane model and
/// theta_constant, the driver constants d0 and T of driver.hpp, decisions every 1 s and the
/// ego's acceleration bound of vehicle_model.hpp; everything else the predictor's defaults
/// (Pi of spec/highway.md, |omega_x| <= 1 m/s, |omega_y| <= 0.5 m/s).
[[nodiscard]] HighwayPredictionOptions prediction_options(const Scenario& scenario);

}  // namespace lpvbox::highway
