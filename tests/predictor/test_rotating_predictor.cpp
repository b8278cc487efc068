// The polytopic predictor in rotating coordinates (issue 18): its remainder bounds against the
// exact time-varying vertex and input terms, and the constant bound of the certificate.

#include <lpvbox/predictor/rotating_predictor.hpp>

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <vector>

namespace lpvbox {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LongVector = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

/// Two pairs (a1 +- i b1 on 0-1, a2 +- i b2 on 2-3): the frame and its centre D + Omega.
struct TwoPairs {
  RotatingFrame frame;
  MatrixXd centre;
};

TwoPairs two_pairs(double a1, double b1, double a2, double b2) {
  TwoPairs s{RotatingFrame(4, {{0, 2, a1, b1}, {2, 2, a2, b2}}), MatrixXd::Zero(4, 4)};
  s.centre = s.frame.real_parts() + s.frame.generator();
  return s;
}

/// R(t) in long double.
LongMatrix rotation(const RotatingFrame& frame, long double t) {
  LongMatrix R = LongMatrix::Zero(frame.dimension(), frame.dimension());
  for (const RotatingBlock& b : frame.blocks()) {
    if (b.size == 1) {
      R(b.first, b.first) = 1;
      continue;
    }
    const long double c = std::cos(b.frequency * t), s = std::sin(b.frequency * t);
    R(b.first, b.first) = c;
    R(b.first, b.first + 1) = s;
    R(b.first + 1, b.first) = -s;
    R(b.first + 1, b.first + 1) = c;
  }
  return R;
}

double draw(double lo, double hi) {
  return *rc::gen::map(rc::gen::inRange(0, 1000001), [=](int k) { return lo + (hi - lo) * 1e-6 * k; });
}

// For t in the step, a convex combination of the vertices, w in the box and d in the input
// box, R^T (sum_i lambda_i Delta A_i) R w + R^T B d lies within the remainder bounds (every
// aggregation; the exact value in long double).
RC_GTEST_PROP(RotatingPredictor, RemainderBoundsContainTheTurnedVertexAndInputTerms, ()) {
  const TwoPairs s = two_pairs(-0.5, draw(0.5, 12.0), -1.0, draw(0.5, 12.0));
  std::vector<MatrixXd> vertices;
  const int count = *rc::gen::inRange(1, 5);
  for (int v = 0; v < count; ++v) {
    MatrixXd V(4, 4);
    for (Eigen::Index i = 0; i < 16; ++i) V(i) = draw(-0.2, 0.2);
    vertices.push_back(V);
  }
  MatrixXd B(4, 2);
  for (Eigen::Index i = 0; i < 8; ++i) B(i) = draw(-1.0, 1.0);
  const VectorXd d_lo = (VectorXd(2) << -0.3, 0.1).finished(), d_hi = (VectorXd(2) << 0.2, 0.4).finished();
  const Aggregation aggregation =
      *rc::gen::element(Aggregation::sum, Aggregation::max, Aggregation::max_lemma1);
  const RotatingPredictor predictor(UncertainDynamics::polytope(s.centre, vertices), B,
                                    InputBounds::constant(d_lo, d_hi), s.frame, aggregation);
  VectorXd lo(4), hi(4);
  for (Eigen::Index i = 0; i < 4; ++i) {
    lo(i) = draw(-2.0, 1.0);
    hi(i) = lo(i) + draw(0.0, 1.0);
  }
  const double t0 = draw(0.0, 50.0), t1 = t0 + draw(0.0, 0.05);
  VectorXd rl(4), ru(4);
  predictor.remainder_bounds(t0, t1, lo, hi, rl, ru);
  for (int sample = 0; sample < 20; ++sample) {
    const long double t = t0 + (static_cast<long double>(t1) - t0) * draw(0.0, 1.0);
    const LongMatrix R = rotation(s.frame, t);
    LongVector lambda(count);
    for (int v = 0; v < count; ++v) lambda(v) = draw(1e-3, 1.0);  // (never all zero)
    lambda /= lambda.sum();
    LongMatrix Delta = LongMatrix::Zero(4, 4);
    for (int v = 0; v < count; ++v) Delta += lambda(v) * vertices[static_cast<std::size_t>(v)].cast<long double>();
    LongVector w(4), d(2);
    for (Eigen::Index i = 0; i < 4; ++i) w(i) = lo(i) + (static_cast<long double>(hi(i)) - lo(i)) * draw(0.0, 1.0);
    for (Eigen::Index i = 0; i < 2; ++i) d(i) = d_lo(i) + (static_cast<long double>(d_hi(i)) - d_lo(i)) * draw(0.0, 1.0);
    const LongVector value = R.transpose() * Delta * R * w + R.transpose() * B.cast<long double>() * d;
    for (Eigen::Index i = 0; i < 4; ++i) {
      RC_ASSERT(value(i) >= rl(i));
      RC_ASSERT(value(i) <= ru(i));
    }
  }
}

// The interval form: every matrix of the box [centre - radius, centre + radius], turned.
RC_GTEST_PROP(RotatingPredictor, RemainderBoundsContainEveryTurnedMatrixOfAnIntervalForm, ()) {
  const TwoPairs s = two_pairs(-0.8, draw(0.5, 12.0), -0.6, draw(0.5, 12.0));
  MatrixXd below(4, 4), above(4, 4);
  for (Eigen::Index i = 0; i < 16; ++i) {
    below(i) = draw(0.0, 0.1);
    above(i) = draw(0.0, 0.1);
  }
  const RotatingPredictor predictor(UncertainDynamics::interval(s.centre - below, s.centre + above, s.centre),
                                    MatrixXd::Zero(4, 1), InputBounds::zero(1), s.frame);
  VectorXd lo(4), hi(4), rl(4), ru(4);
  for (Eigen::Index i = 0; i < 4; ++i) {
    lo(i) = draw(-1.0, 1.0);
    hi(i) = lo(i) + draw(0.0, 1.0);
  }
  const double t0 = draw(0.0, 20.0), t1 = t0 + draw(0.0, 0.05);
  predictor.remainder_bounds(t0, t1, lo, hi, rl, ru);
  for (int sample = 0; sample < 20; ++sample) {
    const LongMatrix R = rotation(s.frame, t0 + (static_cast<long double>(t1) - t0) * draw(0.0, 1.0));
    LongMatrix Delta(4, 4);
    LongVector w(4);
    for (Eigen::Index i = 0; i < 16; ++i) Delta(i) = -below(i) + (below(i) + above(i)) * static_cast<long double>(draw(0.0, 1.0));
    for (Eigen::Index i = 0; i < 4; ++i) w(i) = lo(i) + (static_cast<long double>(hi(i)) - lo(i)) * draw(0.0, 1.0);
    const LongVector value = R.transpose() * Delta * R * w;
    for (Eigen::Index i = 0; i < 4; ++i) {
      RC_ASSERT(value(i) >= rl(i));
      RC_ASSERT(value(i) <= ru(i));
    }
  }
}

// The certificate's constant bound: |R(t)^T Delta A_i R(t)| <= vertex_magnitude() at all t.
RC_GTEST_PROP(RotatingPredictor, VertexMagnitudeBoundsTheTurnedVerticesAtEveryTime, ()) {
  const TwoPairs s = two_pairs(-0.5, draw(0.5, 5.0), -1.0, *rc::gen::element(1.0, 2.0, 3.5));
  MatrixXd V(4, 4);
  for (Eigen::Index i = 0; i < 16; ++i) V(i) = draw(-1.0, 1.0);
  const RotatingPredictor predictor(UncertainDynamics::polytope(s.centre, {V, -V}), MatrixXd::Zero(4, 1),
                                    InputBounds::zero(1), s.frame);
  const MatrixXd K = predictor.vertex_magnitude();
  for (int sample = 0; sample < 50; ++sample) {
    const LongMatrix R = rotation(s.frame, draw(0.0, 100.0));
    const LongMatrix G = (R.transpose() * V.cast<long double>() * R).cwiseAbs();
    for (Eigen::Index i = 0; i < 16; ++i) RC_ASSERT(G(i) <= static_cast<long double>(K(i)));
  }
}

TEST(RotatingPredictor, VertexMagnitudeOfAConformalBlockIsItsModulus) {
  // V = [[0.3, 0.4], [-0.4, 0.3]] on one pair commutes with R: R^T V R = V at every t, so the
  // bound is |V| itself; a pure reflection part [[c, d], [d, -c]] turns, bound |(c, d)| = 0.5.
  const RotatingFrame frame(2, {{0, 2, -1.0, 2.0}});
  const MatrixXd centre = frame.real_parts() + frame.generator();
  MatrixXd conformal(2, 2), reflection(2, 2);
  conformal << 0.3, 0.4, -0.4, 0.3;
  reflection << 0.3, 0.4, 0.4, -0.3;
  const RotatingPredictor a(UncertainDynamics::polytope(centre, {conformal}), MatrixXd::Zero(2, 1),
                            InputBounds::zero(1), frame);
  const RotatingPredictor b(UncertainDynamics::polytope(centre, {reflection}), MatrixXd::Zero(2, 1),
                            InputBounds::zero(1), frame);
  EXPECT_TRUE(a.vertex_magnitude().isApprox(conformal.cwiseAbs(), 1e-14));
  EXPECT_TRUE(b.vertex_magnitude().isApprox(MatrixXd::Constant(2, 2, 0.5), 1e-14));
}

TEST(RotatingPredictor, LinearPartIsTheDiagonalOfRealParts) {
  const TwoPairs s = two_pairs(-0.5, 3.0, -1.5, 7.0);
  const RotatingPredictor p(UncertainDynamics::polytope(s.centre, {MatrixXd::Zero(4, 4)}),
                            MatrixXd::Identity(4, 4), InputBounds::zero(4), s.frame);
  EXPECT_EQ(p.linear_metzler(), s.frame.real_parts());
  EXPECT_TRUE((p.linear_cross().array() == 0.0).all());
  // No uncertainty and no input: the remainder is rounding-sized.
  VectorXd lo = VectorXd::Constant(4, -1.0), hi = VectorXd::Constant(4, 2.0), rl(4), ru(4);
  p.remainder_bounds(1.0, 1.01, lo, hi, rl, ru);
  EXPECT_LT(std::max(-rl.minCoeff(), ru.maxCoeff()), 1e-12);
}

}  // namespace
}  // namespace lpvbox
