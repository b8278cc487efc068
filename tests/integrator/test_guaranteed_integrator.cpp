#include <lpvbox/errors.hpp>
#include <lpvbox/examples.hpp>
#include <lpvbox/integrator/guaranteed_integrator.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/predictor/naive_predictor.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>

#include "integrator/pair_step.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>
#include <thread>

namespace lpvbox {

/// Switches an integrator to its general (any size) step, to compare it with the 2-state one.
struct GuaranteedIntegratorTestAccess {
  static void use_general_steps(GuaranteedIntegrator& integrator) {
    integrator.known_size_steps_ = false;
  }
};

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// The continuous-time novel predictor of the motivating example (A = -1.5 + lambda, lambda in
// [0, 1], |d| <= 0.1, x0 in [1, 1.1]) in closed form, derived by hand:
// upper: x' = -0.5 x + 0.1 while x > 0, so x = 0.2 + 0.9 e^{-t/2};
// lower: x' = -1.5 x - 0.1 while x > 0, so x = -1/15 + (16/15) e^{-1.5 t}, zero at
// t1 = ln(16) / 1.5; then x' = -0.5 x - 0.1 from 0, so x = -0.2 (1 - e^{-(t - t1)/2}).
double continuous_upper(double t) { return 0.2 + 0.9 * std::exp(-0.5 * t); }
double continuous_lower(double t) {
  const double t1 = std::log(16.0) / 1.5;
  if (t <= t1) return -1.0 / 15.0 + 16.0 / 15.0 * std::exp(-1.5 * t);
  return -0.2 * (1.0 - std::exp(-0.5 * (t - t1)));
}

Prediction guaranteed(const LpvSystem& system, double dt, double horizon,
                      Method method = Method::novel) {
  PredictionOptions o;
  o.method = method;
  o.integrator = IntegratorKind::guaranteed;
  o.dt = dt;
  o.horizon = horizon;
  return predict(system, o);
}

TEST(GuaranteedIntegrator, MotivatingExampleContainsTheTrueTrajectoryEulerMisses) {
  const Prediction p = guaranteed(examples::motivating_example(), 0.01, 1.0);
  // theta = 0.5, d = 0.1 held from x0 = 1.1: x(1) = 0.2 + 0.9 e^{-0.5} = 0.745878..., above
  // Euler's 0.745193 (test_prediction.cpp).
  EXPECT_GE(p.upper(100, 0), 0.2 + 0.9 * std::exp(-0.5));
  // theta = 1.5, d = -0.1 held from x0 = 1: x(1) = -1/15 + (16/15) e^{-1.5}.
  EXPECT_LE(p.lower(100, 0), -1.0 / 15.0 + 16.0 / 15.0 * std::exp(-1.5));
}

TEST(GuaranteedIntegrator, EnclosesTheContinuousPredictorOnEveryStepAndConvergesFirstOrder) {
  double previous_gap = 0.0;
  for (const double dt : {0.02, 0.01, 0.005}) {
    const Prediction p = guaranteed(examples::motivating_example(), dt, 4.0);
    ASSERT_TRUE(p.tube_lower && p.tube_upper);
    double gap = 0.0;
    for (Eigen::Index k = 0; k < p.steps(); ++k) {
      EXPECT_LE(p.lower(k + 1, 0), continuous_lower(p.t(k + 1)));
      EXPECT_GE(p.upper(k + 1, 0), continuous_upper(p.t(k + 1)));
      for (const double s : {0.0, 0.25, 0.5, 0.75, 1.0}) {
        const double t = p.t(k) + s * dt;
        EXPECT_LE((*p.tube_lower)(k, 0), continuous_lower(t)) << t;
        EXPECT_GE((*p.tube_upper)(k, 0), continuous_upper(t)) << t;
      }
      gap = std::max({gap, continuous_lower(p.t(k + 1)) - p.lower(k + 1, 0),
                      p.upper(k + 1, 0) - continuous_upper(p.t(k + 1))});
    }
    EXPECT_LT(gap, 0.25 * dt) << dt;
    if (previous_gap > 0.0) {
      EXPECT_LT(gap, 0.6 * previous_gap) << dt;  // halves with dt
    }
    previous_gap = gap;
  }
}

TEST(GuaranteedIntegrator, WidthAtTenSecondsIsWithinOnePercentOfTheContinuousPredictor) {
  const Prediction p = guaranteed(examples::motivating_example(), 0.01, 10.0);
  const double exact = continuous_upper(10.0) - continuous_lower(10.0);  // 0.40267
  const double width = p.upper(1000, 0) - p.lower(1000, 0);
  EXPECT_GE(width, exact);
  EXPECT_LE(width, 1.01 * exact);
}

TEST(GuaranteedIntegrator, InputBoundsVaryingInsideAStepAreEnclosed) {
  // x' = -x + d, d in [0, t] (a ramp), x0 = 0: the largest x is x(t) = t - 1 + e^{-t}.
  auto dynamics = UncertainDynamics::polytope(MatrixXd::Constant(1, 1, -1.0), {MatrixXd::Zero(1, 1)});
  LpvSystem system(std::move(dynamics), MatrixXd::Identity(1, 1),
                   InputBounds::piecewise_linear({0.0, 2.0}, {VectorXd::Zero(1), VectorXd::Zero(1)},
                                                 {VectorXd::Zero(1), VectorXd::Constant(1, 2.0)}),
                   Box(VectorXd::Zero(1), VectorXd::Zero(1)));
  const Prediction p = guaranteed(system, 0.5, 2.0);  // coarse steps: 4 of 0.5 s
  for (Eigen::Index k = 0; k < p.steps(); ++k) {
    const double t = p.t(k + 1);
    EXPECT_GE(p.upper(k + 1, 0), t - 1.0 + std::exp(-t)) << t;
    EXPECT_LE(p.lower(k + 1, 0), 0.0);
    EXPECT_GE((*p.tube_upper)(k, 0), t - 1.0 + std::exp(-t)) << t;  // the end of the step
  }
}

TEST(GuaranteedIntegrator, NonMetzlerCentreContainsTheExactFlow) {
  // x' = A0 x, A0 = [[-2, -1], [-1, -2]] (not Metzler; no uncertainty, no input), run by the
  // predictor in its own coordinates through the split A0 = M - N. Exact flow by eigenvectors:
  // x(t) = (x1 + x2)/2 e^{-3t} [1, 1] + (x1 - x2)/2 e^{-t} [1, -1].
  MatrixXd A0(2, 2);
  A0 << -2, -1, -1, -2;
  const auto dynamics = UncertainDynamics::polytope(A0, {MatrixXd::Zero(2, 2)});
  const PolytopicPredictor predictor(dynamics, MatrixXd::Identity(2, 2), InputBounds::zero(2));
  ASSERT_FALSE(predictor.linear_cross().isZero());
  GuaranteedIntegrator integrator(2);
  VectorXd lo(2), hi(2), tube_lo(2), tube_hi(2);
  lo << 0.5, -1.0;
  hi << 1.0, 0.0;
  const double dt = 0.05;
  for (int k = 0; k < 40; ++k) {
    const VectorXd start_lo = lo, start_hi = hi;
    integrator.step_enclosed(predictor, k * dt, dt, lo, hi, tube_lo, tube_hi);
    for (const double x1 : {0.5, 1.0}) {
      for (const double x2 : {-1.0, 0.0}) {
        for (const double s : {0.0, 0.5, 1.0}) {
          const double t = (k + s) * dt;
          const double a = (x1 + x2) / 2 * std::exp(-3 * t), b = (x1 - x2) / 2 * std::exp(-t);
          const VectorXd x = (VectorXd(2) << a + b, a - b).finished();
          EXPECT_TRUE((tube_lo.array() <= x.array()).all() && (x.array() <= tube_hi.array()).all())
              << t;
          if (s == 1.0) {
            EXPECT_TRUE((lo.array() <= x.array()).all() && (x.array() <= hi.array()).all()) << t;
          }
        }
      }
    }
  }
}

TEST(GuaranteedIntegrator, StiffLinearPartIsIntegratedExactlyWhereEulerDiverges) {
  // x' = -1000 x + d, |d| <= 1: the bounds tend to +-1e-3. Euler with dt = 0.01 multiplies the
  // error by 1 - 10 = -9 per step; the guaranteed step uses e^{-1000 dt} and stays bounded.
  auto dynamics = UncertainDynamics::polytope(MatrixXd::Constant(1, 1, -1000.0), {MatrixXd::Zero(1, 1)});
  LpvSystem system(std::move(dynamics), MatrixXd::Identity(1, 1),
                   InputBounds::constant(VectorXd::Constant(1, -1.0), VectorXd::Constant(1, 1.0)),
                   Box(VectorXd::Constant(1, -1.0), VectorXd::Constant(1, 1.0)));
  const Prediction p = guaranteed(system, 0.01, 1.0);
  EXPECT_LE(p.lower(100, 0), -1e-3);
  EXPECT_GE(p.upper(100, 0), 1e-3);
  EXPECT_LT(p.upper(100, 0), 1.1e-3);
  EXPECT_GT(p.lower(100, 0), -1.1e-3);
}

TEST(GuaranteedIntegrator, LongStepsAreSplitUntilTheirTubeIsProven) {
  // The naive predictor has no linear part: a 2 s step of the motivating example cannot be
  // enclosed at once (1.5 x 2 > 1) and is split. The bounds still contain the extremes.
  const Prediction p = guaranteed(examples::motivating_example(), 2.0, 4.0, Method::naive);
  EXPECT_GE(p.upper(1, 0), 0.2 + 0.9 * std::exp(-1.0));
  EXPECT_GE(p.upper(2, 0), 0.2 + 0.9 * std::exp(-2.0));
  EXPECT_LE(p.lower(1, 0), -1.0 / 15.0 + 16.0 / 15.0 * std::exp(-3.0));
  EXPECT_LE((*p.tube_lower)(0, 0), p.lower(1, 0));
  EXPECT_GE((*p.tube_upper)(0, 0), 1.1);
}

TEST(GuaranteedIntegrator, EveryAggregationIsAsTightOnAOneVertexExample) {
  // With one nonzero vertex the sum, the max and Lemma 1 per vertex coincide.
  for (const Aggregation a : {Aggregation::sum, Aggregation::max, Aggregation::max_lemma1}) {
    PredictionOptions o;
    o.aggregation = a;
    o.horizon = 2.0;
    const Prediction p = predict(examples::motivating_example(), o);
    EXPECT_NEAR(p.upper(200, 0), continuous_upper(2.0), 2e-3) << to_string(a);
    EXPECT_NEAR(p.lower(200, 0), continuous_lower(2.0), 2e-3) << to_string(a);
  }
}


TEST(GuaranteedIntegrator, IntegratorsOnTwoThreadsShareTheirPhiAndGiveTheBoundsOfOneAlone) {
  // Phi's enclosures are shared by every integrator of the process: integrators created on two
  // threads at once, over linear parts none has seen (a fresh step length per run), give the
  // bounds of one integrator run alone, bit for bit, and contain the exact flow of
  // NonMetzlerCentreContainsTheExactFlow (same A0, x0 = [1, -1]: a = 0, b = e^{-t}).
  MatrixXd A0(2, 2);
  A0 << -2, -1, -1, -2;
  const auto dynamics = UncertainDynamics::polytope(A0, {MatrixXd::Zero(2, 2)});
  const PolytopicPredictor predictor(dynamics, MatrixXd::Identity(2, 2), InputBounds::zero(2));
  const auto run = [&](double dt) {
    GuaranteedIntegrator integrator(2);
    VectorXd lo(2), hi(2);
    lo << 1.0, -1.0;
    hi << 1.0, -1.0;
    MatrixXd rows(20, 4);
    for (int k = 0; k < 20; ++k) {
      integrator.step(predictor, k * dt, dt, lo, hi);
      rows.row(k) << lo(0), lo(1), hi(0), hi(1);
    }
    return rows;
  };
  for (int trial = 0; trial < 8; ++trial) {
    // Step lengths no run has used (so their Phi is not kept yet). Odd trials: one run alone
    // first (it computes Phi), then two threads that find it kept. Even trials: two threads race
    // to compute and keep it, then one run alone finds it.
    const double dt = 0.01 + 0.001 * trial + 1e-9 * std::rand() / RAND_MAX;
    MatrixXd alone, on_first, on_second;
    if (trial % 2 == 1) alone = run(dt);
    std::thread first([&] { on_first = run(dt); });
    std::thread second([&] { on_second = run(dt); });
    first.join();
    second.join();
    if (trial % 2 == 0) alone = run(dt);
    EXPECT_EQ(on_first, alone);
    EXPECT_EQ(on_second, alone);
    for (int k = 0; k < 20; ++k) {
      const double x = std::exp(-(k + 1) * dt);
      EXPECT_LE(alone(k, 0), x);
      EXPECT_GE(alone(k, 2), x);
      EXPECT_LE(alone(k, 1), -x);
      EXPECT_GE(alone(k, 3), -x);
    }
  }
}

/// The exact bits of a vector (== would take -0.0 for 0.0).
std::vector<std::uint64_t> bits_of(const VectorXd& v) {
  std::vector<std::uint64_t> out(static_cast<std::size_t>(v.size()));
  std::memcpy(out.data(), v.data(), out.size() * sizeof(double));
  return out;
}

/// Matrices with entries scale U(-1, 1) from one seeded generator (the bit-comparison tests).
class RandomMatrices {
 public:
  explicit RandomMatrices(unsigned seed) : rng_(seed) {}
  MatrixXd operator()(Eigen::Index rows, Eigen::Index cols, double scale) {
    MatrixXd m(rows, cols);
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = scale * unit_(rng_);
    return m;
  }

