#include <lpvbox/highway/prediction/scenario_prediction_options.hpp>
#include <lpvbox/highway/traffic/driver.hpp>
#include <lpvbox/highway/traffic/vehicle_model.hpp>

#include <algorithm>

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
  options.bicycle_remainders = scenario.remainders == BicycleRemainders::on;
  if (scenario.remainders == BicycleRemainders::first_period)
    options.bicycle_period = std::min(options.decision_period, options.horizon);
  return options;
}

}  // namespace lpvbox::highway
