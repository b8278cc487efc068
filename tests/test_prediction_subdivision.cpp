// The subdivision method (Method::subdivision, src/prediction_subdivision.cpp): exact
// trajectories of the motivating example with constant theta lie in the bounds, split = 1 is the
// naive method, refining never loosens, and the run cap. Expected values come from closed forms
// or from loops written out here, never from the code.

#include <lpvbox/errors.hpp>
#include <lpvbox/examples.hpp>
#include <lpvbox/model/uncertain_dynamics.hpp>
#include <lpvbox/prediction.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace lpvbox {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::ContainsRegex;
using testing::ThrowsMessage;

PredictionOptions subdivision(int split, IntegratorKind integrator, double horizon, double dt = 0.01) {
  PredictionOptions o;
  o.method = Method::subdivision;
  o.integrator = integrator;
  o.split = split;
  o.dt = dt;
  o.horizon = horizon;
  return o;
}

/// The motivating example's exact solution for constant theta and d (dx/dt = -theta x + d).
double exact(double theta, double d, double x0, double t) {
  return d / theta + (x0 - d / theta) * std::exp(-theta * t);
}

// ---------------------------------------------------------------------------------------------
// Prediction on the motivating example.

TEST(Subdivision, ContainsExactTrajectoriesForConstantTheta) {
  const LpvSystem system = examples::motivating_example();
  for (const int split : {1, 2, 3, 4, 8}) {
    const Prediction p = predict(system, subdivision(split, IntegratorKind::guaranteed, 3.0));
    ASSERT_EQ(p.method, Method::subdivision);
    ASSERT_TRUE(p.tube_lower && p.tube_upper);
    int checked = 0;
    for (const double theta : {0.5, 0.6, 0.75, 1.0, 1.2, 1.25, 1.5})
      for (const double d : {-0.1, -0.03, 0.0, 0.1})
        for (const double x0 : {1.0, 1.02, 1.05, 1.1}) {
          // tol: the rounding of exp() here (x(0) = x0 is the bound itself at k = 0).
          const double tol = 1e-14;
          for (Eigen::Index k = 0; k <= p.steps(); ++k) {
            const double x = exact(theta, d, x0, p.t(k));
            ASSERT_LE(p.lower(k, 0), x + tol) << "split " << split << " k " << k;
            ASSERT_GE(p.upper(k, 0), x - tol) << "split " << split << " k " << k;
            if (k == p.steps()) break;
            for (const double f : {0.0, 0.3, 0.7, 1.0}) {  // inside the step: the tube
              const double xt = exact(theta, d, x0, p.t(k) + f * p.dt);
              ASSERT_LE((*p.tube_lower)(k, 0), xt + tol);
              ASSERT_GE((*p.tube_upper)(k, 0), xt - tol);
            }
            ++checked;
          }
        }
    EXPECT_EQ(checked, 7 * 4 * 4 * 300);
  }
}

/// The naive predictor on theta in [a, b], x(0) in [l, u], d in [-0.1, 0.1], written out
/// independently: Lemma 1's product bounds as the corners of a x, explicit Euler.
void naive_reference(double a, double b, double l, double u, int steps, double dt,
                     std::vector<double>& lower, std::vector<double>& upper) {
  lower.assign(1, l);
  upper.assign(1, u);
  for (int k = 0; k < steps; ++k) {
    const double c[4] = {-a * l, -a * u, -b * l, -b * u};
    const double lo = *std::min_element(c, c + 4) - 0.1, hi = *std::max_element(c, c + 4) + 0.1;
    l += dt * lo;
    u += dt * hi;
    lower.push_back(l);
    upper.push_back(u);
  }
}

