// The per-vehicle interval predictor of the highway application (docs/highway.md):
// containment of the LPV truth over many random traffic scenes first, then scenario A's widths.

#include <lpvbox/errors.hpp>
#include <lpvbox/highway/prediction/vehicle_predictor.hpp>

#include "../lpv_truth.hpp"
#include "../snapshot_builders.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace lpvbox::highway {
namespace {

using testing::EgoPath;
using testing::TruthConfig;

EgoPlan plan_of(const EgoPath& ego, long steps, double dt, double lane_width) {
  EgoPlan plan;
  plan.id = 0;
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    plan.states.push_back({ego.x(t), lane_width * ego.lane_at_step(k), ego.v(t), 0.0});
    plan.target_lanes.push_back(ego.lane_at_step(k));
  }
  return plan;
}

struct Scene {
  TrafficSnapshot snapshot;
  EgoPath ego;
  std::vector<std::array<double, 4>> truth0;  // true initial states
  std::vector<int> true_lanes;
  HighwayPredictionOptions options;
  TruthConfig truth;
};

Scene random_scene(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const auto chance = [&](double p) { return std::bernoulli_distribution(p)(rng); };
  Scene s;
  HighwayPredictionOptions& o = s.options;
  const int model = std::uniform_int_distribution<int>(0, 2)(rng);
  o.lane_model = model == 0 ? LaneModel::model : model == 1 ? LaneModel::right : LaneModel::all;
  o.method = chance(0.25) ? Method::naive : Method::novel;
  s.truth.switch_period = chance(0.5) ? uniform(0.1, 0.5) : 0.0;
  s.truth.bang_bang = chance(0.7);
  TrafficSnapshot& snap = s.snapshot;
  snap.lanes = 3;
  snap.lane_width = 4.0;
  snap.t0 = chance(0.5) ? 0.0 : uniform(0.0, 5.0);
  const long steps = 30;
  s.ego = {uniform(40.0, 160.0), uniform(18.0, 28.0), uniform(-2.0, 2.0),
           std::uniform_int_distribution<int>(0, 2)(rng), -1, 0};
  if (chance(0.3)) {
    s.ego.switch_step = std::uniform_int_distribution<int>(0, 29)(rng);
    s.ego.switch_lane = std::clamp(s.ego.lane + (chance(0.5) ? 1 : -1), 0, 2);
  }
  snap.ego = plan_of(s.ego, steps, o.dt, snap.lane_width);
  const int count = std::uniform_int_distribution<int>(1, 6)(rng);
  double x = uniform(0.0, 40.0);
  for (int i = 0; i < count; ++i) {
    ObservedVehicle v;
    v.id = i + 1;
    v.target_lane = std::uniform_int_distribution<int>(0, 2)(rng);
    v.state = {x, 4.0 * v.target_lane + uniform(-0.5, 0.5), uniform(18.0, 28.0), uniform(-0.03, 0.03)};
    v.desired_speed = uniform(20.0, 28.0);
    v.lane_changes = chance(0.3);
    if (chance(0.3)) v.observation_error = {0.5, 0.2, 0.3, 0.01};
    if (std::abs(v.state.x - s.ego.x0) < 8.0) v.state.x = s.ego.x0 - 8.0;  // not overlapping the ego
    const VehicleState& e = v.observation_error;
    s.truth0.push_back({v.state.x + uniform(-e.x, e.x), v.state.y + uniform(-e.y, e.y),
                        v.state.v + uniform(-e.v, e.v), v.state.heading + uniform(-e.heading, e.heading)});
    const std::vector<int> lanes = followed_lanes(v.target_lane, o.lane_model, snap.lanes);
    s.true_lanes.push_back(lanes[std::uniform_int_distribution<std::size_t>(0, lanes.size() - 1)(rng)]);
    snap.vehicles.push_back(v);
    x += uniform(15.0, 60.0);
  }
  return s;
}

struct Violation {
  double worst = 0.0;  // largest distance outside a box
  long count = 0;
};

