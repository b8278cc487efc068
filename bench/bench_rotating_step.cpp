/// @file
/// Issue 18: the cost of one guaranteed step in rotating coordinates against the static
/// guaranteed step, n = 4 with 8 vertices (target: at most 2x), timed in alternating chunks of
/// 200 steps of each in one run (BM_PairedRotatingStatic, counter `ratio`).
///
/// The system is in its real Jordan coordinates z: two pairs -1 +- 3i and -0.8 +- 5i, 8 random
/// vertices of size 0.05, B = I, d in [-0.1, 0.1]. The static step is PolytopicPredictor (the
/// real Jordan predictor, with its crosswise N) in GuaranteedIntegrator; the rotating step is
/// what predict() does per grid step: RotatingPredictor's step, the block norms' closed-form
/// step, and their intersection.

#include <lpvbox/integrator/guaranteed_integrator.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>
#include <lpvbox/predictor/rotating_predictor.hpp>

#include "predictor/rotating/block_norm_bound.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>

namespace {

constexpr double kDt = 0.01;
constexpr int kChunk = 200;

struct Case {
  lpvbox::RotatingFrame frame;
  lpvbox::UncertainDynamics dynamics;
  Eigen::MatrixXd B;
  lpvbox::InputBounds input;
  Eigen::VectorXd x0_lower, x0_upper;
};

Case make_case() {
  lpvbox::RotatingFrame frame(4, {{0, 2, -1.0, 3.0}, {2, 2, -0.8, 5.0}});
  const Eigen::MatrixXd centre = frame.real_parts() + frame.generator();
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> uniform(-0.05, 0.05);
  std::vector<Eigen::MatrixXd> vertices;
  for (int v = 0; v < 8; ++v) {
    Eigen::MatrixXd V(4, 4);
    for (Eigen::Index i = 0; i < 16; ++i) V(i) = uniform(rng);
    vertices.push_back(V);
  }
  return {frame, lpvbox::UncertainDynamics::polytope(centre, std::move(vertices)),
          Eigen::MatrixXd::Identity(4, 4),
          lpvbox::InputBounds::constant(Eigen::VectorXd::Constant(4, -0.1), Eigen::VectorXd::Constant(4, 0.1)),
          Eigen::VectorXd::Constant(4, 0.9), Eigen::VectorXd::Constant(4, 1.1)};
}

void BM_PairedRotatingStatic(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  const Case c = make_case();
  const lpvbox::PolytopicPredictor fixed(c.dynamics, c.B, c.input, lpvbox::Aggregation::max_lemma1);
  const lpvbox::RotatingPredictor rotating(c.dynamics, c.B, c.input, c.frame, lpvbox::Aggregation::max_lemma1);
  lpvbox::detail::BlockNormBound norms(c.dynamics, c.B, c.input, c.frame);
  lpvbox::GuaranteedIntegrator static_integrator(4), box_integrator(4);
  Eigen::VectorXd sl(4), su(4), stl(4), stu(4), rl(4), ru(4), rtl(4), rtu(4);
  Eigen::VectorXd nu(2), ntu(2), corner(2);
  const auto reset = [&] {
    sl = rl = c.x0_lower;
    su = ru = c.x0_upper;
    norms.norms_of_box(rl, ru, nu);
  };
  reset();
  double static_ns = 0.0, rotating_ns = 0.0;
  std::int64_t chunks = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    for (int k = 0; k < kChunk; ++k) {
      static_integrator.step_enclosed(fixed, k * kDt, kDt, sl, su, stl, stu);
      benchmark::DoNotOptimize(sl.data());
      benchmark::DoNotOptimize(su.data());
      benchmark::ClobberMemory();
    }
    const auto t1 = Clock::now();
    for (int k = 0; k < kChunk; ++k) {
      box_integrator.step_enclosed(rotating, k * kDt, kDt, rl, ru, rtl, rtu);
      norms.advance(k * kDt, kDt, nu, ntu);
      // The intersection (src/prediction_rotating.cpp): each block cut to +-its norm bound.
      for (Eigen::Index j = 0; j < 4; ++j) {
        const double limit = nu(j / 2);
        rl(j) = std::max(rl(j), -limit);
        ru(j) = std::min(ru(j), limit);
      }
      norms.norms_of_box(rl, ru, corner);
      nu = nu.cwiseMin(corner);
      benchmark::DoNotOptimize(rl.data());
      benchmark::DoNotOptimize(ru.data());
      benchmark::ClobberMemory();
    }
    const auto t2 = Clock::now();
    static_ns += std::chrono::duration<double, std::nano>(t1 - t0).count();
    rotating_ns += std::chrono::duration<double, std::nano>(t2 - t1).count();
    ++chunks;
    reset();
  }
  const double steps = static_cast<double>(chunks) * kChunk;
  state.counters["static_ns"] = static_ns / steps;
  state.counters["rotating_ns"] = rotating_ns / steps;
  state.counters["ratio"] = rotating_ns / static_ns;
}

}  // namespace

BENCHMARK(BM_PairedRotatingStatic)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
