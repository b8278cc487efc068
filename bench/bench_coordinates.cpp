/// @file
/// Issue 23's cost target: the default prediction (Coordinates::intersect, every stable basis
/// at once) against one basis (Coordinates::single, the default before), both guaranteed, on
/// n = 4 systems of the random static families (real and complex eigenvalues made non-Metzler,
/// the polytope form; horizon 3 s). Measured in alternation on the same systems, so that a
/// shared machine's drifts affect both alike. Counters: single_us, intersect_us (per
/// prediction, wall clock), their ratio, and the bases per prediction.

#include <lpvbox/prediction.hpp>
#include <lpvbox/validation/random_systems.hpp>

#include <benchmark/benchmark.h>

#include <chrono>
#include <vector>

namespace {

/// Six systems of one family at n = 4 (range(0): 0 real, 1 complex eigenvalues).
std::vector<lpvbox::LpvSystem> systems(std::int64_t family) {
  std::vector<lpvbox::LpvSystem> out;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    lpvbox::validation::RandomSystemSpec spec;
    spec.family = family == 0 ? lpvbox::validation::SystemFamily::real_eigenvalues
                              : lpvbox::validation::SystemFamily::complex_eigenvalues;
    spec.dimension = 4;
    lpvbox::LpvSystem system = lpvbox::validation::random_system(spec, 4200 + seed);
    system.horizon = 3.0;
    out.push_back(std::move(system));
  }
  return out;
}

void BM_CoordinatesPairedRatio(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  const std::vector<lpvbox::LpvSystem> cases = systems(state.range(0));
  lpvbox::PredictionOptions single, intersect;
  single.coordinates = lpvbox::Coordinates::single;
  intersect.coordinates = lpvbox::Coordinates::intersect;
  lpvbox::PredictionCache cache_single, cache_intersect;  // as a caller that predicts often
  double single_us = 0.0, intersect_us = 0.0, bases = 0.0;
  std::int64_t rounds = 0;
  for (const auto& system : cases) bases += 1.0 + static_cast<double>(lpvbox::predict(system).intersected_with.size());
  for (auto _ : state) {
    const auto t0 = Clock::now();
    for (const auto& system : cases) {
      lpvbox::Prediction p = lpvbox::predict(system, single, cache_single);
      benchmark::DoNotOptimize(p.upper.data());
    }
    const auto t1 = Clock::now();
    for (const auto& system : cases) {
      lpvbox::Prediction p = lpvbox::predict(system, intersect, cache_intersect);
      benchmark::DoNotOptimize(p.upper.data());
    }
    const auto t2 = Clock::now();
    single_us += std::chrono::duration<double, std::micro>(t1 - t0).count();
    intersect_us += std::chrono::duration<double, std::micro>(t2 - t1).count();
    ++rounds;
  }
  const double predictions = static_cast<double>(rounds) * static_cast<double>(cases.size());
  state.counters["single_us"] = single_us / predictions;
  state.counters["intersect_us"] = intersect_us / predictions;
  state.counters["ratio"] = intersect_us / single_us;
  state.counters["bases"] = bases / static_cast<double>(cases.size());
}

}  // namespace

BENCHMARK(BM_CoordinatesPairedRatio)->Arg(0)->Arg(1)->ArgName("complex")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