void check_containment(const TrafficPrediction& p, const testing::TruthRun& truth, Violation& v) {
  for (std::size_t i = 0; i < truth.states.size(); ++i) {
    for (std::size_t k = 0; k < truth.states[i].size(); ++k) {
      const StateBox& b = p.boxes[i][k];
      const std::array<const Bounds*, 4> box{&b.x, &b.y, &b.v, &b.heading};
      for (std::size_t c = 0; c < 4; ++c) {
        const double z = truth.states[i][k][c];
        const double tol = 1e-7 * (1.0 + std::abs(z));  // RK4's own error on the truth
        const double out = std::max((*box[c])[0] - z, z - (*box[c])[1]);
        if (out > tol) {
          if (v.count < 12) std::printf("  miss: vehicle %zu step %zu comp %zu value %.6f box [%.6f, %.6f]\n", i, k, c, z, (*box[c])[0], (*box[c])[1]);
          ++v.count;
          v.worst = std::max(v.worst, out);
        }
      }
    }
  }
}

TEST(HighwayVehiclePredictor, ContainsTheLpvTruthOverManyRandomScenes) {
  int valid = 0, skipped = 0;
  Violation violation;
  long checked = 0;
  for (std::uint64_t seed = 1; valid < 150 && seed < 400; ++seed) {
    Scene s = random_scene(seed);
    const TrafficPrediction p = predict_traffic(s.snapshot, s.options);
    ASSERT_EQ(p.boxes.size(), s.snapshot.vehicles.size());
    std::mt19937_64 rng(seed * 7919);
    const testing::TruthRun truth =
        testing::simulate_truth(s.snapshot, s.truth0, s.true_lanes, &s.ego, s.options, 30, s.truth, rng);
    if (truth.order_changed || truth.min_speed < 2.0) {  // outside the model's assumptions
      ++skipped;
      continue;
    }
    ++valid;
    for (const auto& b : p.boxes) {
      ASSERT_EQ(b.size(), 31u);
      checked += 31;
    }
    const long before = violation.count;
    check_containment(p, truth, violation);
    EXPECT_EQ(violation.count, before) << "seed " << seed;
  }
  std::printf("[containment] %d scenes (%d skipped: order changed or speed < 2 m/s), %ld vehicle-steps, "
              "%ld violations, worst %.3g\n", valid, skipped, checked, violation.count, violation.worst);
  EXPECT_GE(valid, 100);
  EXPECT_EQ(violation.count, 0);
}

TEST(HighwayVehiclePredictor, SubdivisionContainsTheTruthWithConstantTheta) {
  Violation violation;
  int valid = 0;
  for (std::uint64_t seed = 1000; valid < 25 && seed < 1100; ++seed) {
    Scene s = random_scene(seed);
    s.options.method = Method::subdivision;
    s.options.theta_constant = true;
    s.truth.switch_period = 0.0;
    const TrafficPrediction p = predict_traffic(s.snapshot, s.options);
    std::mt19937_64 rng(seed);
    const auto truth = testing::simulate_truth(s.snapshot, s.truth0, s.true_lanes, &s.ego, s.options, 30, s.truth, rng);
    if (truth.order_changed || truth.min_speed < 2.0) continue;
    ++valid;
    check_containment(p, truth, violation);
  }
  EXPECT_GE(valid, 20);
  EXPECT_EQ(violation.count, 0) << "worst " << violation.worst;
}

// Scenario A of spec/highway.md: the target in lane 2 at x = 100 m, v = v0 = 23 m/s; the ego in
// lane 1 at x = 75 m, 25 m/s, IDLE (constant speed).
TrafficSnapshot scenario_a() {
  TrafficSnapshot snap;
  snap.lanes = 3;
  snap.vehicles.push_back(testing::on_lane(1, 2, 100.0, 23.0));
  EgoPath ego{75.0, 25.0, 0.0, 1, -1, 0};
  snap.ego = plan_of(ego, 30, 1.0 / 15.0, 4.0);
  return snap;
}

