// No heap allocation inside a predictor step: malloc is interposed (glibc) and counted while a
// step runs. Eigen allocates through std::malloc, so counting operator new alone would miss it.
// Built without sanitizers only (they interpose malloc themselves).

#include <lpvbox/integrator/euler_integrator.hpp>
#include <lpvbox/integrator/guaranteed_integrator.hpp>
#include <lpvbox/predictor/naive_predictor.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>
#include <lpvbox/predictor/rotating_predictor.hpp>

#include "numerics/step_memo.hpp"
#include "predictor/input_memo_access.hpp"
#include "predictor/rotating/step_access.hpp"
#include "support/step_memo_access.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* __libc_calloc(std::size_t count, std::size_t size);
extern "C" void* __libc_realloc(void* pointer, std::size_t size);

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

extern "C" void* malloc(std::size_t size) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t count, std::size_t size) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
  return __libc_calloc(count, size);
}
extern "C" void* realloc(void* pointer, std::size_t size) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
  return __libc_realloc(pointer, size);
}

namespace lpvbox {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

long allocations_in_steps(const IntervalPredictor& predictor, Integrator& integrator, Eigen::Index n) {
  VectorXd lo = -VectorXd::Ones(n), hi = VectorXd::Ones(n), tube_lo(n), tube_hi(n);
  // The first step builds what the integrator keeps for this predictor and dt (Phi(dt)).
  integrator.step(predictor, 0.0, 0.01, lo, hi);
  allocations = 0;
  counting = true;
  for (int k = 1; k < 100; ++k) {
    if (integrator.encloses_steps()) {
      integrator.step_enclosed(predictor, 0.01 * k, 0.01, lo, hi, tube_lo, tube_hi);
    } else {
      integrator.step(predictor, 0.01 * k, 0.01, lo, hi);
    }
  }
  counting = false;
  return allocations.load();
}

long allocations_in_steps(const IntervalPredictor& predictor, Eigen::Index n) {
  EulerIntegrator euler(n);
  GuaranteedIntegrator guaranteed(n);
  return allocations_in_steps(predictor, euler, n) + allocations_in_steps(predictor, guaranteed, n);
}

TEST(NoAllocation, CounterSeesEigenAllocations) {
  allocations = 0;
  counting = true;
  VectorXd v = VectorXd::Ones(64);  // a heap allocation through Eigen
  counting = false;
  EXPECT_GE(allocations.load(), 1) << v.sum();
}

TEST(NoAllocation, PredictorStepsDoNotAllocate) {
  // 3, 4 and 8: the steps and vertex terms compiled for their size; 1 and 16: the loops for any n.
  // The polytope and the interval form (each has its own sized vertex term).
  for (const Eigen::Index n : {1, 3, 4, 8, 16}) {
    for (const bool interval : {false, true}) {
      MatrixXd A0 = MatrixXd::Random(n, n);  // not Metzler: exercises the crosswise remainder
      std::vector<MatrixXd> vertices{MatrixXd::Random(n, n), MatrixXd::Random(n, n)};
      const MatrixXd spread = MatrixXd::Random(n, n).cwiseAbs();
      const auto dynamics = interval ? UncertainDynamics::interval(A0 - spread, A0 + spread)
                                     : UncertainDynamics::polytope(A0, vertices);
      const MatrixXd B = MatrixXd::Random(n, 2);
      const auto constant = InputBounds::constant(-VectorXd::Ones(2), VectorXd::Ones(2));
      const auto varying =
          InputBounds::piecewise_linear({0.0, 0.5}, {-VectorXd::Ones(2), -2 * VectorXd::Ones(2)},
                                        {VectorXd::Ones(2), VectorXd::Ones(2)});
      for (const auto& input : {constant, varying}) {
        for (const Aggregation a : {Aggregation::sum, Aggregation::max, Aggregation::max_lemma1}) {
          EXPECT_EQ(allocations_in_steps(PolytopicPredictor(dynamics, B, input, a), n), 0)
              << n << (interval ? " interval" : " polytope");
        }
        EXPECT_EQ(allocations_in_steps(NaivePredictor(dynamics.hull(), B, input), n), 0) << n;
      }
    }
  }
}

TEST(NoAllocation, StepsWithALentMemoDoNotAllocate) {
  // A PredictionCache's memos (src/numerics/step_memo.hpp) are sized when bound, before the
  // steps: neither the steps that store their records nor those that read them allocate. The
  // rotating predictor's prepared steps (an oscillatory pair and a real mode) and a static
  // predictor's enclosures of a time-varying input.
  const MatrixXd A0 =
      (MatrixXd(3, 3) << -0.5, 2.0, 0.0, -2.0, -0.5, 0.0, 0.0, 0.0, -1.0).finished();
  const std::vector<MatrixXd> vertices{0.05 * MatrixXd::Random(3, 3),
                                       0.05 * MatrixXd::Random(3, 3)};
  const auto dynamics = UncertainDynamics::polytope(A0, vertices);
  const MatrixXd B = MatrixXd::Random(3, 2);
  const auto varying =
      InputBounds::piecewise_linear({0.0, 0.5}, {-VectorXd::Ones(2), -2 * VectorXd::Ones(2)},
                                    {VectorXd::Ones(2), VectorXd::Ones(2)});
  const RotatingFrame frame(3, {{.first = 0, .size = 2, .real_part = -0.5, .frequency = 2.0},
                                {.first = 2, .size = 1, .real_part = -1.0, .frequency = 0.0}});
  detail::StepMemo rotating_memo, input_memo;
  RotatingPredictor rotating(dynamics, B, varying, frame);
  PolytopicPredictor polytopic(dynamics, B, varying, Aggregation::max_lemma1);
  detail::RotatingStepAccess::lend_memo(rotating, rotating_memo, 0.01, 100);
  detail::InputMemoAccess::lend(polytopic, input_memo, 0.01, 100);
  for (int pass = 0; pass < 2; ++pass) {  // the first stores the records, the second reads them
    GuaranteedIntegrator a(3), b(3);
    EXPECT_EQ(allocations_in_steps(rotating, a, 3), 0) << "rotating, pass " << pass;
    EXPECT_EQ(allocations_in_steps(polytopic, b, 3), 0) << "static, pass " << pass;
  }
  EXPECT_GE(detail::StepMemoTestAccess::stored(rotating_memo), 99);  // the steps did use them
  EXPECT_GE(detail::StepMemoTestAccess::stored(input_memo), 99);
}

TEST(NoAllocation, AssigningVerticesOfTheSameSizesDoesNotAllocate) {
  // The highway's lateral pieces: 2 states, 2x2 vertices, B and a constant input.
  const auto input = InputBounds::constant(-VectorXd::Ones(2), VectorXd::Ones(2));
  const MatrixXd A0 = MatrixXd::Random(2, 2), B = MatrixXd::Random(2, 2);
  std::vector<Eigen::Matrix2d> vertices(8);
  for (auto& v : vertices) v = Eigen::Matrix2d::Random();
  for (const Aggregation a : {Aggregation::sum, Aggregation::max, Aggregation::max_lemma1}) {
    const auto piece = PolytopicPredictor::from_vertices(A0, vertices, B, input, a);
    piece->widen_for_model_error(VectorXd::Ones(2), VectorXd::Ones(2));
    const MatrixXd other_A0 = MatrixXd::Random(2, 2), other_B = MatrixXd::Random(2, 2);
    const VectorXd rows = VectorXd::Constant(2, 0.5), pad = VectorXd::Constant(2, 0.25);
    allocations = 0;
    counting = true;
    for (auto& v : vertices) v = -v;
    piece->assign_vertices(other_A0, vertices, other_B, input, a);
    piece->widen_for_model_error(rows, pad);
    piece->assign_vertices(A0, vertices);
    counting = false;
    EXPECT_EQ(allocations.load(), 0) << static_cast<int>(a);
  }
}

}  // namespace
}  // namespace lpvbox
