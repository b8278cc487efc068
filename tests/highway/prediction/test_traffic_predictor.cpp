// TrafficPredictor (the planner's reuse of predict_traffic for many ego plans from one state):
// bit-for-bit equal to predict_traffic for every plan, plans that cut in front of vehicles
// behind included, and its input errors.

#include <lpvbox/errors.hpp>
#include <lpvbox/highway/prediction/traffic_predictor.hpp>
#include <lpvbox/highway/prediction/vehicle_predictor.hpp>

#include "../snapshot_builders.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <thread>

namespace lpvbox::highway {
namespace {

/// The ego from (x0, lane `lane`, v0): constant acceleration a, and from step `switch_step` on
/// (if >= 0) targeting lane `switch_lane`, in it from the next step (the state at t0 is fixed).
EgoPlan make_plan(double x0, double v0, int lane, double a, int switch_step, int switch_lane, long steps, double dt) {
  EgoPlan plan;
  plan.id = 0;
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const bool switched = switch_step >= 0 && k >= switch_step;
    const int position_lane = switch_step >= 0 && k > switch_step ? switch_lane : lane;
    plan.states.push_back({x0 + v0 * t + 0.5 * a * t * t, 4.0 * position_lane, v0 + a * t, 0.0});
    plan.target_lanes.push_back(switched ? switch_lane : lane);
  }
  return plan;
}

/// Every candidate plan of a planner's decision: three accelerations, keep the lane or move to a
/// neighbour at a few steps.
std::vector<EgoPlan> plans_from(double x0, double v0, int lane, int lanes, long steps, double dt) {
  std::vector<EgoPlan> plans;
  for (const double a : {-3.0, 0.0, 2.0}) {
    plans.push_back(make_plan(x0, v0, lane, a, -1, lane, steps, dt));
    for (const int to : {lane - 1, lane + 1}) {
      if (to < 0 || to >= lanes) continue;
      for (const int at : {0, 7, 20}) plans.push_back(make_plan(x0, v0, lane, a, at, to, steps, dt));
    }
  }
  return plans;
}

/// Random traffic around the ego: vehicles ahead of it and behind it, in every lane.
TrafficSnapshot traffic_around(std::uint64_t seed, double ego_x, double ego_v, int ego_lane) {
  std::mt19937_64 rng(seed);
  const auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  TrafficSnapshot snap;
  snap.lanes = 3;
  snap.t0 = std::bernoulli_distribution(0.5)(rng) ? 0.0 : uniform(0.0, 3.0);
  double x = ego_x - 90.0;
  for (int i = 0; i < 10; ++i) {
    ObservedVehicle v;
    v.id = i + 1;
    v.target_lane = std::uniform_int_distribution<int>(0, 2)(rng);
    v.state = {x, 4.0 * v.target_lane + uniform(-0.3, 0.3), uniform(19.0, 27.0), uniform(-0.02, 0.02)};
    if (std::abs(v.state.x - ego_x) < 6.0) v.state.x = ego_x - 6.0;
    v.desired_speed = uniform(20.0, 28.0);
    v.lane_changes = std::bernoulli_distribution(0.3)(rng);
    if (std::bernoulli_distribution(0.2)(rng)) v.observation_error = {0.5, 0.2, 0.3, 0.01};
    snap.vehicles.push_back(v);
    x += uniform(12.0, 25.0);
  }
  snap.ego = make_plan(ego_x, ego_v, ego_lane, 0.0, -1, ego_lane, 0, 1.0 / 15.0);  // the state at t0 only
  return snap;
}

bool same_boxes(const std::vector<StateBox>& a, const std::vector<StateBox>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const StateBox& p, const StateBox& q) {
    return p.x == q.x && p.y == q.y && p.v == q.v && p.heading == q.heading;
  });
}