 private:
  std::mt19937 rng_;
  std::uniform_real_distribution<double> unit_{-1.0, 1.0};
};

const Aggregation aggregations[] = {Aggregation::sum, Aggregation::max, Aggregation::max_lemma1};
const double step_lengths[] = {0.01, 0.1, 0.7};  // no split, retries, splits

TEST(GuaranteedIntegrator, TwoStateStepGivesTheBitsOfTheGeneralStep) {
  // Random 2-state predictors of every kind the 2-state step meets: polytopes with 1 to 4
  // vertices and every aggregation, Metzler centres and not (N = 0 and N != 0), constant and
  // time-varying inputs, with and without a model error, the naive predictor; step lengths
  // that need no split, retries, and splits. Both steps, and the 2-state step entered on arrays
  // (detail::PairStepAccess::step_enclosed_2, for any predictor and for a PolytopicPredictor, whose
  // remainder it inlines), must give the same bits everywhere.
  RandomMatrices random_matrix(20261214);
  int compared_steps = 0, throwing_runs = 0;
  for (int trial = 0; trial < 240; ++trial) {
    MatrixXd A0 = random_matrix(2, 2, 1.0);
    A0(0, 0) = -0.3 - std::abs(A0(0, 0));
    A0(1, 1) = -0.3 - std::abs(A0(1, 1));
    if (trial % 2 == 0) A0 = A0.cwiseAbs() - 2.0 * MatrixXd(A0.cwiseAbs().diagonal().asDiagonal());
    const Eigen::Index m = 1 + trial % 2;
    const MatrixXd B = random_matrix(2, m, 1.0);
    InputBounds input = InputBounds::zero(m);
    if (trial % 3 == 0) {
      const VectorXd d = random_matrix(m, 1, 0.2);
      input = InputBounds::constant(d - VectorXd::Constant(m, 0.1), d + VectorXd::Constant(m, 0.1));
    } else {
      std::vector<double> times;
      MatrixXd lower(m, 6), upper(m, 6);
      for (Eigen::Index k = 0; k < 6; ++k) {
        times.push_back(0.5 * static_cast<double>(k));
        const VectorXd d = random_matrix(m, 1, 0.3);
        lower.col(k) = d - VectorXd::Constant(m, 0.05);
        upper.col(k) = d + VectorXd::Constant(m, 0.05);
      }
      input = InputBounds::piecewise_linear_columns(std::move(times), std::move(lower),
                                                    std::move(upper));
    }
    std::unique_ptr<IntervalPredictor> predictor;
    const PolytopicPredictor* polytope = nullptr;  // predictor, when it is one
    if (trial % 8 == 7) {
      const MatrixXd spread = random_matrix(2, 2, 0.1).cwiseAbs();
      predictor =
          std::make_unique<NaivePredictor>(IntervalMatrix{A0 - spread, A0 + spread}, B, input);
    } else {
      std::vector<MatrixXd> vertices;
      for (int v = 0; v <= trial % 4; ++v) vertices.push_back(random_matrix(2, 2, 0.3));
      auto polytopic =
          PolytopicPredictor::from_vertices(A0, vertices, B, input, aggregations[trial % 3]);
      if (trial % 5 == 0)
        polytopic->widen_for_model_error(Eigen::Vector2d(1e-12, 3e-12),
                                         Eigen::Vector2d(1e-14, 0.0));
      polytope = polytopic.get();
      predictor = std::move(polytopic);
    }
    const double dt = step_lengths[(trial / 3) % 3];
    GuaranteedIntegrator known_size(2), general(2), on_arrays(2), on_polytope(2);
    GuaranteedIntegratorTestAccess::use_general_steps(general);
    const int ways = polytope != nullptr ? 4 : 3;
    VectorXd lower[4], upper[4], tube_lower[4], tube_upper[4];
    const VectorXd x0 = random_matrix(2, 1, 2.0);
    for (int i = 0; i < ways; ++i) {
      lower[i] = x0 - VectorXd::Constant(2, 0.1);
      upper[i] = x0 + VectorXd::Constant(2, 0.2);
      tube_lower[i] = tube_upper[i] = VectorXd::Zero(2);
    }
    for (int k = 0; k < 12; ++k) {
      bool threw[4] = {false, false, false, false};
      GuaranteedIntegrator* integrators[2] = {&known_size, &general};
      for (int i = 0; i < ways; ++i) {
        try {
          if (i == 2) {  // the arrays' entry point
            detail::PairStepAccess::step_enclosed_2(on_arrays, *predictor, k * dt, dt,
                                                    lower[i].data(), upper[i].data(),
                                                    tube_lower[i].data(), tube_upper[i].data());
          } else if (i == 3) {  // and a polytope's (the highway runners')
            detail::PairStepAccess::step_enclosed_2(on_polytope, *polytope, k * dt, dt,
                                                    lower[i].data(), upper[i].data(),
                                                    tube_lower[i].data(), tube_upper[i].data());
          } else {
            integrators[i]->step_enclosed(*predictor, k * dt, dt, lower[i], upper[i], tube_lower[i],
                                          tube_upper[i]);
          }
        } catch (const NumericalError&) {
          threw[i] = true;
        }
      }
      ASSERT_EQ(threw[0], threw[1]) << "trial " << trial << ", step " << k;
      ASSERT_EQ(threw[0], threw[2]) << "trial " << trial << ", step " << k;
      if (ways == 4) {
        ASSERT_EQ(threw[0], threw[3]) << "trial " << trial << ", step " << k;
      }
      if (threw[0]) {
        ++throwing_runs;
        break;
      }
      for (int i = 1; i < ways; ++i) {  // the general step, the arrays' entry points
        ASSERT_EQ(bits_of(lower[0]), bits_of(lower[i])) << trial << " " << k << " " << i;
        ASSERT_EQ(bits_of(upper[0]), bits_of(upper[i])) << trial << " " << k << " " << i;
        ASSERT_EQ(bits_of(tube_lower[0]), bits_of(tube_lower[i])) << trial << " " << k << " " << i;
        ASSERT_EQ(bits_of(tube_upper[0]), bits_of(tube_upper[i])) << trial << " " << k << " " << i;
      }
      ++compared_steps;
    }
  }
  EXPECT_GT(compared_steps, 2000);  // most runs are compared to the end
  EXPECT_LT(throwing_runs, 60);
}

TEST(GuaranteedIntegrator, SizedStepsGiveTheBitsOfTheGeneralStep) {
  // n = 3 to 8 run a step compiled for their size (issue 23's cost): random predictors (polytopes
  // with 1 to 3 vertices and every aggregation, Metzler centres and not, inputs, a model error,
  // the naive predictor), steps that need no split, retries and splits; the same bits as the
  // step for any n, and the same failures.
  RandomMatrices random_matrix(20261221);
  int compared_steps = 0;
  for (int trial = 0; trial < 144; ++trial) {
    const Eigen::Index n = 3 + trial % 6;
    MatrixXd A0 = random_matrix(n, n, 1.0 / static_cast<double>(n));
    for (Eigen::Index i = 0; i < n; ++i) A0(i, i) = -0.5 - std::abs(A0(i, i));
    if (trial % 2 == 0) A0 = A0.cwiseAbs() - 2.0 * MatrixXd(A0.cwiseAbs().diagonal().asDiagonal());
    const MatrixXd B = random_matrix(n, 1, 1.0);
    const VectorXd d = random_matrix(1, 1, 0.2);
    const InputBounds input =
        InputBounds::constant(d - VectorXd::Constant(1, 0.1), d + VectorXd::Constant(1, 0.1));
    std::unique_ptr<IntervalPredictor> predictor;
    if (trial % 7 == 6) {
      const MatrixXd spread = random_matrix(n, n, 0.05).cwiseAbs();
      predictor =
          std::make_unique<NaivePredictor>(IntervalMatrix{A0 - spread, A0 + spread}, B, input);
    } else {
      std::vector<MatrixXd> vertices;
      for (int v = 0; v <= trial % 3; ++v) vertices.push_back(random_matrix(n, n, 0.2));
      auto polytopic =
          PolytopicPredictor::from_vertices(A0, vertices, B, input, aggregations[(trial / 6) % 3]);
      if (trial % 5 == 0)
        polytopic->widen_for_model_error(VectorXd::Constant(n, 2e-12),
                                         VectorXd::Constant(n, 1e-14));
      predictor = std::move(polytopic);
    }
    const double dt = step_lengths[(trial / 18) % 3];
    GuaranteedIntegrator sized(n), general(n);
    GuaranteedIntegratorTestAccess::use_general_steps(general);
    const VectorXd x0 = random_matrix(n, 1, 2.0);
    VectorXd lower[2], upper[2], tube_lower[2], tube_upper[2];
    for (int i = 0; i < 2; ++i) {
      lower[i] = x0 - VectorXd::Constant(n, 0.1);
      upper[i] = x0 + VectorXd::Constant(n, 0.2);
      tube_lower[i] = tube_upper[i] = VectorXd::Zero(n);
    }
    GuaranteedIntegrator* integrators[2] = {&sized, &general};
    for (int k = 0; k < 12; ++k) {
      bool threw[2] = {false, false};
      for (int i = 0; i < 2; ++i) {
        try {
          integrators[i]->step_enclosed(*predictor, k * dt, dt, lower[i], upper[i], tube_lower[i],
                                        tube_upper[i]);
        } catch (const NumericalError&) {
          threw[i] = true;
        }
      }
      ASSERT_EQ(threw[0], threw[1]) << "trial " << trial << ", step " << k;
      if (threw[0]) break;
      ASSERT_EQ(bits_of(lower[0]), bits_of(lower[1])) << trial << " " << k;
      ASSERT_EQ(bits_of(upper[0]), bits_of(upper[1])) << trial << " " << k;
      ASSERT_EQ(bits_of(tube_lower[0]), bits_of(tube_lower[1])) << trial << " " << k;
      ASSERT_EQ(bits_of(tube_upper[0]), bits_of(tube_upper[1])) << trial << " " << k;
      ++compared_steps;
    }
  }
  EXPECT_GT(compared_steps, 1200);  // most runs are compared to the end
}

}  // namespace
}  // namespace lpvbox