double width(const Bounds& b) { return b[1] - b[0]; }

// Independent truth: with v, theta and omega constant, y - y_L solves
// e'' + theta5 e' + k e = theta5 omega, e(0) = 0, e'(0) = omega (k = theta4 theta5, underdamped
// on all of Pi), so e(t) = e_ss + exp(-s t)(C1 cos(w t) + C2 sin(w t)) with e_ss = theta5 omega / k,
// s = theta5 / 2, w = sqrt(k - s^2), C1 = -e_ss, C2 = (omega - s e_ss) / w. The largest |e(t)|
// over the corners of Pi is a lower bound of the true half-width.
double truth_half_width(double t, const ThetaBox& box, double omega) {
  double best = 0.0;
  for (const double theta5 : box.theta5) {
    for (const double k : box.theta4_theta5) {
      const double ess = theta5 * omega / k, s = theta5 / 2.0, w = std::sqrt(k - s * s);
      const double e = ess + std::exp(-s * t) * (-ess * std::cos(w * t) + (omega - s * ess) / w * std::sin(w * t));
      best = std::max(best, std::abs(e));
    }
  }
  return best;
}

TEST(HighwayVehiclePredictor, ScenarioALateralWidths) {
  const TrafficSnapshot snap = scenario_a();
  HighwayPredictionOptions novel_options, naive_options;
  naive_options.method = Method::naive;
  const TrafficPrediction novel = predict_traffic(snap, novel_options);
  const TrafficPrediction naive = predict_traffic(snap, naive_options);
  const auto& nb = novel.boxes[0];
  const auto& vb = naive.boxes[0];
  ASSERT_EQ(nb.size(), 31u);
  const double truth1 = 2.0 * truth_half_width(1.0, novel_options.theta, 0.5);
  const double truth2 = 2.0 * truth_half_width(2.0, novel_options.theta, 0.5);
  std::printf("[scenario A] y width at 1 s: novel %.3f m, naive %.3f m, truth >= %.3f m; "
              "at 2 s: novel %.3f m, naive %.3f m, truth >= %.3f m\n",
              width(nb[15].y), width(vb[15].y), truth1, width(nb[30].y), width(vb[30].y), truth2);
  std::printf("[scenario A] x width at 2 s: novel %.3f m, naive %.3f m; v width %.3g / %.3g\n",
              width(nb[30].x), width(vb[30].x), width(nb[30].v), width(vb[30].v));
  // Sound: at least as wide as the true spread (independent closed form).
  EXPECT_GE(width(nb[15].y), truth1);
  EXPECT_GE(width(nb[30].y), truth2);
  // The naive box is wider than a lane within about 1 s.
  int first_wide = -1;
  for (int k = 0; k <= 30 && first_wide < 0; ++k) {
    if (width(vb[static_cast<std::size_t>(k)].y) > 4.0) first_wide = k;
  }
  ASSERT_GE(first_wide, 0);
  EXPECT_LE(first_wide * (1.0 / 15.0), 1.2);
  // The novel one stays bounded over the whole horizon, below 1 m as the spec's Fig. 3b (the
  // Lyapunov bound: below 2 x 0.46 m at any time, from a grid search over P done outside this
  // code; docs/highway.md), with a growth that slows down, and is >= 5x narrower at 1 s.
  for (const StateBox& b : nb) EXPECT_LT(width(b.y), 1.0);
  EXPECT_LT(width(nb[30].y) - width(nb[23].y), width(nb[15].y) - width(nb[8].y));
  EXPECT_LE(5.0 * width(nb[15].y), width(vb[15].y));
  // Free driving at v = v0 with no front vehicle: the speed is exact, x spreads by omega_x only.
  EXPECT_LT(width(nb[30].v), 1e-9);
  EXPECT_NEAR(width(nb[30].x), 2.0 * 2.0 * novel_options.omega_x, 1e-6);
}

