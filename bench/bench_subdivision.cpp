/// @file
/// Subdivision (`--method subdivision`, the paper's reference Leurent 2018) against the novel
/// predictor (Theorem 1, eq. IP_main): time per lpvbox::predict() and width of the bounds at the
/// horizon, for split = 1 (the naive method), 2, 4, 8 and horizons 1, 2, 5 s.
/// docs/benchmarks.md ("Subdivision against the novel predictor") has the command and results.
///
/// Systems: the paper's motivating example (dx/dt = -theta x + d, theta in [0.5, 1.5],
/// d in [-0.1, 0.1], x0 in [1, 1.1]; split^2 runs) and examples/models/non-metzler-real-
/// eigenvalues.json (2 states, a polytope of 3 vertices, both initial states uncertain:
/// binom(s + 1, 2) s^2 runs), both at dt = 0.01 with the default integrator (guaranteed).
///
/// Counters: `width` (the width of the bounds at the horizon; for two states the larger of
/// the two), `novel_width` (the same for the novel method), `width_ratio` = width / novel_width,
/// `runs` (naive-predictor runs per prediction) and `steps`.

#include <lpvbox/examples.hpp>
#include <lpvbox/io/model_reader.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/predictor/subdivision.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

namespace {

lpvbox::PredictionOptions options(lpvbox::Method method, int split, double horizon) {
  lpvbox::PredictionOptions o;
  o.method = method;
  o.split = split;
  o.horizon = horizon;
  o.dt = 0.01;
  return o;  // integrator: the default (guaranteed)
}

/// The largest width over the states at the last time.
double final_width(const lpvbox::Prediction& p) {
  const Eigen::Index k = p.steps();
  return (p.upper.row(k) - p.lower.row(k)).maxCoeff();
}

const lpvbox::LpvSystem& scalar_system() {
  static const lpvbox::LpvSystem system = lpvbox::examples::motivating_example();
  return system;
}

const lpvbox::LpvSystem& two_state_system() {
  static const lpvbox::LpvSystem system = lpvbox::io::read_model_file(
      std::string(LPVBOX_SOURCE_DIR) + "/examples/models/non-metzler-real-eigenvalues.json");
  return system;
}

/// Times predict() for `method`; range(0) = split, range(1) = horizon in seconds.
void run(benchmark::State& state, const lpvbox::LpvSystem& system, lpvbox::Method method) {
  const int split = static_cast<int>(state.range(0));
  const double horizon = static_cast<double>(state.range(1));
  const lpvbox::PredictionOptions o = options(method, split, horizon);
  double width = 0.0;
  Eigen::Index steps = 0;
  for (auto _ : state) {
    const lpvbox::Prediction p = lpvbox::predict(system, o);
    benchmark::DoNotOptimize(p.upper.data());
    width = final_width(p);
    steps = p.steps();
  }
  const double novel = final_width(
      lpvbox::predict(system, options(lpvbox::Method::novel, 1, horizon)));
  state.counters["width"] = width;
  state.counters["novel_width"] = novel;
  state.counters["width_ratio"] = width / novel;
  state.counters["steps"] = static_cast<double>(steps);
  if (method == lpvbox::Method::subdivision) {
    // Runs: cells of the parameter set x split^(uncertain initial states).
    const lpvbox::Box& x0 = system.x0();
    const auto uncertain = static_cast<double>((x0.lower.array() < x0.upper.array()).count());
    state.counters["runs"] = lpvbox::ParameterSubdivision::cell_count(system.dynamics(), split) *
                             std::pow(static_cast<double>(split), uncertain);
  }
}

void BM_Novel_Scalar(benchmark::State& state) {
  run(state, scalar_system(), lpvbox::Method::novel);
}
void BM_Subdivision_Scalar(benchmark::State& state) {
  run(state, scalar_system(), lpvbox::Method::subdivision);
}
void BM_Novel_TwoStates(benchmark::State& state) {
  run(state, two_state_system(), lpvbox::Method::novel);
}
void BM_Subdivision_TwoStates(benchmark::State& state) {
  run(state, two_state_system(), lpvbox::Method::subdivision);
}

void novel_args(benchmark::internal::Benchmark* b) {
  b->ArgNames({"split", "t"})->Unit(benchmark::kMicrosecond);
  for (const int t : {1, 2, 5}) b->Args({1, t});
}
void subdivision_args(benchmark::internal::Benchmark* b) {
  b->ArgNames({"split", "t"})->Unit(benchmark::kMicrosecond);
  for (const int t : {1, 2, 5})
    for (const int split : {1, 2, 4, 8}) b->Args({split, t});
}

}  // namespace

BENCHMARK(BM_Novel_Scalar)->Apply(novel_args);
BENCHMARK(BM_Subdivision_Scalar)->Apply(subdivision_args);
BENCHMARK(BM_Novel_TwoStates)->Apply(novel_args);
BENCHMARK(BM_Subdivision_TwoStates)->Apply(subdivision_args);

BENCHMARK_MAIN();
