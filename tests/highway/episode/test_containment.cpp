// check_containment (episode/containment.hpp) on a hand-built episode: the hull's boxes, and the
// union of the modes (spec/highway.md: every trajectory lies in one of them).

#include <lpvbox/highway/episode/containment.hpp>

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace lpvbox::highway {
namespace {

/// The ego (id 0) and vehicle 7; one step of truth at t = 0, vehicle 7 at y = 6 (between lanes
/// 1 and 2); one prediction whose hull holds it.
Episode episode_with_truth_between_lanes() {
  Episode episode;
  episode.dt = 1.0 / 15.0;
  episode.decision_steps = 15;
  episode.lanes = 3;
  episode.vehicles.resize(2);
  episode.vehicles[0].id = 0;
  episode.vehicles[1].id = 7;
  episode.t = {0.0};
  episode.states = {{{0.0, 4.0, 25.0, 0.0}, {100.0, 6.0, 23.0, 0.0}}};
  episode.decision_indices = {0};
  TrafficPrediction prediction;
  prediction.ids = {7};
  prediction.boxes = {{StateBox{{99.0, 101.0}, {3.0, 9.0}, {22.0, 24.0}, {-0.1, 0.1}}}};
  episode.predictions = {prediction};
  return episode;
}

TEST(Containment, TheTruthMustLieInOneModeNotOnlyInTheirHull) {
  Episode episode = episode_with_truth_between_lanes();
  ContainmentReport report = check_containment(episode);
  EXPECT_EQ(report.checked, 1);
  EXPECT_EQ(report.outside, 0);
  // Two modes around the lanes' centres 4 and 8: y = 6 is in their hull, in neither.
  const StateBox near4{{99.0, 101.0}, {3.0, 5.0}, {22.0, 24.0}, {-0.1, 0.1}};
  const StateBox near8{{99.0, 101.0}, {7.0, 9.0}, {22.0, 24.0}, {-0.1, 0.1}};
  episode.predictions[0].modes = {std::make_shared<const std::vector<PredictedMode>>(
      std::vector<PredictedMode>{PredictedMode{{1}, {near4}}, PredictedMode{{2}, {near8}}})};
  report = check_containment(episode);
  EXPECT_EQ(report.outside, 1);
  EXPECT_EQ(report.outside_modes, 1);
  ASSERT_TRUE(report.worst);
  EXPECT_EQ(report.worst->component, "y");
  EXPECT_DOUBLE_EQ(report.worst->excess, 1.0);  // 1 m from either mode
  // A mode that reaches y = 6: contained.
  std::vector<PredictedMode> reaching = *episode.predictions[0].modes[0];
  reaching[1].boxes[0].y = {5.5, 9.0};
  episode.predictions[0].modes[0] =
      std::make_shared<const std::vector<PredictedMode>>(std::move(reaching));
  report = check_containment(episode);
  EXPECT_EQ(report.outside, 0);
  EXPECT_EQ(report.outside_modes, 0);
}

}  // namespace
}  // namespace lpvbox::highway