void expect_identical(const TrafficPrediction& got, const TrafficPrediction& want, const std::string& what) {
  ASSERT_EQ(got.ids, want.ids) << what;
  ASSERT_EQ(got.boxes.size(), want.boxes.size()) << what;
  EXPECT_EQ(got.t0, want.t0) << what;
  EXPECT_EQ(got.dt, want.dt) << what;
  for (std::size_t i = 0; i < want.boxes.size(); ++i) {
    ASSERT_EQ(got.boxes[i].size(), want.boxes[i].size()) << what;
    for (std::size_t k = 0; k < want.boxes[i].size(); ++k) {
      const StateBox& g = got.boxes[i][k];
      const StateBox& w = want.boxes[i][k];
      // Exact equality of every bound (the contract is bit for bit).
      ASSERT_TRUE(g.x == w.x && g.y == w.y && g.v == w.v && g.heading == w.heading)
          << what << ": vehicle " << i << " step " << k << " x [" << g.x[0] << ", " << g.x[1] << "] vs ["
          << w.x[0] << ", " << w.x[1] << "], v [" << g.v[0] << ", " << g.v[1] << "] vs [" << w.v[0] << ", "
          << w.v[1] << "]";
    }
    // The modes too: the same hypotheses, bit for bit.
    const std::vector<PredictedMode>& gm = modes_of(got, i);
    const std::vector<PredictedMode>& wm = modes_of(want, i);
    ASSERT_EQ(gm.size(), wm.size()) << what << ": vehicle " << i;
    for (std::size_t m = 0; m < wm.size(); ++m) {
      ASSERT_EQ(gm[m].lanes, wm[m].lanes) << what;
      ASSERT_TRUE(same_boxes(gm[m].boxes, wm[m].boxes))
          << what << ": vehicle " << i << " mode " << m;
    }
  }
}

/// predict_independent(plan) against predict(plan) (`want`): the vehicles it gives are
/// predict()'s bit for bit; returns how many it leaves out (those depending on the plan).
int expect_independent_part(const TrafficPrediction& part, const TrafficPrediction& want,
                            const std::string& what) {
  int left_out = 0;
  for (std::size_t i = 0; i < want.boxes.size(); ++i) {
    if (part.boxes[i].empty()) {
      EXPECT_TRUE(modes_of(part, i).empty()) << what;
      ++left_out;
      continue;
    }
    EXPECT_TRUE(same_boxes(part.boxes[i], want.boxes[i])) << what << ": vehicle " << i;
    EXPECT_EQ(modes_of(part, i).size(), modes_of(want, i).size()) << what;
  }
  return left_out;
}

/// predict(plan, reach) against predict(plan) (`want`): every vehicle is predict()'s, or, when
/// its x is farther than reach from the plan's at every step, the same x and v with any y.
int expect_reach(const TrafficPrediction& got, const TrafficPrediction& want, const EgoPlan& plan,
                 double reach, const std::string& what) {
  int far = 0;
  for (std::size_t i = 0; i < want.boxes.size(); ++i) {
    if (same_boxes(got.boxes[i], want.boxes[i])) continue;
    ++far;
    for (std::size_t k = 0; k < want.boxes[i].size(); ++k) {
      const StateBox& g = got.boxes[i][k];
      EXPECT_TRUE(g.x == want.boxes[i][k].x && g.v == want.boxes[i][k].v) << what;
      EXPECT_TRUE(g.y[0] == -INFINITY && g.y[1] == INFINITY) << what;
      EXPECT_TRUE(plan.states[k].x + reach < g.x[0] || g.x[1] + reach < plan.states[k].x)
          << what << ": vehicle " << i << " step " << k << " is within reach";
    }
  }
  return far;
}

/// predict_deferred(plan, reach) against predict(plan, reach) (`want`): a pending vehicle has
/// want's x and v with any y and heading and no modes, or no rows when want has it out of
/// `reach` of the plan, complete() gives it want's boxes, and complete_all() is want bit for
/// bit; returns how many were pending (and counts in `far` those without rows).
int expect_deferred(DeferredPrediction deferred, const TrafficPrediction& want, const EgoPlan& plan,
                    double reach, const std::string& what, int& far) {
  int pending = 0;
  const TrafficPrediction& got = deferred.prediction();
  for (std::size_t i = 0; i < want.boxes.size(); ++i) {
    if (!deferred.pending(i)) {
      EXPECT_TRUE(same_boxes(got.boxes[i], want.boxes[i])) << what << ": vehicle " << i;
      continue;
    }
    ++pending;
    EXPECT_TRUE(modes_of(got, i).empty()) << what;
    if (got.boxes[i].empty()) {
      ++far;
      for (std::size_t k = 0; k < want.boxes[i].size(); ++k) {
        const StateBox& w = want.boxes[i][k];
        EXPECT_TRUE(w.y[0] == -INFINITY && w.y[1] == INFINITY) << what;
        EXPECT_TRUE(plan.states[k].x + reach < w.x[0] || w.x[1] + reach < plan.states[k].x)
            << what << ": vehicle " << i << " step " << k << " is within reach";
      }
    } else {
      EXPECT_EQ(got.boxes[i].size(), want.boxes[i].size()) << what;
      for (std::size_t k = 0; k < got.boxes[i].size() && k < want.boxes[i].size(); ++k) {
        const StateBox& g = got.boxes[i][k];
        EXPECT_TRUE(g.x == want.boxes[i][k].x && g.v == want.boxes[i][k].v) << what;
        EXPECT_TRUE(g.y[0] == -INFINITY && g.y[1] == INFINITY) << what;
        EXPECT_TRUE(g.heading[0] <= -std::numbers::pi && g.heading[1] >= std::numbers::pi) << what;
      }
    }
    if (pending % 2 == 1) {  // every other one now, the rest by complete_all
      deferred.complete(i);
      EXPECT_FALSE(deferred.pending(i)) << what;
      EXPECT_TRUE(same_boxes(deferred.prediction().boxes[i], want.boxes[i]))
          << what << ": vehicle " << i;
      deferred.complete(i);  // a second time: nothing to do
    }
  }
  expect_identical(std::move(deferred).complete_all(), want, what + " (deferred)");
  return pending;
}