TEST(HighwayVehiclePredictor, LaneModelsHullTheCandidateLanes) {
  TrafficSnapshot snap = scenario_a();
  snap.vehicles[0].target_lane = 1;
  snap.vehicles[0].state.y = 4.0;
  HighwayPredictionOptions o;
  const auto y_at_end = [&](LaneModel m) {
    o.lane_model = m;
    return predict_traffic(snap, o).boxes[0].back().y;
  };
  const Bounds model = y_at_end(LaneModel::model), right = y_at_end(LaneModel::right), all = y_at_end(LaneModel::all);
  EXPECT_GT(model[0], 3.0);
  EXPECT_LT(model[1], 5.0);
  EXPECT_NEAR(right[0], model[0], 1e-9);  // the right lane adds its side only
  EXPECT_GT(right[1], 7.0);               // converging to lane 2 (y = 8) within 2 s
  EXPECT_LT(all[0], 1.0);
  EXPECT_GT(all[1], 7.0);
}

TEST(HighwayVehiclePredictor, FrontVehicleIntervalFeedsTheFollower) {
  // Scenario B's cut-in: the ego 10 m ahead in the target's lane at 20 m/s. The distance term is
  // active: the target's speed box must reach well below its free value.
  TrafficSnapshot snap = scenario_a();
  EgoPath ego{110.0, 20.0, 0.0, 2, -1, 0};
  snap.ego = plan_of(ego, 30, 1.0 / 15.0, 4.0);
  const TrafficPrediction p = predict_traffic(snap, {});
  const StateBox& end = p.boxes[0].back();
  EXPECT_LT(end.v[0], 20.0);
  EXPECT_LE(end.v[1], 23.0 + 1e-9);
  EXPECT_TRUE(std::isfinite(end.x[0]) && std::isfinite(end.x[1]));
}

// The a-priori bounds of the saturated truth (|v'| <= a_max, x' = v + omega_x), by hand, at t:
// v in [v(0) - e_v - a t, v(0) + e_v + a t], x in [x(0) - e_x + (v(0) - e_v - omega_x) t - a t^2/2,
// x(0) + e_x + (v(0) + e_v + omega_x) t + a t^2/2].
struct HandBounds {
  Bounds x, v;
};
HandBounds saturated_bounds(const ObservedVehicle& v, double t, const HighwayPredictionOptions& o) {
  const double a = o.max_acceleration, ex = v.observation_error.x, ev = v.observation_error.v;
  const double vl = v.state.v - ev, vh = v.state.v + ev;
  return {{v.state.x - ex + (vl - o.omega_x) * t - 0.5 * a * t * t, v.state.x + ex + (vh + o.omega_x) * t + 0.5 * a * t * t},
          {vl - a * t, vh + a * t}};
}

// One follower 20 m behind the ego (its leader, exact at 20 m/s), at 25 m/s: the gap is far
// below d0 + v T = 72.5 m, so the distance term asks for 50-150 m/s^2 of braking, clipped to
// 6 m/s^2 by the true controller.
TrafficSnapshot close_follower(const EgoPath& ego) {
  TrafficSnapshot snap;
  snap.lanes = 3;
  ObservedVehicle follower = testing::on_lane(1, 1, 80.0, 25.0);
  follower.observation_error = {0.5, 0.1, 0.3, 0.01};
  snap.vehicles.push_back(follower);
  snap.ego = plan_of(ego, 30, 1.0 / 15.0, 4.0);
  return snap;
}

