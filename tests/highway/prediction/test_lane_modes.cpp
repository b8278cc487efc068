// Per-lane modes of the highway predictor (spec/highway.md, `modes`; docs/highway.md "Lane
// hypotheses"): the structure of the hypotheses, their containment of the LPV truth (each
// trajectory in the mode whose lanes it follows), and the gap between modes that the hull fills.

#include <lpvbox/highway/prediction/vehicle_predictor.hpp>

#include "../lpv_truth.hpp"
#include "../snapshot_builders.hpp"

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <vector>

namespace lpvbox::highway {
namespace {

/// A vehicle on the centre of lane 1 of 3, 25 m/s, no front vehicle, that may change lanes; the
/// ego far behind. t0 = 0: decision instants at 0 and 1 s within the 2 s horizon.
TrafficSnapshot lone_lane_changer() {
  TrafficSnapshot snap;
  snap.lanes = 3;
  snap.vehicles.push_back(testing::on_lane(1, 1, 200.0, 25.0));
  snap.vehicles[0].lane_changes = true;
  return snap;
}

TEST(LaneModes, OneModePerLanePathFromTheDecisionInstants) {
  const TrafficPrediction p = predict_traffic(lone_lane_changer(), {});
  ASSERT_EQ(p.modes.size(), 1u);
  // By hand: from lane 1, at t = 0 to 0, 1 or 2; at t = 1 s to a neighbour or the same lane
  // (lane 0 and lane 2 have one neighbour each on 3 lanes): 2 + 3 + 2 paths.
  std::set<std::vector<int>> paths;
  for (const PredictedMode& m : modes_of(p, 0)) paths.insert(m.lanes);
  const std::set<std::vector<int>> expected{{1, 0, 0}, {1, 0, 1}, {1, 1, 0}, {1, 1, 1},
                                            {1, 1, 2}, {1, 2, 1}, {1, 2, 2}};
  EXPECT_EQ(paths, expected);
  EXPECT_EQ(modes_of(p, 0).size(), expected.size());  // no duplicate
  // The hull is `boxes`, every mode lies inside it, and x and v are the track's.
  for (const PredictedMode& m : modes_of(p, 0)) {
    ASSERT_EQ(m.boxes.size(), p.boxes[0].size());
    for (std::size_t k = 0; k < m.boxes.size(); ++k) {
      EXPECT_GE(m.boxes[k].y[0], p.boxes[0][k].y[0]);
      EXPECT_LE(m.boxes[k].y[1], p.boxes[0][k].y[1]);
      EXPECT_EQ(m.boxes[k].x, p.boxes[0][k].x);
      EXPECT_EQ(m.boxes[k].v, p.boxes[0][k].v);
    }
  }
  // Without lane changes there is one hypothesis, hence no modes.
  TrafficSnapshot keeps = lone_lane_changer();
  keeps.vehicles[0].lane_changes = false;
  EXPECT_TRUE(modes_of(predict_traffic(keeps, {}), 0).empty());
}

TEST(LaneModes, ASnapshotTakenAfterTheLaneChangesOfT0SwitchesAtTheLaterInstantsOnly) {
  TrafficSnapshot snap = lone_lane_changer();
  snap.lanes_decided = true;
  const TrafficPrediction p = predict_traffic(snap, {});
  std::set<std::vector<int>> paths;
  for (const PredictedMode& m : modes_of(p, 0)) paths.insert(m.lanes);
  EXPECT_EQ(paths, (std::set<std::vector<int>>{{1, 0}, {1, 1}, {1, 2}}));  // at t = 1 s only
  // Before 1 s the three modes are the one lane-keeping box (scenario A's: < 1 m wide).
  for (std::size_t k = 0; k <= 15; ++k)
    EXPECT_LT(p.boxes[0][k].y[1] - p.boxes[0][k].y[0], 1.0) << k;
}

TEST(LaneModes, TheModesLeaveTheGapsBetweenLanesThatTheHullCovers) {
  // A trajectory that switches to lane 0 at t = 0 is, in lane 0's frame, e'' = -k e - theta5 e'
  // + (the disturbance) from e = 4 m: with k in [6.83, 9.83], theta5 about 5, its modes decay as
  // e^{-2.5 t} at least (complex or real roots), so |e(1 s)| <= 4 e^{-2.5} (1 + 2.5) + 0.3 ~ 1.45
  // m: at 1 s the vehicle is within 1.5 m of a lane centre in every mode, never at y = 2 or 6
  // (between lanes), where the hull over the modes is.
  const TrafficPrediction p = predict_traffic(lone_lane_changer(), {});
  const std::size_t k = 15;  // t = 1 s
  for (const double y : {2.0, 6.0}) {
    EXPECT_LE(p.boxes[0][k].y[0], y);
    EXPECT_GE(p.boxes[0][k].y[1], y);
    for (const PredictedMode& m : modes_of(p, 0)) {
      const bool inside = m.boxes[k].y[0] <= y && y <= m.boxes[k].y[1];
      EXPECT_FALSE(inside) << "mode " << m.lanes[0] << m.lanes[1] << m.lanes[2] << " covers y = " << y
                           << ": [" << m.boxes[k].y[0] << ", " << m.boxes[k].y[1] << "]";
    }
  }
  // The mode that keeps its lane is scenario A's lateral box (exact speed, no switch): below
  // 1 m wide over the horizon (docs/highway.md, 0.887 m at 2 s).
  for (const PredictedMode& m : modes_of(p, 0)) {
    if (m.lanes != std::vector<int>{1, 1, 1}) continue;
    for (const StateBox& b : m.boxes) EXPECT_LT(b.y[1] - b.y[0], 1.0);
  }
}

/// Random scenes of 1-5 vehicles that may all change lanes (random lane models, observation
/// errors, t0 on and off the decision grid, novel and naive).
struct ModeScene {
  TrafficSnapshot snapshot;
  testing::EgoPath ego;
  std::vector<std::array<double, 4>> truth0;
  std::vector<int> true_lanes;
  HighwayPredictionOptions options;
  testing::TruthConfig truth;
};

ModeScene mode_scene(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const auto chance = [&](double p) { return std::bernoulli_distribution(p)(rng); };
  ModeScene s;
  const int model = std::uniform_int_distribution<int>(0, 2)(rng);
  s.options.lane_model = model == 0 ? LaneModel::model : model == 1 ? LaneModel::right : LaneModel::all;
  s.options.method = chance(0.25) ? Method::naive : Method::novel;
  s.truth.switch_period = chance(0.5) ? uniform(0.1, 0.5) : 0.0;
  s.truth.bang_bang = chance(0.7);
  TrafficSnapshot& snap = s.snapshot;
  snap.lanes = chance(0.5) ? 3 : 4;
  snap.t0 = chance(0.5) ? 0.0 : uniform(0.0, 5.0);
  s.ego = {uniform(0.0, 20.0), 20.0, 0.0, 0, -1, 0};  // behind everybody, lane 0
  for (long k = 0; k <= 30; ++k) {
    const double t = static_cast<double>(k) * s.options.dt;
    s.snapshot.ego.states.push_back({s.ego.x(t), 0.0, s.ego.v(t), 0.0});
    s.snapshot.ego.target_lanes.push_back(0);
  }
  const int count = std::uniform_int_distribution<int>(1, 5)(rng);
  double x = uniform(40.0, 60.0);
  for (int i = 0; i < count; ++i) {
    ObservedVehicle v;
    v.id = i + 1;
    v.target_lane = std::uniform_int_distribution<int>(0, snap.lanes - 1)(rng);
    v.state = {x, 4.0 * v.target_lane + uniform(-0.5, 0.5), uniform(18.0, 28.0), uniform(-0.03, 0.03)};
    v.desired_speed = uniform(20.0, 28.0);
    v.lane_changes = true;
    if (chance(0.3)) v.observation_error = {0.5, 0.2, 0.3, 0.01};
    const VehicleState& e = v.observation_error;
    s.truth0.push_back({v.state.x + uniform(-e.x, e.x), v.state.y + uniform(-e.y, e.y),
                        v.state.v + uniform(-e.v, e.v), v.state.heading + uniform(-e.heading, e.heading)});
    const std::vector<int> lanes = followed_lanes(v.target_lane, s.options.lane_model, snap.lanes);
    s.true_lanes.push_back(lanes[std::uniform_int_distribution<std::size_t>(0, lanes.size() - 1)(rng)]);
    snap.vehicles.push_back(v);
    x += uniform(30.0, 70.0);
  }
  return s;
}

TEST(LaneModes, EveryTrajectoryLiesInTheModeOfItsLanes) {
  int valid = 0, skipped = 0;
  long checked = 0, misses = 0;
  for (std::uint64_t seed = 1; valid < 60 && seed < 200; ++seed) {
    ModeScene s = mode_scene(seed);
    const TrafficPrediction p = predict_traffic(s.snapshot, s.options);
    std::mt19937_64 rng(seed * 104729);
    const testing::TruthRun truth =
        testing::simulate_truth(s.snapshot, s.truth0, s.true_lanes, &s.ego, s.options, 30, s.truth, rng);
    if (truth.order_changed || truth.min_speed < 2.0) {  // outside the model's assumptions
      ++skipped;
      continue;
    }
    ++valid;
    for (std::size_t i = 0; i < truth.states.size(); ++i) {
      ASSERT_FALSE(modes_of(p, i).empty()) << "seed " << seed;  // every vehicle may change lanes
      const auto mode =
          std::find_if(modes_of(p, i).begin(), modes_of(p, i).end(),
                       [&](const PredictedMode& m) { return m.lanes == truth.lane_paths[i]; });
      ASSERT_NE(mode, modes_of(p, i).end())
          << "seed " << seed << " vehicle " << i << ": no mode for its lanes";
      for (std::size_t k = 0; k < truth.states[i].size(); ++k) {
        const StateBox& b = mode->boxes[k];
        const std::array<const Bounds*, 4> box{&b.x, &b.y, &b.v, &b.heading};
        for (std::size_t c = 0; c < 4; ++c) {
          const double z = truth.states[i][k][c];
          const double tol = 1e-7 * (1.0 + std::abs(z));  // RK4's own error on the truth
          if ((*box[c])[0] - z > tol || z - (*box[c])[1] > tol) {
            if (misses < 10) {
              std::printf("  miss: seed %llu vehicle %zu step %zu comp %zu value %.6f box [%.6f, %.6f]\n",
                          static_cast<unsigned long long>(seed), i, k, c, z, (*box[c])[0], (*box[c])[1]);
            }
            ++misses;
          }
        }
        ++checked;
      }
    }
  }
  std::printf("[modes] %d scenes (%d skipped), %ld vehicle-steps in their own mode, %ld misses\n", valid,
              skipped, checked, misses);
  EXPECT_GE(valid, 40);
  EXPECT_EQ(misses, 0);
}

TEST(LaneModes, ASwitchedModeOfABrakingVehicleHoldsTheCornerTrajectoriesAndStaysNarrow) {
  // The vehicle of lone_lane_changer() whose speed box widens as it may brake at the clip from
  // 25 m/s ([max(25 - 6 t, 5), 25]); it may switch to lane 0 at t0 = 0. Trajectories of that
  // mode at the constant speed 25 m/s (inside the box), constant theta at the corners of Pi and
  // a constant omega_y = +-0.5: e = y - y_0 from 4 m, e' = v psi + omega, psi' = -(k / v) e -
  // theta5 psi, stepped exactly by matrix exponentials. The box holds them at every step; at
  // 1 s it is below 3.5 m wide (4.77 m before the rate form's second state was scaled to the
  // speed, docs/highway.md).
  HighwayPredictionOptions options;
  options.horizon = 2.0;
  LongitudinalTrack own;
  for (int k = 0; k <= 30; ++k) {
    const double t = k * options.dt;
    own.v.push_back({std::max(25.0 - 6.0 * t, 5.0), 25.0});
    own.x.push_back({0.0, 25.0 * t});
  }
  for (int k = 0; k < 30; ++k) {
    own.v_tube.push_back({own.v[static_cast<std::size_t>(k + 1)][0], 25.0});
    own.x_tube.push_back({0.0, own.x[static_cast<std::size_t>(k + 1)][1]});
  }
  ObservedVehicle vehicle = testing::on_lane(1, 1, 0.0, 25.0);
  vehicle.lane_changes = true;
  const LateralTrack track = predict_lateral(vehicle, own, 3, 4.0, {0.0}, options);
  const auto mode = std::find_if(track.modes.begin(), track.modes.end(), [](const LateralMode& m) {
    return m.lanes == std::vector<int>{1, 0};
  });
  ASSERT_NE(mode, track.modes.end());
  const double v = 25.0;
  for (const double k : {6.83, 9.83}) {
    for (const double theta5 : {4.93, 5.07}) {
      for (const double omega : {-0.5, 0.5}) {
        Eigen::Matrix3d augmented = Eigen::Matrix3d::Zero();
        augmented << 0.0, v, omega, -k / v, -theta5, 0.0, 0.0, 0.0, 0.0;
        const Eigen::Matrix3d step = (augmented * options.dt).exp();
        Eigen::Vector3d z(4.0, 0.0, 1.0);  // e, psi, 1
        for (std::size_t s = 1; s <= 30; ++s) {
          z = step * z;
          const double y = z(0);  // lane 0 is centred at y = 0
          EXPECT_GE(y, mode->y[s][0] - 1e-9) << k << " " << theta5 << " " << omega << " step " << s;
          EXPECT_LE(y, mode->y[s][1] + 1e-9) << k << " " << theta5 << " " << omega << " step " << s;
        }
      }
    }
  }
  EXPECT_LT(mode->y[15][1] - mode->y[15][0], 3.5);
}

}  // namespace
}  // namespace lpvbox::highway