TEST(Subdivision, EulerIsTheHullOfTheNaiveRunsOverTheGrid) {
  const LpvSystem system = examples::motivating_example();
  for (const int s : {1, 2, 5}) {
    const Prediction p = predict(system, subdivision(s, IntegratorKind::euler, 2.0));
    EXPECT_FALSE(p.tube_lower.has_value());
    std::vector<double> lo(201, 1e300), hi(201, -1e300), l, u;
    for (int i = 0; i < s; ++i)      // theta in [0.5 + i/s, 0.5 + (i+1)/s]
      for (int j = 0; j < s; ++j) {  // x(0) in [1 + 0.1 j/s, 1 + 0.1 (j+1)/s]
        naive_reference(0.5 + static_cast<double>(i) / s, 0.5 + (i + 1.0) / s,
                        1.0 + 0.1 * j / s, 1.0 + 0.1 * (j + 1.0) / s, 200, 0.01, l, u);
        for (int k = 0; k <= 200; ++k) {
          lo[static_cast<std::size_t>(k)] = std::min(lo[static_cast<std::size_t>(k)], l[static_cast<std::size_t>(k)]);
          hi[static_cast<std::size_t>(k)] = std::max(hi[static_cast<std::size_t>(k)], u[static_cast<std::size_t>(k)]);
        }
      }
    ASSERT_EQ(p.steps(), 200);
    for (int k = 0; k <= 200; ++k) {
      const double l_ref = lo[static_cast<std::size_t>(k)], u_ref = hi[static_cast<std::size_t>(k)];
      EXPECT_NEAR(p.lower(k, 0), l_ref, 1e-12 * (1.0 + std::abs(l_ref))) << "split " << s << " k " << k;
      EXPECT_NEAR(p.upper(k, 0), u_ref, 1e-12 * (1.0 + std::abs(u_ref))) << "split " << s << " k " << k;
    }
  }
}

TEST(Subdivision, SplitOneIsTheNaiveMethodExactly) {
  const LpvSystem system = examples::motivating_example();
  for (const auto integrator : {IntegratorKind::guaranteed, IntegratorKind::euler}) {
    PredictionOptions naive = subdivision(1, integrator, 5.0);
    naive.method = Method::naive;
    const Prediction a = predict(system, subdivision(1, integrator, 5.0));
    const Prediction b = predict(system, naive);
    EXPECT_EQ(a.lower, b.lower);
    EXPECT_EQ(a.upper, b.upper);
    ASSERT_EQ(a.tube_lower.has_value(), b.tube_lower.has_value());
    if (a.tube_lower) {
      EXPECT_EQ(*a.tube_lower, *b.tube_lower);
      EXPECT_EQ(*a.tube_upper, *b.tube_upper);
    }
  }
}

TEST(Subdivision, RefiningNeverLoosensAndShrinksTheWidthAtOneSecond) {
  const LpvSystem system = examples::motivating_example();
  for (const auto integrator : {IntegratorKind::guaranteed, IntegratorKind::euler}) {
    const Prediction one = predict(system, subdivision(1, integrator, 5.0));
    const Eigen::Index k1 = one.index_at(1.0);
    ASSERT_EQ(k1, 100);
    double previous_width = one.upper(k1, 0) - one.lower(k1, 0);
    for (const int s : {2, 4, 8}) {  // nested grids
      const Prediction p = predict(system, subdivision(s, integrator, 5.0));
      for (Eigen::Index k = 0; k <= p.steps(); ++k) {
        ASSERT_GE(p.lower(k, 0), one.lower(k, 0)) << "split " << s << " k " << k;
        ASSERT_LE(p.upper(k, 0), one.upper(k, 0)) << "split " << s << " k " << k;
      }
      const double width = p.upper(k1, 0) - p.lower(k1, 0);
      EXPECT_LT(width, previous_width) << "split " << s;
      previous_width = width;
    }
    // Still far wider at t = 1 s than the exact reachable interval: theta = 1.5, d = -0.1 from 1
    // to theta = 0.5, d = 0.1 from 1.1.
    const double reachable = exact(0.5, 0.1, 1.1, 1.0) - exact(1.5, -0.1, 1.0, 1.0);
    EXPECT_GT(previous_width, reachable);
  }
}

