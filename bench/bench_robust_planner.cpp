/// @file
/// Decision latency of the robust planner (issue 6, target: median < 10 ms with 10 vehicles and
/// a depth-3 search). Cases:
/// - Free: 10 vehicles 100 m apart per lane, at their desired speeds, one behind the ego: the
///   interaction terms stay off and the predictions tight (the planner's common case).
/// - Mid: the ego in lane 1 amid 10 vehicles on 3 lanes (5 ahead, 5 behind, 50 m apart per
///   lane, each at its desired speed): every vehicle behind the ego depends on its plan.
/// - DenseStart: D40 (scenario D's traffic at 40 m, braking from the start) at t = 0 (the ego
///   behind its 10 vehicles: none depends on the ego's plan).
/// - Fifty85_Start, Fifty85_At5s, Fifty42_At5s (issue 19): 4 lanes, 50 vehicles at 85 m or 42 m
///   per lane, at t = 0 or at the decision of t = 5 s of an episode driven by the planner.
/// - EmptyRoad: no vehicle: the search itself (ego motion of the distinct plans, rewards).
/// Each also exhaustive (every distinct plan predicted), and some with the plans integrated on
/// one thread (`_OneThread`; the default is PlannerOptions::threads = 2). Times are wall-clock.
/// Counters: `plans` (distinct plans), `predicted` (plans whose prediction was computed).

#include <lpvbox/highway/episode/simulation.hpp>
#include <lpvbox/highway/planning/robust_planner.hpp>
#include <lpvbox/highway/traffic/scenarios.hpp>
#include <lpvbox/highway/traffic/traffic_families.hpp>

#include <benchmark/benchmark.h>

#include <array>
#include <cstddef>
#include <utility>