TEST(TrafficPredictor, EqualsPredictTrafficForEveryPlanBitForBit) {
  // Without the saturation (max_acceleration infinite) the follower's boxes depend on the plan
  // at every gap; with it (the default), braking in these gaps saturates and most boxes are the
  // a-priori bounds |v'| <= a_max, which do not depend on the plan: both are checked, the count
  // of plan-dependent predictions on the first.
  int dependent_plans = 0;  // plans for which some vehicle behind the ego changed (no saturation)
  int left_out = 0, far = 0;  // vehicles predict_independent leaves out; out of a 20 m reach
  int pending = 0, far_pending = 0;  // vehicles predict_deferred leaves to complete(), without rows
  for (std::uint64_t run = 1; run <= 24; ++run) {
    const std::uint64_t seed = (run + 1) / 2;
    HighwayPredictionOptions o;
    if (run % 2 == 1) o.max_acceleration = INFINITY;
    o.horizon = seed % 3 == 0 ? 3.0 : 2.0;
    o.lane_model = seed % 3 == 0 ? LaneModel::model : seed % 3 == 1 ? LaneModel::right : LaneModel::all;
    if (seed % 4 == 0) o.method = Method::naive;
    if (seed % 5 == 0) {
      o.method = Method::subdivision;
      o.theta_constant = true;
    }
    const int ego_lane = static_cast<int>(seed % 3);
    const double ego_x = 100.0, ego_v = 24.0;
    const TrafficSnapshot snap = traffic_around(seed, ego_x, ego_v, ego_lane);
    const long steps = step_count(o.horizon, o.dt);
    const TrafficPredictor predictor(snap, o);
    TrafficPrediction first;
    bool have_first = false;
    for (const EgoPlan& plan : plans_from(ego_x, ego_v, ego_lane, snap.lanes, steps, o.dt)) {
      TrafficSnapshot with_plan = snap;
      with_plan.ego = plan;
      const TrafficPrediction want = predict_traffic(with_plan, o);
      const TrafficPrediction got = predictor.predict(plan);
      const std::string what =
          "seed " + std::to_string(seed) + (run % 2 == 1 ? " no saturation" : "");
      expect_identical(got, want, what);
      left_out += expect_independent_part(predictor.predict_independent(plan), want, what);
      far += expect_reach(predictor.predict(plan, 20.0), want, plan, 20.0, what);
      pending += expect_deferred(predictor.predict_deferred(plan), want, plan, INFINITY, what,
                                 far_pending);
      pending += expect_deferred(predictor.predict_deferred(plan, 20.0),
                                 predictor.predict(plan, 20.0), plan, 20.0, what, far_pending);
      if (run % 2 == 0) continue;
      if (!have_first) {
        first = want;
        have_first = true;
      } else {
        for (std::size_t i = 0; i < want.boxes.size(); ++i) {
          if (!same_boxes(first.boxes[i], want.boxes[i])) {
            ++dependent_plans;
            break;
          }
        }
      }
    }
  }
  // The plans do reach the vehicles behind (cut-ins, braking in front of them): without that the
  // equality above would not test the re-prediction.
  EXPECT_GE(dependent_plans, 50);
  EXPECT_GT(left_out, 0);  // both paths of predict_independent and of the reach are exercised
  EXPECT_GT(far, 0);
  EXPECT_GT(pending, 0);
  EXPECT_GT(far_pending, 0);
}

