#include <lpvbox/errors.hpp>
#include <lpvbox/highway/traffic/driver.hpp>
#include <lpvbox/highway/episode/prediction_callback.hpp>
#include <lpvbox/highway/traffic/vehicle_model.hpp>
#include <lpvbox/highway/prediction/vehicle_predictor.hpp>

namespace lpvbox::highway {

HighwayPredictionOptions prediction_options(const Scenario& scenario) {
  HighwayPredictionOptions options;
  options.method = scenario.predictor;
  options.horizon = scenario.horizon;
  options.dt = scenario.dt;
  options.lane_model = scenario.lane_model;
  options.theta_constant = scenario.theta_constant;
  options.jam_distance = kJamDistance;
  options.time_gap = kTimeGap;
  options.decision_period = 1.0;  // simulation.hpp: decisions every 1 s
  options.ego_max_acceleration = kMaxAcceleration;
  return options;
}

PredictionCallback make_prediction_callback(const Scenario& scenario) {
  const HighwayPredictionOptions options = prediction_options(scenario);
  validate(options);
  return [options](const TrafficSnapshot& snapshot) { return predict_traffic(snapshot, options); };
}

}  // namespace lpvbox::highway