namespace {

using namespace lpvbox::highway;

struct Case {
  TrafficSnapshot snapshot;
  EgoController ego{1, 25.0};
  VehicleState state{0.0, 4.0, 25.0, 0.0};
};

Case mid_traffic() {
  Case c;
  c.snapshot.lanes = 3;
  c.snapshot.ego.id = 0;
  // Lane 1 (the ego's, at x = 0, 25 m/s): 50 m behind and ahead; lanes 0 and 2: four each,
  // 50 m apart, staggered. Speeds 22-25 m/s, each at its desired speed; half change lanes.
  const std::array<std::pair<int, double>, 10> places{{{1, -50.0},
                                                       {1, 50.0},
                                                       {0, -70.0},
                                                       {0, -20.0},
                                                       {0, 30.0},
                                                       {0, 80.0},
                                                       {2, -60.0},
                                                       {2, -10.0},
                                                       {2, 40.0},
                                                       {2, 90.0}}};
  for (int i = 0; i < 10; ++i) {
    ObservedVehicle v;
    v.id = i + 1;
    v.target_lane = places[static_cast<std::size_t>(i)].first;
    const double speed = 22.0 + (i % 4);
    v.state = {places[static_cast<std::size_t>(i)].second, 4.0 * v.target_lane, speed, 0.0};
    v.desired_speed = speed;
    v.lane_changes = i % 2 == 0;
    c.snapshot.vehicles.push_back(v);
  }
  return c;
}

Case free_traffic() {
  Case c;
  c.snapshot.lanes = 3;
  c.snapshot.ego.id = 0;
  // 100 m apart per lane (above d0 + v T = 72.5 m at 25 m/s: the interaction terms stay off,
  // the predictions stay tight), the ego at x = 0 in lane 1 with one vehicle 100 m behind it.
  const std::array<std::pair<int, double>, 10> places{{{1, -100.0},
                                                       {1, 100.0},
                                                       {1, 200.0},
                                                       {0, -150.0},
                                                       {0, -50.0},
                                                       {0, 50.0},
                                                       {0, 150.0},
                                                       {2, -120.0},
                                                       {2, 30.0},
                                                       {2, 130.0}}};
  for (int i = 0; i < 10; ++i) {
    ObservedVehicle v;
    v.id = i + 1;
    v.target_lane = places[static_cast<std::size_t>(i)].first;
    v.state = {places[static_cast<std::size_t>(i)].second, 4.0 * v.target_lane, 25.0, 0.0};
    v.desired_speed = 25.0;
    c.snapshot.vehicles.push_back(v);
  }
  return c;
}

Case dense_start() {
  Scenario d = scenario_dense_traffic();
  d.traffic->spacing = 40.0;  // the braking start: the planner's hardest dense case
  d.duration = 1.0;
  const Episode episode = simulate(d, {});
  Case c;
  c.snapshot = episode.snapshots.front();
  c.ego = EgoController(d.ego.lane, d.ego.v, d.ego.target_speeds);
  c.state = c.snapshot.ego.states.front();
  return c;
}

/// Issue 19: 4 lanes and 50 vehicles (highway-env's default road), the family L85 or L42 at
/// seed 10 (traffic_families.hpp); the planner's snapshot at decision `decision` of an episode
/// driven by the robust planner (before the others' lane changes of that instant, as the
/// planner sees it).
Case fifty_vehicles(TrafficFamily family, std::size_t decision) {
  Scenario s = traffic_family_scenario(family, 10);
  s.duration = static_cast<double>(decision + 1);
  const RobustPlanner planner(planner_options(s));
  const Episode episode = simulate(s, {}, {}, &planner);
  Case c;
  c.snapshot = episode.snapshots.at(decision);
  c.snapshot.lanes_decided = false;
  c.ego = EgoController(c.snapshot.ego.target_lanes.front(), c.snapshot.ego.states.front().v,
                        s.ego.target_speeds);
  c.state = c.snapshot.ego.states.front();
  return c;
}

Case empty_road() {
  Case c;
  c.snapshot.lanes = 3;
  c.snapshot.ego.id = 0;
  return c;
}

/// Wall-clock time (UseRealTime below): the plans are integrated on `threads` threads.
void run(benchmark::State& state, const Case& c, bool exhaustive, int threads = PlannerOptions{}.threads) {
  PlannerOptions options;
  options.exhaustive = exhaustive;
  options.threads = threads;
  const RobustPlanner planner(options);
  PlanDecision decision;
  for (auto _ : state) {
    decision = planner.decide(c.snapshot, c.ego, c.state);
    benchmark::DoNotOptimize(decision.value);
  }
  state.counters["vehicles"] = static_cast<double>(c.snapshot.vehicles.size());
  state.counters["plans"] = static_cast<double>(decision.distinct_plans);
  state.counters["predicted"] = static_cast<double>(decision.sequences);
  state.counters["safe"] = decision.safe ? 1.0 : 0.0;
  state.counters["threads"] = threads;
}

void BM_Planner_Free(benchmark::State& s) { run(s, free_traffic(), false); }
void BM_Planner_Free_Exhaustive(benchmark::State& s) { run(s, free_traffic(), true); }
void BM_Planner_Mid(benchmark::State& s) { run(s, mid_traffic(), false); }
void BM_Planner_Mid_Exhaustive(benchmark::State& s) { run(s, mid_traffic(), true); }
void BM_Planner_DenseStart(benchmark::State& s) { run(s, dense_start(), false); }
void BM_Planner_Free_OneThread(benchmark::State& s) { run(s, free_traffic(), false, 1); }
void BM_Planner_Mid_OneThread(benchmark::State& s) { run(s, mid_traffic(), false, 1); }
void BM_Planner_DenseStart_OneThread(benchmark::State& s) { run(s, dense_start(), false, 1); }
void BM_Planner_Fifty85_Start(benchmark::State& s) {
  run(s, fifty_vehicles(TrafficFamily::l85, 0), false);
}
void BM_Planner_Fifty85_At5s(benchmark::State& s) {
  run(s, fifty_vehicles(TrafficFamily::l85, 5), false);
}
void BM_Planner_Fifty42_At5s(benchmark::State& s) {
  run(s, fifty_vehicles(TrafficFamily::l42, 5), false);
}
void BM_Planner_Fifty85_At5s_OneThread(benchmark::State& s) {
  run(s, fifty_vehicles(TrafficFamily::l85, 5), false, 1);
}
void BM_Planner_EmptyRoad(benchmark::State& s) { run(s, empty_road(), false); }
void BM_Planner_EmptyRoad_Exhaustive(benchmark::State& s) { run(s, empty_road(), true); }

}  // namespace

BENCHMARK(BM_Planner_Free)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Planner_Free_Exhaustive)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Planner_Mid)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Planner_Mid_Exhaustive)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Planner_DenseStart)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Planner_Free_OneThread)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Planner_Mid_OneThread)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Planner_DenseStart_OneThread)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Planner_Fifty85_Start)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Planner_Fifty85_At5s)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Planner_Fifty42_At5s)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Planner_Fifty85_At5s_OneThread)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Planner_EmptyRoad)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Planner_EmptyRoad_Exhaustive)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
