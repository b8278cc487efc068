// predict(): the paper's numbers, closed forms, and containment of exact trajectories.

#include <lpvbox/errors.hpp>
#include <lpvbox/examples.hpp>
#include <lpvbox/prediction.hpp>

#include <Eigen/LU>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <random>

namespace lpvbox {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::ContainsRegex;
using testing::ThrowsMessage;

PredictionOptions euler(Method method, double dt, double horizon) {
  PredictionOptions o;
  o.method = method;
  o.integrator = IntegratorKind::euler;
  o.dt = dt;
  o.horizon = horizon;
  return o;
}

/// The paper's scalar predictors for the motivating example, written out from the text
/// (Section III-B and "motivating, continue"), iterated with explicit Euler.
std::pair<double, double> scalar_reference(bool novel, double t_end) {
  const double th_lo = 0.5, th_hi = 1.5, d_lo = -0.1, d_hi = 0.1, dt = 0.01;
  const auto pos = [](double v) { return std::max(v, 0.0); };
  const auto neg = [](double v) { return std::max(-v, 0.0); };
  double lo = 1.0, hi = 1.1;
  for (int k = 0; k < static_cast<int>(std::lround(t_end / dt)); ++k) {
    double rl = 0.0, ru = 0.0;
    if (novel) {
      rl = -th_hi * lo - (th_hi - th_lo) * neg(lo) + d_lo;
      ru = -th_hi * hi + (th_hi - th_lo) * pos(hi) + d_hi;
    } else {
      rl = -th_hi * pos(hi) + th_lo * neg(hi) + d_lo;
      ru = -th_lo * pos(lo) + th_hi * neg(lo) + d_hi;
    }
    lo += dt * rl;
    hi += dt * ru;
  }
  return {lo, hi};
}

TEST(Prediction, MotivatingExampleReproducesThePublishedNumbers) {
  const LpvSystem system = examples::motivating_example();
  const Prediction novel = predict(system, euler(Method::novel, 0.01, 10.0));
  const Prediction naive = predict(system, euler(Method::naive, 0.01, 10.0));
  ASSERT_EQ(novel.t.size(), 1001);
  EXPECT_DOUBLE_EQ(novel.t(100), 1.0);
  const Eigen::Index k1 = novel.index_at(1.0), k10 = novel.index_at(10.0);
  EXPECT_EQ(k1, 100);
  EXPECT_EQ(k10, 1000);
  // Published in the issue, computed outside this project.
  EXPECT_NEAR(novel.lower(k1, 0), 0.168650, 5e-7);
  EXPECT_NEAR(novel.upper(k1, 0), 0.745193, 5e-7);
  EXPECT_NEAR(novel.lower(k10, 0), -0.196662, 5e-7);
  EXPECT_NEAR(novel.upper(k10, 0), 0.205989, 5e-7);
  EXPECT_NEAR(naive.lower(k1, 0), -0.677791, 5e-7);
  EXPECT_NEAR(naive.upper(k1, 0), 1.235477, 5e-7);
  EXPECT_NEAR(naive.upper(k10, 0), 6.75e5, 0.01e5);
  EXPECT_NEAR(naive.lower(k10, 0), -6.75e5, 0.01e5);
  // And the paper's scalar equations written out independently agree to rounding.
  for (const double t : {1.0, 2.0, 5.0, 10.0}) {
    const auto [lo, hi] = scalar_reference(true, t);
    EXPECT_NEAR(novel.lower(novel.index_at(t), 0), lo, 1e-12);
    EXPECT_NEAR(novel.upper(novel.index_at(t), 0), hi, 1e-12);
    const auto [nlo, nhi] = scalar_reference(false, t);
    EXPECT_NEAR(naive.lower(naive.index_at(t), 0), nlo, 1e-9 * std::abs(nlo));
    EXPECT_NEAR(naive.upper(naive.index_at(t), 0), nhi, 1e-9 * std::abs(nhi));
  }
  EXPECT_EQ(novel.transform->method, TransformMethod::identity);
  EXPECT_FALSE(naive.transform.has_value());
}

TEST(Prediction, NovelConvergesToTheClosedFormOfTheContinuousTimePredictor) {
  // With x_hi >= 0: dx_hi/dt = -0.5 x_hi + 0.1, so x_hi(t) = 0.2 + 0.9 e^{-t/2}.
  // While x_lo >= 0: dx_lo/dt = -1.5 x_lo - 0.1, so x_lo(t) = -1/15 + (16/15) e^{-1.5 t}.
  // Euler's error is O(dt): 1e-5 s steps match to about 1e-5 (x_lo stays >= 0 up to t = 1).
  const Prediction p = predict(examples::motivating_example(), euler(Method::novel, 1e-5, 1.0));
  const Eigen::Index k = p.index_at(1.0);
  EXPECT_NEAR(p.upper(k, 0), 0.2 + 0.9 * std::exp(-0.5), 1e-5);
  EXPECT_NEAR(p.lower(k, 0), -1.0 / 15.0 + 16.0 / 15.0 * std::exp(-1.5), 1e-5);
}

TEST(Prediction, IntervalAndPolytopeFormsOfTheMotivatingExampleAgree) {
  const LpvSystem polytope = examples::motivating_example();
  LpvSystem interval(UncertainDynamics::interval(MatrixXd::Constant(1, 1, -1.5),
                                                 MatrixXd::Constant(1, 1, -0.5)),
                     polytope.B(), polytope.input(), polytope.x0());
  for (const Method m : {Method::novel, Method::naive}) {
    const Prediction a = predict(polytope, euler(m, 0.01, 5.0));
    const Prediction b = predict(interval, euler(m, 0.01, 5.0));
    EXPECT_EQ(a.lower, b.lower);
    EXPECT_EQ(a.upper, b.upper);
  }
}

TEST(Prediction, CentreShiftsTheDynamics) {
  // dx/dt = A (x - c) + d: the bounds of x are those of the c = 0 system shifted by c when the
  // initial box is shifted too.
  const LpvSystem base = examples::motivating_example();
  const VectorXd c = VectorXd::Constant(1, 3.0);
  const LpvSystem shifted(base.dynamics(), base.B(), base.input(),
                          Box(base.x0().lower + c, base.x0().upper + c), c);
  for (const Method m : {Method::novel, Method::naive}) {
    const Prediction a = predict(base, euler(m, 0.01, 3.0));
    const Prediction b = predict(shifted, euler(m, 0.01, 3.0));
    EXPECT_TRUE(b.lower.isApprox((a.lower.array() + 3.0).matrix(), 1e-12));
    EXPECT_TRUE(b.upper.isApprox((a.upper.array() + 3.0).matrix(), 1e-12));
  }
}

TEST(Prediction, KnownTimeVaryingInputFollowsTheClosedForm) {
  // dx/dt = -x + d with d(t) = t known exactly (zero-width bounds), x(0) = 0:
  // x(t) = t - 1 + e^{-t}.
  const auto dynamics = UncertainDynamics::polytope(-MatrixXd::Ones(1, 1), {MatrixXd::Zero(1, 1)});
  const auto input = InputBounds::piecewise_linear({0.0, 10.0}, {VectorXd::Zero(1), VectorXd::Constant(1, 10.0)},
                                                   {VectorXd::Zero(1), VectorXd::Constant(1, 10.0)});
  const LpvSystem s(dynamics, {}, input, Box(VectorXd::Zero(1), VectorXd::Zero(1)));
  const Prediction p = predict(s, euler(Method::novel, 1e-4, 2.0));
  const Eigen::Index k = p.index_at(2.0);
  EXPECT_NEAR(p.lower(k, 0), 1.0 + std::exp(-2.0), 1e-4);
  EXPECT_NEAR(p.upper(k, 0), 1.0 + std::exp(-2.0), 1e-4);
}

TEST(Prediction, RejectsBadOptions) {
  const LpvSystem s = examples::motivating_example();
  EXPECT_THAT([&] { predict(s, euler(Method::novel, 0.0, 1.0)); },
              ThrowsMessage<InputError>(ContainsRegex("dt: expected a number > 0, got 0")));
  EXPECT_THAT([&] { predict(s, euler(Method::novel, 0.01, -1.0)); },
              ThrowsMessage<InputError>(ContainsRegex("horizon: expected a number > 0")));
  EXPECT_THAT([&] { predict(s, euler(Method::novel, 1e-12, 1e3)); },
              ThrowsMessage<InputError>(ContainsRegex("expected at most .* steps")));
  EXPECT_EQ(step_count(1.0, 0.1), 10);   // 1.0 / 0.1 is 9.999999999999998 in binary
  EXPECT_EQ(step_count(1.05, 0.1), 11);  // a partial last step is completed
}

TEST(Prediction, DivergingBoundsNameTheLibraryParameters) {
  // An unstable model over a long horizon: the bounds overflow (explicit Euler stops at the
  // first non-finite box), and the message names the options of the library (the command line
  // maps them to its flags).
  const MatrixXd A0 = MatrixXd::Constant(1, 1, 20.0);
  const LpvSystem s(UncertainDynamics::polytope(A0, {MatrixXd::Constant(1, 1, 1.0)}),
                    MatrixXd::Identity(1, 1), InputBounds::zero(1),
                    Box(VectorXd::Constant(1, 1.0), VectorXd::Constant(1, 2.0)));
  for (const Method method : {Method::naive, Method::novel}) {
    EXPECT_THAT([&] { predict(s, euler(method, 0.1, 400.0)); },
                ThrowsMessage<NumericalError>(
                    testing::AllOf(testing::HasSubstr("overflowed to infinity"),
                                   testing::HasSubstr("shorten PredictionOptions::horizon"),
                                   testing::Not(testing::HasSubstr("--")))));
  }
}

// ---------------------------------------------------------------------------------------------
// Containment of exact trajectories: piecewise-constant admissible theta (polytope vertices)
// and d (box corners or inside), each piece stepped with the matrix exponential.

struct RandomSystem {
  LpvSystem system;
  std::vector<MatrixXd> vertex_matrices;  // A0 + Delta A_i
};

MatrixXd random_matrix(std::mt19937& rng, Eigen::Index r, Eigen::Index c, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  MatrixXd m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m(i) = u(rng);
  return m;
}

/// kind 0: Metzler A0; 1: non-Metzler with real eigenvalues; 2: complex eigenvalues.
RandomSystem random_system(std::mt19937& rng, int kind, Eigen::Index n) {
  MatrixXd A0;
  if (kind == 0) {
    A0 = random_matrix(rng, n, n, 1.0).cwiseAbs();
    A0.diagonal().array() -= static_cast<double>(n) + 1.0;
  } else {
    MatrixXd core = MatrixXd::Zero(n, n);
    std::uniform_real_distribution<double> eig(-3.0, -0.5), rot(0.1, 0.4);
    for (Eigen::Index i = 0; i < n; ++i) core(i, i) = eig(rng);
    if (kind == 2) {
      for (Eigen::Index i = 0; i + 1 < n; i += 2) {
        const double a = core(i, i), b = rot(rng) * std::abs(a);
        core(i + 1, i + 1) = a;
        core(i, i + 1) = b;
        core(i + 1, i) = -b;
      }
    }
    const MatrixXd S = MatrixXd::Identity(n, n) + random_matrix(rng, n, n, 0.4);
    A0 = S * core * S.inverse();
  }
  std::vector<MatrixXd> delta;
  for (int v = 0; v < 3; ++v) delta.push_back(random_matrix(rng, n, n, 0.15));
  const Eigen::Index m = 1 + n / 2;
  const MatrixXd B = random_matrix(rng, n, m, 1.0);
  const VectorXd d_lo = random_matrix(rng, m, 1, 0.2), d_hi = d_lo + random_matrix(rng, m, 1, 0.2).cwiseAbs();
  const VectorXd x_lo = random_matrix(rng, n, 1, 1.0), x_hi = x_lo + random_matrix(rng, n, 1, 0.3).cwiseAbs();
  const VectorXd c = random_matrix(rng, n, 1, 2.0);
  RandomSystem out{LpvSystem(UncertainDynamics::polytope(A0, delta), B,
                             InputBounds::constant(d_lo, d_hi), Box(x_lo, x_hi), c),
                   {}};
  for (const auto& dA : delta) out.vertex_matrices.push_back(A0 + dA);
  return out;
}

/// The largest violation of the bounds at the grid times by exact trajectories, relative to
/// the scale of the bounds.
double worst_violation(const RandomSystem& rs, const Prediction& p, std::mt19937& rng, int runs) {
  const LpvSystem& s = rs.system;
  const Eigen::Index n = s.state_dimension(), m = s.input_dimension();
  const double dt = p.dt;
  std::uniform_int_distribution<std::size_t> vertex(0, rs.vertex_matrices.size() - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> piece(5, 60);
  double worst = 0.0;
  const double scale = 1.0 + std::max(p.lower.cwiseAbs().maxCoeff(), p.upper.cwiseAbs().maxCoeff());
  for (int run = 0; run < runs; ++run) {
    VectorXd z(n);  // x - c
    for (Eigen::Index i = 0; i < n; ++i) {
      const double w = run % 3 == 0 ? (unit(rng) < 0.5 ? 0.0 : 1.0) : unit(rng);
      z(i) = s.x0().lower(i) + w * (s.x0().upper(i) - s.x0().lower(i)) - s.center()(i);
    }
    Eigen::Index k = 0;
    while (k < p.steps()) {
      const Eigen::Index len = std::min<Eigen::Index>(piece(rng), p.steps() - k);
      const MatrixXd& A = rs.vertex_matrices[vertex(rng)];
      VectorXd d(m);
      const Box bounds = s.input().at(0.0);
      for (Eigen::Index j = 0; j < m; ++j) {
        const double w = run % 2 == 0 ? (unit(rng) < 0.5 ? 0.0 : 1.0) : unit(rng);
        d(j) = bounds.lower(j) + w * (bounds.upper(j) - bounds.lower(j));
      }
      // One grid step of dz/dt = A z + B d, exactly: expm([[A, B d], [0, 0]] dt).
      MatrixXd augmented = MatrixXd::Zero(n + 1, n + 1);
      augmented.topLeftCorner(n, n) = A * dt;
      augmented.topRightCorner(n, 1) = s.B() * d * dt;
      const MatrixXd step = augmented.exp();
      for (Eigen::Index j = 0; j < len; ++j, ++k) {
        z = step.topLeftCorner(n, n) * z + step.topRightCorner(n, 1);
        const VectorXd x = z + s.center();
        const VectorXd below = p.lower.row(k + 1).transpose() - x;
        const VectorXd above = x - p.upper.row(k + 1).transpose();
        worst = std::max({worst, below.maxCoeff() / scale, above.maxCoeff() / scale});
      }
    }
  }
  return worst;
}

class RandomContainment : public testing::TestWithParam<int> {};

TEST_P(RandomContainment, EulerBoundsContainExactTrajectoriesUpToTheDiscretisationError) {
  // Explicit Euler is not sound (spec/cli.md): its error is O(dt). With dt = 1e-3 the
  // continuous-time predictor is matched to about 1e-3 relative, so a violation larger than
  // 10 dt would mean a wrong predictor (a forgotten S^-1 B, corners instead of Lemma 1, ...).
  const int kind = GetParam();
  std::mt19937 rng(1234U + static_cast<unsigned>(kind));
  int transformed = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const Eigen::Index n = 1 + trial % 6;
    if (kind == 2 && n < 2) continue;
    const RandomSystem rs = random_system(rng, kind, n);
    for (const Method method : {Method::novel, Method::naive}) {
      const Prediction p = predict(rs.system, euler(method, 1e-3, 1.5));
      EXPECT_LE(worst_violation(rs, p, rng, 12), 10 * p.dt)
          << "kind " << kind << ", n = " << n << ", method " << to_string(method);
      if (p.transform && p.transform->method != TransformMethod::identity) ++transformed;
    }
  }
  if (kind > 0) {
    EXPECT_GT(transformed, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(MetzlerRealComplex, RandomContainment, testing::Values(0, 1, 2));

TEST(Prediction, TransformedInitialBoxContainsTheModelsInitialBox) {
  // Lane keeping at 20 m/s (eigenvalues -2.5 +- 1.44i): the real Jordan basis is not
  // orthogonal, so mapping the box to z and back by Lemma 1 can only widen it.
  MatrixXd A0(2, 2);
  A0 << 0, 20, -0.416, -5;
  const LpvSystem s(UncertainDynamics::polytope(A0, {MatrixXd::Zero(2, 2)}), {},
                    InputBounds::zero(2), Box(Eigen::Vector2d(-0.5, -0.02), Eigen::Vector2d(0.5, 0.03)));
  const Prediction p = predict(s, euler(Method::novel, 0.01, 0.1));
  ASSERT_EQ(p.transform->method, TransformMethod::real_jordan);
  EXPECT_TRUE((p.lower.row(0).transpose().array() <= s.x0().lower.array() + 1e-12).all());
  EXPECT_TRUE((p.upper.row(0).transpose().array() >= s.x0().upper.array() - 1e-12).all());
  EXPECT_GT((p.upper.row(0) - p.lower.row(0)).sum(), (s.x0().upper - s.x0().lower).sum());
}


TEST(PredictionCache, CachesShareTheTransformsChosenInTheProcess) {
  // choose_metzler_transform is a function of A0 and the options: a second cache (as another
  // call or thread owns) gets the object the first one chose, and other options another one.
  MatrixXd A0(2, 2);
  A0 << -1.0, 2.0, -3.0, -1.5;  // complex eigenvalues, not Metzler
  PredictionCache first, second;
  const auto a = first.metzler_transform(A0);
  const auto b = second.metzler_transform(A0);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_TRUE(a->changes_coordinates());
  TransformOptions other;
  other.tolerance = 1e-7;
  EXPECT_NE(second.metzler_transform(A0, other).get(), a.get());
  // The shared transform is the one chosen afresh, entry by entry.
  const MetzlerTransform fresh = choose_metzler_transform(A0);
  EXPECT_EQ(fresh.S, a->S);
  EXPECT_EQ(fresh.S_inverse, a->S_inverse);
}
}  // namespace
}  // namespace lpvbox
