/// @file
/// The per-vehicle interval predictor of the highway application (issue 5,
/// docs/highway.md): predict_traffic for 10 vehicles over 2 s at dt = 1/15 s (target < 0.2 ms),
/// for the novel and naive methods, in free traffic (three lanes, 40 m spacing, every vehicle at
/// its desired speed) and in dense traffic (20 m spacing, the distance term active, lane changes
/// possible and lane_model all). Counter `vehicles`. The *Fresh variants change the speeds
/// slightly at every iteration, as successive decisions do (see run()).
///
/// TrafficPredictor (the robust planner's use, issue 6): 10 vehicles with the ego in the middle
/// of traffic, horizon 3 s; `predict` for one plan (keep the lane, or move to the next lane in
/// front of the vehicles behind), against predict_traffic for the same plan and the one-off
/// construction; and a decision's worth of 21 distinct plans after one construction.

#include <lpvbox/highway/prediction/traffic_predictor.hpp>
#include <lpvbox/highway/prediction/vehicle_predictor.hpp>

#include <benchmark/benchmark.h>

namespace {

using namespace lpvbox::highway;

TrafficSnapshot traffic(bool dense) {
  TrafficSnapshot snap;
  snap.lanes = 3;
  const double dt = 1.0 / 15.0;
  for (int i = 0; i < 10; ++i) {
    ObservedVehicle v;
    v.id = i + 1;
    v.target_lane = i % 3;
    const double speed = dense ? 21.0 + (i % 4) : 23.0;
    v.state = {(dense ? 20.0 : 40.0) * i, 4.0 * v.target_lane, speed, 0.0};
    v.desired_speed = dense ? 25.0 : 23.0;
    v.lane_changes = dense && i % 2 == 0;
    snap.vehicles.push_back(v);
  }
  snap.ego.id = 0;
  for (int k = 0; k <= 30; ++k) {
    snap.ego.states.push_back({-30.0 + 25.0 * k * dt, 4.0, 25.0, 0.0});
    snap.ego.target_lanes.push_back(1);
  }
  return snap;
}

// `fresh`: every iteration's speeds differ from the last ones (by up to 1 cm/s), as the
// snapshots of successive decisions of an episode do: what depends on the speeds (the spec
// form's lateral centre, its change of coordinates and Phi, the lateral pieces) is computed
// afresh, while what depends on the options alone (the longitudinal and rate-form models'
// Phi and coordinates, shared in the process) is not. Without it the same snapshot repeats.
void run(benchmark::State& state, bool dense, lpvbox::Method method, bool fresh = false,
         bool bicycle = false) {
  TrafficSnapshot snap = traffic(dense);
  const TrafficSnapshot start = snap;
  HighwayPredictionOptions options;
  options.method = method;
  options.bicycle_remainders = bicycle;  // issue 20
  if (dense) options.lane_model = LaneModel::all;
  long iteration = 0;
  for (auto _ : state) {
    if (fresh) {
      ++iteration;
      for (std::size_t i = 0; i < snap.vehicles.size(); ++i) {
        snap.vehicles[i].state.v = start.vehicles[i].state.v + 1e-5 * static_cast<double>(iteration % 1000 + 1);
      }
    }
    TrafficPrediction p = predict_traffic(snap, options);
    benchmark::DoNotOptimize(p.boxes.data());
  }
  state.counters["vehicles"] = 10;
}

// The ego in lane 1 at x = 100 m, 24 m/s; five vehicles ahead and five behind, in all lanes.
TrafficSnapshot middle_traffic() {
  TrafficSnapshot snap;
  snap.lanes = 3;
  for (int i = 0; i < 10; ++i) {
    ObservedVehicle v;
    v.id = i + 1;
    v.target_lane = (i * 2) % 3;
    const double x = 100.0 + 18.0 * (i - 5) + (i >= 5 ? 18.0 : 0.0);  // no vehicle at the ego's x
    v.state = {x, 4.0 * v.target_lane, 21.0 + (i % 4), 0.0};
    v.desired_speed = 25.0;
    snap.vehicles.push_back(v);
  }
  snap.ego.id = 0;
  snap.ego.states = {{100.0, 4.0, 24.0, 0.0}};
  return snap;
}

// Keep lane 1 (lane_change false) or move to lane 2 from t0 (in front of the vehicles behind
// there), braking at 2 m/s^2.
EgoPlan middle_plan(bool lane_change, long steps, double dt) {
  EgoPlan plan;
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const int lane = lane_change && k > 0 ? 2 : 1;
    const double a = lane_change ? -2.0 : 0.0;
    plan.states.push_back({100.0 + 24.0 * t + 0.5 * a * t * t, 4.0 * lane, 24.0 + a * t, 0.0});
    plan.target_lanes.push_back(lane_change ? 2 : 1);
  }
  return plan;
}