TEST(TrafficPredictor, VehiclesAheadOfTheEgoKeepTheirBoxesAndFollowersReact) {
  // The ego in lane 1 between a vehicle ahead (lane 1) and one behind (lane 2). Braking while
  // cutting into lane 2 right in front of the follower slows the follower's speed box; the
  // vehicle ahead cannot see the ego.
  TrafficSnapshot snap;
  snap.lanes = 3;
  snap.vehicles = {testing::on_lane(1, 1, 140.0, 24.0), testing::on_lane(2, 2, 90.0, 24.0)};
  snap.ego = make_plan(100.0, 24.0, 1, 0.0, -1, 1, 0, 1.0 / 15.0);
  const HighwayPredictionOptions o;
  const TrafficPredictor predictor(snap, o);
  const TrafficPrediction stay = predictor.predict(make_plan(100.0, 24.0, 1, 0.0, -1, 1, 30, o.dt));
  const TrafficPrediction cut = predictor.predict(make_plan(100.0, 24.0, 1, -3.0, 0, 2, 30, o.dt));
  EXPECT_TRUE(same_boxes(stay.boxes[0], cut.boxes[0]));
  // Staying in lane 1, the ego is not the follower's candidate front: free driving at v0.
  EXPECT_NEAR(stay.boxes[1].back().v[0], 24.0, 1e-9);
  EXPECT_NEAR(stay.boxes[1].back().v[1], 24.0, 1e-9);
  // Cut in at 10 m and braking: the distance term acts, the follower may brake (v below v0).
  EXPECT_LT(cut.boxes[1].back().v[0], 23.0);
}

TEST(TrafficPredictor, AnEgoBehindThatOvertakesAndCutsInIsTheVehiclesFront) {
  // The vehicle 10 m ahead of the ego at t0, in the next lane, at its desired 20 m/s: the ego
  // (28 m/s, +2 m/s^2) is ahead of it after about 1.1 s and moves into its lane at step 20
  // (1.33 s, about 2.4 m ahead): the vehicle may brake for it. Keeping its lane, the ego is
  // never its front: free driving at v0, v exact.
  TrafficSnapshot snap;
  snap.lanes = 3;
  snap.vehicles = {testing::on_lane(1, 2, 110.0, 20.0)};
  snap.ego = make_plan(100.0, 28.0, 1, 0.0, -1, 1, 0, 1.0 / 15.0);
  const HighwayPredictionOptions o;
  const TrafficPredictor predictor(snap, o);
  const EgoPlan keep = make_plan(100.0, 28.0, 1, 2.0, -1, 1, 30, o.dt);
  const EgoPlan cut = make_plan(100.0, 28.0, 1, 2.0, 20, 2, 30, o.dt);
  const TrafficPrediction kept = predictor.predict(keep);
  const TrafficPrediction cut_in = predictor.predict(cut);
  for (const EgoPlan* plan : {&keep, &cut}) {
    TrafficSnapshot with_plan = snap;
    with_plan.ego = *plan;
    expect_identical(predictor.predict(*plan), predict_traffic(with_plan, o), "overtaking plan");
  }
  EXPECT_NEAR(kept.boxes[0].back().v[0], 20.0, 1e-9);
  EXPECT_NEAR(kept.boxes[0].back().v[1], 20.0, 1e-9);
  // Until the true ego gets ahead (x_ego > x: after 1.1 s at the least) the vehicle drives
  // freely, so the cut-in's boxes contain the free-driving ones (which are the true hull).
  for (std::size_t k = 0; k <= 15; ++k) {
    const StateBox& free = kept.boxes[0][k];
    const StateBox& b = cut_in.boxes[0][k];
    EXPECT_TRUE(b.x[0] <= free.x[0] && free.x[1] <= b.x[1] && b.v[0] <= free.v[0] && free.v[1] <= b.v[1]) << "k " << k;
  }
  // At the end the vehicle may have braked for the ego.
  EXPECT_LT(cut_in.boxes[0].back().v[0], 19.0);
  EXPECT_NEAR(cut_in.boxes[0].back().v[1], 20.0, 1e-9);
}

