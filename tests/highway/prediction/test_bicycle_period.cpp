// HighwayPredictionOptions::bicycle_period (src/highway/prediction/bicycle_period.cpp): the
// first period's boxes are those of a prediction with the bicycle's remainders over that
// period, the later ones the LPV form's, bit for bit; out-of-range periods are refused.

#include <lpvbox/errors.hpp>
#include <lpvbox/highway/prediction/traffic_predictor.hpp>
#include <lpvbox/highway/prediction/vehicle_predictor.hpp>

#include "../snapshot_builders.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace lpvbox::highway {
namespace {

bool same(const StateBox& a, const StateBox& b) {
  return a.x == b.x && a.y == b.y && a.v == b.v && a.heading == b.heading;
}

/// Three lanes: a vehicle halfway through a lane change at 12 m/s (where the bicycle leaves its
/// LPV form, docs/planner.md), one that may change lanes, and their fronts.
TrafficSnapshot lane_changes_at_low_speed() {
  TrafficSnapshot snap;
  snap.lanes = 3;
  snap.t0 = 3.0;
  ObservedVehicle changing = testing::on_lane(1, 2, 40.0, 12.0, 14.0);
  changing.state.y = 6.0;  // 2 m from lane 2's centre, towards it
  changing.state.heading = 0.3;
  changing.lane_changes = true;
  ObservedVehicle may_change = testing::on_lane(2, 1, 60.0, 20.0, 24.0);
  may_change.lane_changes = true;
  snap.vehicles = {changing, may_change, testing::on_lane(3, 2, 75.0, 13.0),
                   testing::on_lane(4, 1, 110.0, 22.0)};
  snap.ego.id = 0;  // in lane 0 at 20 m/s, behind them all, over 2 s
  for (int k = 0; k <= 30; ++k) {
    snap.ego.states.push_back({20.0 * k / 15.0, 0.0, 20.0, 0.0});
    snap.ego.target_lanes.push_back(0);
  }
  return snap;
}

TEST(BicyclePeriod, TheFirstPeriodTakesTheRemaindersAndTheRestTheLpvForm) {
  const TrafficSnapshot snap = lane_changes_at_low_speed();
  HighwayPredictionOptions lpv;  // 2 s horizon
  HighwayPredictionOptions hybrid = lpv;
  hybrid.bicycle_period = 1.0;
  HighwayPredictionOptions first = lpv;
  first.horizon = 1.0;
  first.bicycle_remainders = true;
  const TrafficPrediction got = predict_traffic(snap, hybrid);
  const TrafficPrediction want_late = predict_traffic(snap, lpv);
  const TrafficPrediction want_first = predict_traffic(snap, first);
  const std::size_t period = 15;  // 1 s of dt = 1/15 s
  ASSERT_EQ(got.ids, want_late.ids);
  bool differs = false;  // the remainders change a first-period box (else the test shows nothing)
  for (std::size_t i = 0; i < got.boxes.size(); ++i) {
    ASSERT_EQ(got.boxes[i].size(), want_late.boxes[i].size());
    ASSERT_EQ(want_first.boxes[i].size(), period + 1);
    for (std::size_t k = 0; k < got.boxes[i].size(); ++k) {
      const StateBox& want = k <= period ? want_first.boxes[i][k] : want_late.boxes[i][k];
      EXPECT_TRUE(same(got.boxes[i][k], want)) << "vehicle " << i << " step " << k;
      if (k <= period) differs = differs || !same(want_first.boxes[i][k], want_late.boxes[i][k]);
    }
    // The lane hypotheses of the LPV form's horizon, their first rows the vehicle's box.
    const std::vector<PredictedMode>& modes = modes_of(got, i);
    ASSERT_EQ(modes.size(), modes_of(want_late, i).size());
    for (std::size_t m = 0; m < modes.size(); ++m) {
      EXPECT_EQ(modes[m].lanes, modes_of(want_late, i)[m].lanes);
      for (std::size_t k = 0; k < modes[m].boxes.size(); ++k) {
        const StateBox& want =
            k <= period ? want_first.boxes[i][k] : modes_of(want_late, i)[m].boxes[k];
        EXPECT_TRUE(same(modes[m].boxes[k], want)) << "vehicle " << i << " mode " << m;
      }
    }
  }
  EXPECT_TRUE(differs);
  EXPECT_FALSE(modes_of(got, 1).empty());  // the vehicle that may change lanes has modes
}

TEST(BicyclePeriod, RejectsAPeriodOutsideTheHorizon) {
  const TrafficSnapshot snap = lane_changes_at_low_speed();
  for (const double period : {-0.5, 2.5, std::nan("")}) {
    HighwayPredictionOptions o;
    o.bicycle_period = period;
    EXPECT_THAT([&] { (void)predict_traffic(snap, o); },
                ::testing::ThrowsMessage<InputError>(::testing::StartsWith(
                    "bicycle_period: expected a number in [0, horizon], got ")));
  }
  // A TrafficPredictor makes one kind of prediction: the caller composes the two.
  HighwayPredictionOptions o;
  o.bicycle_period = 1.0;
  EXPECT_THAT([&] { TrafficPredictor predictor(snap, o); },
              ::testing::ThrowsMessage<InputError>(
                  ::testing::HasSubstr("bicycle_period: expected 0 for a TrafficPredictor")));
}

}  // namespace
}  // namespace lpvbox::highway
