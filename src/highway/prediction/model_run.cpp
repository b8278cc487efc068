#include "model_run.hpp"

#include <lpvbox/errors.hpp>

#include <utility>

namespace lpvbox::highway::detail {

ModelRun run_model(const LpvSystem& system, const HighwayPredictionOptions& options,
                   bool time_invariant_parameters, double dt, Eigen::Index steps,
                   PredictionCache* cache) {
  PredictionOptions po;
  po.method = options.method;
  if (po.method == Method::subdivision && !time_invariant_parameters) po.method = Method::novel;
  po.integrator = options.integrator;
  po.aggregation = options.aggregation;
  po.dt = dt;
  po.horizon = static_cast<double>(steps) * dt;
  po.split = options.split;
  // One basis: the highway's models are Metzler or have their own lateral treatment, and the
  // planner's latency pays for every extra basis (issue 23).
  po.coordinates = Coordinates::single;
  Prediction p = cache != nullptr ? predict(system, po, *cache) : predict(system, po);
  LPVBOX_DEMAND(p.steps() == steps);
  ModelRun run;
  run.method = po.method;
  run.lower = std::move(p.lower);
  run.upper = std::move(p.upper);
  if (p.tube_lower) {
    run.tube_lower = std::move(*p.tube_lower);
    run.tube_upper = std::move(*p.tube_upper);
  } else {
    run.tube_lower = run.lower.topRows(steps).cwiseMin(run.lower.bottomRows(steps));
    run.tube_upper = run.upper.topRows(steps).cwiseMax(run.upper.bottomRows(steps));
  }
  return run;
}

}  // namespace lpvbox::highway::detail
