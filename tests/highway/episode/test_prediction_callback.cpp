// The prediction callback of `lpvbox highway`: the scenario's settings reach the predictor, and
// on scenarios A and B the predicted boxes contain the true bicycle-model traffic.

#include <gtest/gtest.h>

#include <lpvbox/highway/episode/containment.hpp>
#include <lpvbox/highway/episode/prediction_callback.hpp>
#include <lpvbox/highway/traffic/scenarios.hpp>
#include <lpvbox/highway/episode/simulation.hpp>

namespace lpvbox::highway {
namespace {

TEST(PredictionCallback, OptionsFollowTheScenario) {
  Scenario scenario = scenario_right_hand_traffic();
  scenario.predictor = Method::naive;
  scenario.horizon = 1.0;
  scenario.theta_constant = false;
  const HighwayPredictionOptions options = prediction_options(scenario);
  EXPECT_EQ(options.method, Method::naive);
  EXPECT_EQ(options.horizon, 1.0);
  EXPECT_EQ(options.dt, 1.0 / 15.0);
  EXPECT_EQ(options.lane_model, LaneModel::right);
  EXPECT_FALSE(options.theta_constant);
  EXPECT_EQ(options.jam_distance, 10.0);
  EXPECT_EQ(options.time_gap, 2.5);
  EXPECT_EQ(options.decision_period, 1.0);
  EXPECT_EQ(prediction_options(scenario_lone_target()).method, Method::novel);
  scenario.predictor = Method::subdivision;
  scenario.theta_constant = true;
  EXPECT_EQ(prediction_options(scenario).method, Method::subdivision);
  EXPECT_TRUE(prediction_options(scenario).theta_constant);
}

TEST(PredictionCallback, BoxesOfEveryOtherVehicleOverTheHorizon) {
  for (const Scenario& scenario : {scenario_lone_target(), scenario_cut_in()}) {
    const Episode episode = simulate(scenario, make_prediction_callback(scenario));
    ASSERT_EQ(episode.predictions.size(), 20U) << scenario.name;
    for (std::size_t p = 0; p < episode.predictions.size(); ++p) {
      const TrafficPrediction& prediction = episode.predictions[p];
      EXPECT_DOUBLE_EQ(prediction.t0, static_cast<double>(p));
      ASSERT_EQ(prediction.ids, std::vector<int>{1});
      ASSERT_EQ(prediction.boxes[0].size(), 31U);  // k = 0..30, horizon 2 s
    }
    const ContainmentReport report = check_containment(episode);
    EXPECT_EQ(report.checked, 19 * 31 + 16) << scenario.name;
    EXPECT_EQ(report.outside, 0) << scenario.name;
  }
}

}  // namespace
}  // namespace lpvbox::highway