TEST(Subdivision, NoSplitBeatsTheNaivePredictorAtAPointTheta) {
  // Each cell's run contains the naive predictor of a single theta and x0 in the cell
  // (inclusion monotonicity). For A = -theta, eq. (IP_direct) is dx_lo/dt = -theta x_hi + d_lo,
  // dx_hi/dt = -theta x_lo + d_hi: centre x0 e^{-theta t}, width (0.2/theta)(e^{theta t} - 1),
  // which grows for every theta. So even split -> infinity diverges (the input interval is not
  // split), and the hull over sampled theta, x0 is a lower bound of the width for any split.
  const LpvSystem system = examples::motivating_example();
  for (const int s : {2, 8}) {
    const Prediction p = predict(system, subdivision(s, IntegratorKind::guaranteed, 5.0));
    for (const double t : {1.0, 2.0, 5.0}) {
      double hi = -1e300, lo = 1e300;
      for (int i = 0; i <= 100; ++i)
        for (const double x0 : {1.0, 1.1}) {
          const double theta = 0.5 + i / 100.0;
          const double centre = x0 * std::exp(-theta * t);
          const double half = 0.1 / theta * (std::exp(theta * t) - 1.0);
          hi = std::max(hi, centre + half);
          lo = std::min(lo, centre - half);
        }
      const Eigen::Index k = p.index_at(t);
      EXPECT_GE(p.upper(k, 0) - p.lower(k, 0), (hi - lo) * (1.0 - 1e-12)) << "split " << s << " t " << t;
    }
  }
}

TEST(Subdivision, RejectsSplitBelowOneAndTooManyRuns) {
  const LpvSystem system = examples::motivating_example();
  EXPECT_THAT([&] { predict(system, subdivision(0, IntegratorKind::euler, 1.0)); },
              ThrowsMessage<InputError>(
                  ContainsRegex("^PredictionOptions::split: expected an integer >= 1, got 0$")));
  EXPECT_THAT([&] { predict(system, subdivision(-3, IntegratorKind::euler, 1.0)); },
              ThrowsMessage<InputError>(
                  ContainsRegex("^PredictionOptions::split: expected an integer >= 1, got -3$")));
  // 3 x 3 interval matrix, all uncertain, and 3 uncertain states: 4^9 x 4^3 runs.
  LpvSystem big(UncertainDynamics::interval(MatrixXd::Constant(3, 3, -1.0), MatrixXd::Zero(3, 3)),
                MatrixXd{}, InputBounds::constant(VectorXd::Zero(3), VectorXd::Zero(3)),
                Box(VectorXd::Zero(3), VectorXd::Ones(3)));
  EXPECT_THAT([&] { predict(big, subdivision(4, IntegratorKind::euler, 1.0)); },
              ThrowsMessage<InputError>(ContainsRegex(
                  "^PredictionOptions::split: expected at most 100000 naive-predictor runs .*got "
                  "16777216 = 262144 x 4\\^3 for split 4 with 9 uncertain parameter coordinates "
                  "and 3 uncertain initial states; lower PredictionOptions::split")));
  // split 2 is 2^12 = 4096 runs: allowed.
  EXPECT_NO_THROW(predict(big, subdivision(2, IntegratorKind::euler, 0.05)));
}

TEST(Subdivision, CentreAndIntervalFormAgreeWithThePolytopeForm) {
  // The motivating example in interval form, shifted by a centre: the same cells (one
  // parameter), so the same bounds up to the cells' rounding, shifted.
  const LpvSystem polytope = examples::motivating_example();
  LpvSystem shifted(UncertainDynamics::interval(MatrixXd::Constant(1, 1, -1.5), MatrixXd::Constant(1, 1, -0.5)),
                    MatrixXd::Identity(1, 1),
                    InputBounds::constant(VectorXd::Constant(1, -0.1), VectorXd::Constant(1, 0.1)),
                    Box(VectorXd::Constant(1, 3.0), VectorXd::Constant(1, 3.1)), VectorXd::Constant(1, 2.0));
  for (const int s : {1, 3}) {
    const Prediction a = predict(polytope, subdivision(s, IntegratorKind::euler, 2.0));
    const Prediction b = predict(shifted, subdivision(s, IntegratorKind::euler, 2.0));
    for (Eigen::Index k = 0; k <= a.steps(); ++k) {
      EXPECT_NEAR(b.lower(k, 0) - 2.0, a.lower(k, 0), 1e-12);
      EXPECT_NEAR(b.upper(k, 0) - 2.0, a.upper(k, 0), 1e-12);
    }
  }
}

}  // namespace
}  // namespace lpvbox
