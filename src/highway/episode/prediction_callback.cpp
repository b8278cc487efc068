#include <lpvbox/highway/episode/prediction_callback.hpp>
#include <lpvbox/highway/prediction/vehicle_predictor.hpp>

namespace lpvbox::highway {

PredictionCallback make_prediction_callback(const Scenario& scenario) {
  const HighwayPredictionOptions options = prediction_options(scenario);
  validate(options);
  return [options](const TrafficSnapshot& snapshot) { return predict_traffic(snapshot, options); };
}

}  // namespace lpvbox::highway
