/// @file
/// The per-vehicle interval predictor of the highway application (issue 5,
/// docs/highway.md): predict_traffic for 10 vehicles over 2 s at dt = 1/15 s (target < 0.2 ms),
/// for the novel and naive methods, in free traffic (three lanes, 40 m spacing, every vehicle at
/// its desired speed) and in dense traffic (20 m spacing, the distance term active, lane changes
/// possible and lane_model all). Counter `vehicles`.

#include <lpvbox/highway/vehicle_predictor.hpp>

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

void run(benchmark::State& state, bool dense, lpvbox::Method method) {
  const TrafficSnapshot snap = traffic(dense);
  HighwayPredictionOptions options;
  options.method = method;
  if (dense) options.lane_model = LaneModel::all;
  for (auto _ : state) {
    TrafficPrediction p = predict_traffic(snap, options);
    benchmark::DoNotOptimize(p.boxes.data());
  }
  state.counters["vehicles"] = 10;
}

void BM_HighwayFree_Novel(benchmark::State& s) { run(s, false, lpvbox::Method::novel); }
void BM_HighwayFree_Naive(benchmark::State& s) { run(s, false, lpvbox::Method::naive); }
void BM_HighwayDense_Novel(benchmark::State& s) { run(s, true, lpvbox::Method::novel); }
void BM_HighwayDense_Naive(benchmark::State& s) { run(s, true, lpvbox::Method::naive); }

}  // namespace

BENCHMARK(BM_HighwayFree_Novel)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HighwayFree_Naive)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HighwayDense_Novel)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_HighwayDense_Naive)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