TEST(TrafficPredictor, DefersNoLateralPredictionWithTheBicycleRemainders) {
  // With the remainders a vehicle's lateral prediction lags its own track, which its followers
  // see: predict_deferred() must make every one at once.
  HighwayPredictionOptions o;
  o.bicycle_remainders = true;
  const TrafficSnapshot snap = traffic_around(3, 100.0, 24.0, 1);
  const TrafficPredictor predictor(snap, o);
  for (const EgoPlan& plan :
       plans_from(100.0, 24.0, 1, snap.lanes, step_count(o.horizon, o.dt), o.dt)) {
    const DeferredPrediction deferred = predictor.predict_deferred(plan);
    for (std::size_t i = 0; i < snap.vehicles.size(); ++i) EXPECT_FALSE(deferred.pending(i));
    expect_identical(deferred.prediction(), predictor.predict(plan), "remainders");
  }
}

TEST(TrafficPredictor, ADeferredPredictionOutlivesAMoveOfItsPredictor) {
  // It refers to the predictor's state, not to the object: completing after a move works.
  const HighwayPredictionOptions o;
  const TrafficSnapshot snap = traffic_around(7, 100.0, 24.0, 1);
  TrafficPredictor predictor(snap, o);
  const std::vector<EgoPlan> plans =
      plans_from(100.0, 24.0, 1, snap.lanes, step_count(o.horizon, o.dt), o.dt);
  std::vector<DeferredPrediction> deferred;
  for (const EgoPlan& plan : plans) deferred.push_back(predictor.predict_deferred(plan));
  const TrafficPredictor moved = std::move(predictor);
  int pending = 0;
  for (std::size_t p = 0; p < plans.size(); ++p) {
    for (std::size_t i = 0; i < snap.vehicles.size(); ++i)
      pending += deferred[p].pending(i) ? 1 : 0;
    expect_identical(std::move(deferred[p]).complete_all(), moved.predict(plans[p]),
                     "after the move");
  }
  EXPECT_GT(pending, 0);
}

TEST(TrafficPredictor, ConcurrentCallsGiveTheSameBoxes) {
  const HighwayPredictionOptions o;
  const TrafficSnapshot snap = traffic_around(7, 100.0, 24.0, 1);
  const TrafficPredictor predictor(snap, o);
  const std::vector<EgoPlan> plans = plans_from(100.0, 24.0, 1, 3, 30, o.dt);
  std::vector<TrafficPrediction> got(plans.size());
  std::thread other([&] {
    for (std::size_t p = 0; p < plans.size(); p += 2) got[p] = predictor.predict(plans[p]);
  });
  for (std::size_t p = 1; p < plans.size(); p += 2) got[p] = predictor.predict(plans[p]);
  other.join();
  for (std::size_t p = 0; p < plans.size(); ++p) {
    TrafficSnapshot with_plan = snap;
    with_plan.ego = plans[p];
    expect_identical(got[p], predict_traffic(with_plan, o), "plan " + std::to_string(p));
  }
}

TEST(TrafficPredictor, RejectsBadInput) {
  const HighwayPredictionOptions o;
  TrafficSnapshot snap = traffic_around(3, 100.0, 24.0, 1);
  // The ego's state at t0 is required.
  TrafficSnapshot no_ego = snap;
  no_ego.ego.states.clear();
  EXPECT_THROW(TrafficPredictor(no_ego, o), InputError);
  // Bad options and an inconsistent snapshot, as predict_traffic.
  HighwayPredictionOptions bad = o;
  bad.method = Method::subdivision;  // without theta_constant
  EXPECT_THROW(TrafficPredictor(snap, bad), InputError);
  TrafficSnapshot bad_lane = snap;
  bad_lane.vehicles[0].target_lane = 5;
  EXPECT_THROW(TrafficPredictor(bad_lane, o), InputError);
  const TrafficPredictor predictor(snap, o);
  // Too short: 10 states for 30 steps.
  EXPECT_THROW(static_cast<void>(predictor.predict(make_plan(100.0, 24.0, 1, 0.0, -1, 1, 9, o.dt))), InputError);
  // Another start than the snapshot's state.
  EXPECT_THROW(static_cast<void>(predictor.predict(make_plan(101.0, 24.0, 1, 0.0, -1, 1, 30, o.dt))), InputError);
  EXPECT_THROW(static_cast<void>(predictor.predict(make_plan(100.0, 25.0, 1, 0.0, -1, 1, 30, o.dt))), InputError);
  EXPECT_THROW(static_cast<void>(predictor.predict(EgoPlan{})), InputError);
  EXPECT_EQ(predictor.snapshot().vehicles.size(), snap.vehicles.size());
  EXPECT_EQ(predictor.options().horizon, o.horizon);
}

}  // namespace
}  // namespace lpvbox::highway