HighwayPredictionOptions middle_options() {
  HighwayPredictionOptions o;
  o.horizon = 3.0;
  return o;
}

void BM_TrafficPredictor_Predict(benchmark::State& state, bool lane_change) {
  const HighwayPredictionOptions options = middle_options();
  const TrafficPredictor predictor(middle_traffic(), options);
  const EgoPlan plan = middle_plan(lane_change, lpvbox::step_count(options.horizon, options.dt), options.dt);
  for (auto _ : state) {
    TrafficPrediction p = predictor.predict(plan);
    benchmark::DoNotOptimize(p.boxes.data());
  }
  state.counters["vehicles"] = 10;
}

void BM_TrafficPredictor_PredictTraffic(benchmark::State& state, bool lane_change) {
  const HighwayPredictionOptions options = middle_options();
  TrafficSnapshot snap = middle_traffic();
  snap.ego = middle_plan(lane_change, lpvbox::step_count(options.horizon, options.dt), options.dt);
  for (auto _ : state) {
    TrafficPrediction p = predict_traffic(snap, options);
    benchmark::DoNotOptimize(p.boxes.data());
  }
  state.counters["vehicles"] = 10;
}

// A decision's worth of distinct plans: three accelerations, keep lane 1 or move to lane 0 / 2
// from step 0, 7 or 20 (21 plans), each predicted once after one construction.
void BM_TrafficPredictor_Decision21(benchmark::State& state) {
  const HighwayPredictionOptions options = middle_options();
  const TrafficSnapshot snap = middle_traffic();
  const long steps = lpvbox::step_count(options.horizon, options.dt);
  std::vector<EgoPlan> plans;
  for (const double a : {-3.0, 0.0, 2.0}) {
    for (const int to : {1, 0, 2}) {
      for (const int at : {0, 7, 20}) {
        if (to == 1 && at > 0) continue;
        EgoPlan plan;
        for (long k = 0; k <= steps; ++k) {
          const double t = static_cast<double>(k) * options.dt;
          plan.states.push_back({100.0 + 24.0 * t + 0.5 * a * t * t, 4.0 * (k > at ? to : 1), 24.0 + a * t, 0.0});
          plan.target_lanes.push_back(k >= at ? to : 1);
        }
        plans.push_back(std::move(plan));
      }
    }
  }
  for (auto _ : state) {
    const TrafficPredictor predictor(snap, options);
    for (const EgoPlan& plan : plans) {
      TrafficPrediction p = predictor.predict(plan);
      benchmark::DoNotOptimize(p.boxes.data());
    }
  }
  state.counters["plans"] = static_cast<double>(plans.size());
}

void BM_TrafficPredictor_Construct(benchmark::State& state) {
  const HighwayPredictionOptions options = middle_options();
  const TrafficSnapshot snap = middle_traffic();
  for (auto _ : state) {
    TrafficPredictor predictor(snap, options);
    benchmark::DoNotOptimize(&predictor);
  }
  state.counters["vehicles"] = 10;
}

void BM_HighwayFree_Novel(benchmark::State& s) { run(s, false, lpvbox::Method::novel); }
void BM_HighwayFree_Naive(benchmark::State& s) { run(s, false, lpvbox::Method::naive); }
void BM_HighwayDense_Novel(benchmark::State& s) { run(s, true, lpvbox::Method::novel); }
void BM_HighwayDense_Naive(benchmark::State& s) { run(s, true, lpvbox::Method::naive); }
void BM_HighwayFreeFresh_Novel(benchmark::State& s) { run(s, false, lpvbox::Method::novel, true); }
void BM_HighwayDenseFresh_Novel(benchmark::State& s) { run(s, true, lpvbox::Method::novel, true); }

}  // namespace

BENCHMARK(BM_HighwayFree_Novel)->Unit(benchmark::kMicrosecond);
// Issue 20: the same with the nonlinear bicycle's remainders (target: at most 1.2x the above).
void BM_HighwayFree_NovelBicycle(benchmark::State& state) {
  run(state, false, lpvbox::Method::novel, false, true);
}
void BM_HighwayFreeFresh_NovelBicycle(benchmark::State& state) {
  run(state, false, lpvbox::Method::novel, true, true);
}
BENCHMARK(BM_HighwayFree_NovelBicycle)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HighwayFreeFresh_NovelBicycle)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HighwayFree_Naive)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HighwayDense_Novel)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HighwayDense_Naive)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HighwayFreeFresh_Novel)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HighwayDenseFresh_Novel)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TrafficPredictor_Predict, keep_lane, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TrafficPredictor_Predict, cut_in, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TrafficPredictor_PredictTraffic, keep_lane, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TrafficPredictor_PredictTraffic, cut_in, true)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TrafficPredictor_Construct)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TrafficPredictor_Decision21)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