TEST(HighwayVehiclePredictor, SaturationKeepsACloseFollowerWithinTheAPrioriBoundsAndContainsTheTruth) {
  const EgoPath ego{100.0, 20.0, 0.0, 1, -1, 0};
  const TrafficSnapshot snap = close_follower(ego);
  const HighwayPredictionOptions o;  // max_acceleration = 6
  HighwayPredictionOptions unsaturated = o;
  unsaturated.max_acceleration = INFINITY;
  const TrafficPrediction p = predict_traffic(snap, o);
  const TrafficPrediction wide = predict_traffic(snap, unsaturated);
  for (std::size_t k = 0; k <= 30; ++k) {
    const double t = static_cast<double>(k) * o.dt;
    const HandBounds hand = saturated_bounds(snap.vehicles[0], t, o);
    const StateBox& b = p.boxes[0][k];
    EXPECT_GE(b.x[0], hand.x[0] - 1e-9) << "k " << k;
    EXPECT_LE(b.x[1], hand.x[1] + 1e-9) << "k " << k;
    EXPECT_GE(b.v[0], hand.v[0] - 1e-9) << "k " << k;
    EXPECT_LE(b.v[1], snap.vehicles[0].state.v + snap.vehicles[0].observation_error.v + 1e-9) << "k " << k;
  }
  // Without the clip the same model admits decelerations of more than 50 m/s^2.
  EXPECT_LT(wide.boxes[0][15].v[0], snap.vehicles[0].state.v - 25.0);
  std::printf("[saturation] close follower v at 1 s: [%.3f, %.3f] (hand lower %.3f); without the clip [%.3f, %.3f]\n",
              p.boxes[0][15].v[0], p.boxes[0][15].v[1], saturated_bounds(snap.vehicles[0], 1.0, o).v[0],
              wide.boxes[0][15].v[0], wide.boxes[0][15].v[1]);
  // The saturated LPV truth stays inside, over many parameter and disturbance draws.
  Violation violation;
  double lowest_true_speed = INFINITY;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    std::mt19937_64 rng(seed);
    const auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    const ObservedVehicle& f = snap.vehicles[0];
    const VehicleState& e = f.observation_error;
    const std::vector<std::array<double, 4>> initial{{f.state.x + u(-e.x, e.x), f.state.y + u(-e.y, e.y),
                                                      f.state.v + u(-e.v, e.v), u(-e.heading, e.heading)}};
    TruthConfig cfg;
    cfg.switch_period = seed % 2 == 0 ? 0.2 : 0.0;
    cfg.bang_bang = seed % 3 != 0;
    const testing::TruthRun truth = testing::simulate_truth(snap, initial, {1}, &ego, o, 30, cfg, rng);
    ASSERT_FALSE(truth.order_changed) << "seed " << seed;
    for (const auto& z : truth.states[0]) lowest_true_speed = std::min(lowest_true_speed, z[2]);
    check_containment(p, truth, violation);
  }
  EXPECT_EQ(violation.count, 0);
  // The truth does brake hard (the clip acts): the test is not free driving.
  EXPECT_LT(lowest_true_speed, 20.0);
}

// A dense platoon as in scenario D (gaps of 12-25 m, far below d0 + v T, lane changes on): the
// follower-to-leader chains made boxes of 10^6 m at 1 s without the saturation; with it every
// vehicle stays within the hand a-priori bounds.
TEST(HighwayVehiclePredictor, DenseTrafficBoxesStayWithinTheSaturationBounds) {
  std::mt19937_64 rng(4);
  const auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  TrafficSnapshot snap;
  snap.lanes = 3;
  double x = 0.0;
  for (int i = 0; i < 10; ++i) {
    ObservedVehicle v;
    v.id = i + 1;
    v.target_lane = i % 3;
    v.state = {x, 4.0 * v.target_lane, u(20.0, 28.0), 0.0};
    v.desired_speed = u(20.0, 28.0);
    v.lane_changes = true;
    snap.vehicles.push_back(v);
    x += u(4.0, 8.0);  // about 12-25 m between vehicles of one lane
  }
  const EgoPath ego{x + 10.0, 20.0, 0.0, 1, -1, 0};
  snap.ego = plan_of(ego, 30, 1.0 / 15.0, 4.0);
  const HighwayPredictionOptions o;
  const TrafficPrediction p = predict_traffic(snap, o);
  double widest_x = 0.0;
  for (std::size_t i = 0; i < snap.vehicles.size(); ++i) {
    const HandBounds hand = saturated_bounds(snap.vehicles[i], 2.0, o);
    const StateBox& b = p.boxes[i][30];
    EXPECT_GE(b.x[0], hand.x[0] - 1e-9) << "vehicle " << i;
    EXPECT_LE(b.x[1], hand.x[1] + 1e-9) << "vehicle " << i;
    EXPECT_GE(b.v[0], hand.v[0] - 1e-9) << "vehicle " << i;
    EXPECT_LE(b.v[1], hand.v[1] + 1e-9) << "vehicle " << i;
    widest_x = std::max(widest_x, width(b.x));
  }
  // 2 omega_x t + a_max t^2 = 28 m at 2 s.
  EXPECT_LE(widest_x, 28.0 + 1e-6);
  std::printf("[saturation] dense traffic: widest x box at 2 s %.3f m\n", widest_x);
}

