// PredictionWorkspace (include/lpvbox/highway/prediction/prediction_workspace.hpp): pure
// memoisation, so the longitudinal and lateral predictions give the same bits with a workspace
// (fresh or reused across vehicles, pieces kept or not, moved) as without one, also when the
// options change between calls.

#include <lpvbox/highway/prediction/lane_frames.hpp>
#include <lpvbox/highway/prediction/lateral_model.hpp>
#include <lpvbox/highway/prediction/longitudinal_model.hpp>
#include <lpvbox/highway/prediction/prediction_workspace.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

namespace lpvbox::highway {
namespace {

std::vector<std::uint64_t> bits_of(const std::vector<Bounds>& rows) {
  std::vector<std::uint64_t> out(2 * rows.size());
  std::memcpy(out.data(), rows.data(), out.size() * sizeof(double));
  return out;
}

std::vector<std::uint64_t> bits_of(const LongitudinalTrack& t) {
  std::vector<std::uint64_t> out;
  for (const auto* rows : {&t.x, &t.v, &t.x_tube, &t.v_tube}) {
    const std::vector<std::uint64_t> b = bits_of(*rows);
    out.insert(out.end(), b.begin(), b.end());
  }
  return out;
}

std::vector<std::uint64_t> bits_of(const LateralTrack& t) {
  std::vector<std::uint64_t> out = bits_of(t.y);
  const std::vector<std::uint64_t> b = bits_of(t.heading);
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

TEST(PredictionWorkspace, GivesTheBitsOfPredictionsWithoutOne) {
  HighwayPredictionOptions options;
  const Eigen::Index steps = step_count(options.horizon, options.dt);
  const std::vector<double> decisions =
      decision_steps(0.0, static_cast<double>(steps), options.dt, options.decision_period);
  for (const bool keep : {false, true}) {
    PredictionWorkspace workspace(keep);
    for (int trial = 0; trial < 6; ++trial) {
      ObservedVehicle front, vehicle;
      front.id = 1;
      front.target_lane = 1;
      front.state = {60.0 + 3.0 * trial, 4.0, 22.0 + trial, 0.01};
      front.desired_speed = 25.0;
      vehicle.id = 2;
      vehicle.target_lane = trial % 3;
      vehicle.lane_changes = trial % 2 == 0;
      vehicle.state = {30.0, 4.0 * (trial % 3) + 0.3, 24.0 - trial, -0.02};
      vehicle.desired_speed = 26.0;
      if (trial % 3 == 1) vehicle.observation_error = {0.5, 0.2, 0.3, 0.01};
      const LongitudinalTrack front_track = predict_longitudinal(front, {}, steps, options);
      ASSERT_EQ(bits_of(predict_longitudinal(front, {}, steps, options, &workspace)),
                bits_of(front_track));
      const LongitudinalTrack track = predict_longitudinal(vehicle, {&front_track}, steps, options);
      const LongitudinalTrack with =
          predict_longitudinal(vehicle, {&front_track}, steps, options, &workspace);
      ASSERT_EQ(bits_of(with), bits_of(track)) << trial;
      EXPECT_EQ(with.method, track.method);
      const LateralTrack lateral = predict_lateral(vehicle, track, 3, 4.0, decisions, options);
      ASSERT_EQ(bits_of(predict_lateral(vehicle, track, 3, 4.0, decisions, options, &workspace)),
                bits_of(lateral))
          << trial;
    }
    // A workspace moved from keeps its contents in the new one.
    PredictionWorkspace moved = std::move(workspace);
    ObservedVehicle alone;
    alone.state = {0.0, 0.0, 20.0, 0.0};
    alone.desired_speed = 22.0;
    EXPECT_EQ(bits_of(predict_longitudinal(alone, {}, steps, options, &moved)),
              bits_of(predict_longitudinal(alone, {}, steps, options)));
  }
}

TEST(PredictionWorkspace, OtherOptionsStartFromAnEmptyWorkspace) {
  // The kept lateral pieces are keyed by the speed interval and the centre, not by the options:
  // a workspace filled with one omega_y (the lateral input bound) and then used with a larger one
  // must not hand back the pieces of the first, whose boxes would be too narrow for the second.
  HighwayPredictionOptions narrow, wide;
  wide.omega_y = 2.0 * narrow.omega_y;
  const Eigen::Index steps = step_count(narrow.horizon, narrow.dt);
  const std::vector<double> decisions =
      decision_steps(0.0, static_cast<double>(steps), narrow.dt, narrow.decision_period);
  ObservedVehicle vehicle;
  vehicle.id = 2;
  vehicle.target_lane = 1;
  vehicle.state = {30.0, 4.3, 24.0, -0.02};
  vehicle.desired_speed = 26.0;
  for (const bool keep : {false, true}) {
    PredictionWorkspace workspace(keep);
    for (const HighwayPredictionOptions* options : {&narrow, &wide, &narrow, &wide}) {
      const LongitudinalTrack track = predict_longitudinal(vehicle, {}, steps, *options);
      const LateralTrack alone = predict_lateral(vehicle, track, 3, 4.0, decisions, *options);
      ASSERT_EQ(bits_of(predict_longitudinal(vehicle, {}, steps, *options, &workspace)),
                bits_of(track));
      ASSERT_EQ(
          bits_of(predict_lateral(vehicle, track, 3, 4.0, decisions, *options, &workspace)),
          bits_of(alone))
          << "omega_y = " << options->omega_y << ", keep = " << keep;
    }
    // The two options sets give different boxes (the test would not see a stale piece else).
    const LongitudinalTrack track = predict_longitudinal(vehicle, {}, steps, narrow);
    EXPECT_NE(bits_of(predict_lateral(vehicle, track, 3, 4.0, decisions, narrow)),
              bits_of(predict_lateral(vehicle, track, 3, 4.0, decisions, wide)));
  }
}

}  // namespace
}  // namespace lpvbox::highway
