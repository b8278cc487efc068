#pragma once
// Internal to the library: the pieces of predict() that the subdivision method and the
// validation reuse. Not installed.

#include <lpvbox/integrator/integrator.hpp>
#include <lpvbox/interval/box.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/predictor/interval_predictor.hpp>

#include <memory>
#include <optional>

namespace lpvbox::detail {

/// The bounds of one run of a predictor, in the coordinates it runs in.
struct Trajectory {
  TimeSeries lower, upper;                         ///< (K+1) x n
  std::optional<TimeSeries> tube_lower, tube_upper;  ///< K x n, guaranteed integrator only
};

std::unique_ptr<Integrator> make_integrator(IntegratorKind kind, Eigen::Index n);

/// Runs `predictor` from z0 over `steps` steps of `dt` and stores every row.
Trajectory integrate(const IntervalPredictor& predictor, Integrator& integrator, const Box& z0,
                     double dt, Eigen::Index steps);

/// The subdivision method (src/subdivision.cpp): the fields `lower`, `upper`, `tube_*` of `p`,
/// in the model's coordinates with the centre added.
void predict_subdivision(const LpvSystem& system, const PredictionOptions& options,
                         Eigen::Index steps, Prediction& p);

}  // namespace lpvbox::detail