// The ego, 10 m behind a slower vehicle in the next lane, overtakes it and cuts into its lane at
// step 20 (about 2.4 m ahead): the vehicle brakes for it. The ego is behind at t0, so it is a
// candidate front only by the fixed point of predict_traffic (docs/highway.md).
TEST(HighwayVehiclePredictor, AnEgoThatOvertakesAndCutsInIsContained) {
  const EgoPath ego{100.0, 28.0, 2.0, 1, 20, 2};
  TrafficSnapshot snap;
  snap.lanes = 3;
  ObservedVehicle slow;
  slow.id = 1;
  slow.target_lane = 2;
  slow.state = {110.0, 8.0, 20.0, 0.0};
  slow.desired_speed = 20.0;
  slow.observation_error = {0.3, 0.1, 0.2, 0.01};
  snap.vehicles.push_back(slow);
  snap.ego = plan_of(ego, 30, 1.0 / 15.0, 4.0);
  for (const Method method : {Method::novel, Method::naive}) {
    HighwayPredictionOptions o;
    o.method = method;
    const TrafficPrediction p = predict_traffic(snap, o);
    Violation violation;
    int braked = 0;
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
      std::mt19937_64 rng(seed * 31);
      const auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
      const VehicleState& e = slow.observation_error;
      const std::vector<std::array<double, 4>> initial{{slow.state.x + u(-e.x, e.x), slow.state.y + u(-e.y, e.y),
                                                        slow.state.v + u(-e.v, e.v), u(-e.heading, e.heading)}};
      TruthConfig cfg;
      cfg.switch_period = seed % 2 == 0 ? 0.25 : 0.0;
      const testing::TruthRun truth = testing::simulate_truth(snap, initial, {2}, &ego, o, 30, cfg, rng);
      if (truth.states[0].back()[2] < slow.state.v - e.v - 1.0) ++braked;
      check_containment(p, truth, violation);
    }
    EXPECT_EQ(violation.count, 0) << (method == Method::novel ? "novel" : "naive");
    // The cut-in does act on the truth (the ego becomes its front vehicle).
    EXPECT_GE(braked, 30);
  }
}

