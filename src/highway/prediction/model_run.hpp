#pragma once
// Internal to the highway predictor: one LPV model run through lpvbox::predict() with the method
// of the options. Not installed.

#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/model/lpv_system.hpp>
#include <lpvbox/prediction.hpp>

#include "../../two_state/run_rows.hpp"

#include <Eigen/Core>

namespace lpvbox::highway::detail {

/// Grid rows (steps + 1) and step tubes (steps rows) of one run, in the model's coordinates.
using ModelRun = lpvbox::detail::RunRows;

/// Runs `system` over `steps` steps of `dt`. `time_invariant_parameters` says whether the
/// model's parameters are constant in time along every true trajectory: subdivision is only
/// sound then, otherwise the novel predictor runs instead. Without a tube (Euler integrator) the
/// tube rows are the hull of the two grid rows (not guaranteed, as Euler itself).
/// With `cache`, predict() shares its changes of coordinates and integrators (the same result).
ModelRun run_model(const LpvSystem& system, const HighwayPredictionOptions& options,
                   bool time_invariant_parameters, double dt, Eigen::Index steps,
                   PredictionCache* cache = nullptr);

}  // namespace lpvbox::highway::detail
