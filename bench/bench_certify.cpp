// Certification (issue 3): certify() end to end (building the SDP of Theorem 1, CSDP, the
// re-check) on random stable Metzler systems, n = 2, 4, 8, 16. Targets: n = 4 under 10 ms,
// n = 8 under 100 ms (docs/benchmarks.md, "Certification (issue 3)").
#include <lpvbox/certificate/theorem1_certificate.hpp>

#include <benchmark/benchmark.h>

#include <random>
#include <stdexcept>

namespace {

/// A Metzler A0 with Gershgorin margin 0.5 (so Hurwitz) and two small opposite vertices.
lpvbox::LpvSystem random_stable_metzler(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd A0 =
      Eigen::MatrixXd::NullaryExpr(n, n, [&] { return u(rng); }) / static_cast<double>(n);
  for (Eigen::Index i = 0; i < n; ++i) A0(i, i) = -(A0.row(i).sum() + 0.5);
  const Eigen::MatrixXd d1 = 0.05 *
                             Eigen::MatrixXd::NullaryExpr(n, n, [&] { return u(rng) - 0.5; }) /
                             static_cast<double>(n);
  return lpvbox::LpvSystem(lpvbox::UncertainDynamics::polytope(A0, {d1, -d1}),
                           Eigen::MatrixXd::Identity(n, n),
                           lpvbox::InputBounds::constant(Eigen::VectorXd::Constant(n, -0.1),
                                                         Eigen::VectorXd::Constant(n, 0.1)),
                           {Eigen::VectorXd::Constant(n, -1.0), Eigen::VectorXd::Constant(n, 1.0)});
}

void BM_certify_random_stable_metzler(benchmark::State& state) {
  const lpvbox::LpvSystem system = random_stable_metzler(state.range(0), 42);
  // A benchmark of a failing certification would measure the wrong thing.
  if (!lpvbox::certify(system).feasible) throw std::runtime_error("benchmark system not certified");
  for (auto _ : state) {
    lpvbox::CertificationResult result = lpvbox::certify(system);
    benchmark::DoNotOptimize(result);
  }
  state.counters["n"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_certify_random_stable_metzler)
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->Arg(16)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