TEST(HighwayVehiclePredictor, LaneHelpers) {
  EXPECT_EQ(followed_lanes(0, LaneModel::all, 3), (std::vector<int>{0, 1}));
  EXPECT_EQ(followed_lanes(2, LaneModel::right, 3), (std::vector<int>{2}));
  EXPECT_EQ(followed_lanes(1, LaneModel::right, 3), (std::vector<int>{1, 2}));
  EXPECT_THROW(static_cast<void>(followed_lanes(3, LaneModel::model, 3)), InputError);
  // t0 = 0.5 s, dt = 0.1 s, horizon 20 steps: decisions at 1 s and 2 s, i.e. steps 5 and 15.
  EXPECT_EQ(decision_steps(0.5, 20.0, 0.1, 1.0), (std::vector<double>{5.0, 15.0}));
  EXPECT_EQ(decision_steps(0.0, 20.0, 0.1, 1.0), (std::vector<double>{0.0, 10.0}));
  ObservedVehicle v;
  v.target_lane = 0;
  v.lane_changes = true;
  EXPECT_EQ(reachable_lanes(v, LaneModel::model, 3, 2), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(lane_of(5.9, 4.0, 3), 1);
}

// predict_traffic shares changes of coordinates and integrators (with their enclosures of Phi)
// across its models through a PredictionCache: memoisation only, so every model's bounds must be
// those of a fresh predict(), whatever ran before on the cache (same and other centres, the same
// predictor storage reused, euler and guaranteed).
TEST(HighwayVehiclePredictor, SharedPredictionCacheGivesTheBoundsOfFreshPredictions) {
  HighwayPredictionOptions o;
  std::vector<LpvSystem> systems;
  for (const Bounds speed : {Bounds{23.0, 23.0}, Bounds{18.0, 24.0}, Bounds{23.0, 23.0}, Bounds{5.0, 30.0}}) {
    systems.push_back(lateral_system(speed, Box(Eigen::Vector2d(-0.2, -0.01), Eigen::Vector2d(0.3, 0.02)), o));
  }
  const TrafficSnapshot snap = scenario_a();
  LongitudinalTrack lead;  // a front vehicle 20 m ahead at 20 m/s: the distance term may act
  for (int k = 0; k <= 30; ++k) {
    const double x = 120.0 + 20.0 * k / 15.0;
    lead.x.push_back({x - 0.5, x + 0.5});
    lead.v.push_back({19.0, 21.0});
    if (k > 0) {
      lead.x_tube.push_back({lead.x[static_cast<std::size_t>(k) - 1][0], x + 0.5});
      lead.v_tube.push_back({19.0, 21.0});
    }
  }
  systems.push_back(longitudinal_system(snap.vehicles[0], {&lead}, 30, o).system);
  systems.push_back(longitudinal_system(snap.vehicles[0], {}, 30, o).system);
  PredictionCache cache;
  for (const IntegratorKind integrator : {IntegratorKind::guaranteed, IntegratorKind::euler}) {
    PredictionOptions po;
    po.integrator = integrator;
    po.dt = o.dt;
    po.horizon = 2.0;
    for (int round = 0; round < 2; ++round) {
      for (std::size_t i = 0; i < systems.size(); ++i) {
        const Prediction fresh = predict(systems[i], po);
        const Prediction shared = predict(systems[i], po, cache);
        ASSERT_EQ(fresh.lower.rows(), shared.lower.rows());
        // Exact equality, every bound.
        EXPECT_TRUE((fresh.lower.array() == shared.lower.array()).all()) << i;
        EXPECT_TRUE((fresh.upper.array() == shared.upper.array()).all()) << i;
        ASSERT_EQ(fresh.tube_lower.has_value(), shared.tube_lower.has_value());
        if (fresh.tube_lower) {
          EXPECT_TRUE((fresh.tube_lower->array() == shared.tube_lower->array()).all()) << i;
          EXPECT_TRUE((fresh.tube_upper->array() == shared.tube_upper->array()).all()) << i;
        }
        ASSERT_TRUE(fresh.transform && shared.transform);
        EXPECT_TRUE(fresh.transform->S == shared.transform->S) << i;
      }
    }
  }
  // The transform is computed once per centre: the same object for the same A0.
  const Eigen::MatrixXd A0 = systems[0].dynamics().A0();
  EXPECT_EQ(cache.metzler_transform(A0).get(), cache.metzler_transform(A0).get());
}

TEST(HighwayVehiclePredictor, RejectsBadOptions) {
  HighwayPredictionOptions o;
  o.method = Method::subdivision;
  EXPECT_THROW(validate(o), InputError);  // needs theta_constant
  o = {};
  o.dt = 0.0;
  EXPECT_THROW(validate(o), InputError);
  o = {};
  o.theta.theta5 = {5.0, 4.0};
  EXPECT_THROW(validate(o), InputError);
  TrafficSnapshot snap = scenario_a();
  snap.ego.states.resize(10);
  EXPECT_THROW(static_cast<void>(predict_traffic(snap, {})), InputError);
}

}  // namespace
}  // namespace lpvbox::highway
