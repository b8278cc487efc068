// The LMIs of Theorem 1: the sign convention of xi = [X; X+; -X-; delta] checked numerically
// against V-dot along the real predictor, the N != 0 (split) linear part, and the re-check.
#include <lpvbox/certificate/theorem1_certificate.hpp>
#include <lpvbox/certificate/theorem1_lmi.hpp>
#include <lpvbox/examples.hpp>
#include <lpvbox/model/input_bounds.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>

#include <random>

namespace lpvbox {
namespace {

Eigen::VectorXd positive(const Eigen::VectorXd& v) { return v.cwiseMax(0.0); }
Eigen::VectorXd negative(const Eigen::VectorXd& v) { return (-v).cwiseMax(0.0); }

/// The predictor's vector field on X = [lower; upper] with zero input, from PolytopicPredictor
/// itself (not from theorem1_matrices).
Eigen::VectorXd predictor_field(const PolytopicPredictor& predictor, const Eigen::VectorXd& X) {
  const Eigen::Index n = predictor.dimension();
  Eigen::VectorXd lower_rate(n), upper_rate(n);
  predictor.derivative(0.0, X.head(n), X.tail(n), lower_rate, upper_rate);
  Eigen::VectorXd rate(2 * n);
  rate << lower_rate, upper_rate;
  return rate;
}

/// V(X) = X'PX + X'Z+X+ - X'Z-X- of the proof, and its derivative along dX/dt = f:
/// the gradient is 2(PX + Z+ X+ - Z- X-) (a.e.; x_i x_i^+ = (x_i^+)^2, x_i x_i^- = -(x_i^-)^2).
double lyapunov_rate(const Theorem1Certificate& c, const Eigen::VectorXd& X,
                     const Eigen::VectorXd& f) {
  const Eigen::VectorXd gradient = 2.0 * (c.P.cwiseProduct(X) + c.Z_plus.cwiseProduct(positive(X)) -
                                          c.Z_minus.cwiseProduct(negative(X)));
  return gradient.dot(f);
}

UncertainDynamics random_dynamics(std::mt19937& rng, Eigen::Index n, bool metzler) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd A0 = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return u(rng); });
  if (metzler) A0 = A0.cwiseAbs();
  A0.diagonal().array() -= 3.0;
  std::vector<Eigen::MatrixXd> vertices;
  for (int i = 0; i < 2; ++i)
    vertices.push_back(0.2 * Eigen::MatrixXd::NullaryExpr(n, n, [&] { return u(rng); }));
  return UncertainDynamics::polytope(A0, vertices);
}

Theorem1Matrices matrices_of(const PolytopicPredictor& p, const UncertainDynamics& d) {
  return theorem1_matrices(p.metzler_part(), p.remainder(), d.delta_plus(), d.delta_minus());
}

TEST(Theorem1Matrices, MatchThePredictorVectorFieldIncludingTheSplit) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (const bool metzler : {true, false}) {
    const UncertainDynamics d = random_dynamics(rng, 3, metzler);
    const PolytopicPredictor predictor(d, Eigen::MatrixXd::Identity(3, 3), InputBounds::zero(3));
    EXPECT_EQ(predictor.remainder().isZero(), metzler);
    const Theorem1Matrices m = matrices_of(predictor, d);
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd X = Eigen::VectorXd::NullaryExpr(6, [&] { return g(rng); });
      // dX/dt = A X + R+ X+ - R- X- (proof of Theorem 1), A = [[M, -N], [-N, M]].
      const Eigen::VectorXd f = m.linear * X + m.R_plus * positive(X) - m.R_minus * negative(X);
      EXPECT_LT((f - predictor_field(predictor, X)).norm(), 1e-12);
    }
  }
}

TEST(Theorem1Matrices, SplitLinearPartHasMinusNOffDiagonal) {
  Eigen::MatrixXd M(2, 2), N(2, 2), Z = Eigen::MatrixXd::Zero(2, 2);
  M << -3, 1, 0, -3;
  N << 0, 0, 1, 0;
  const Theorem1Matrices m = theorem1_matrices(M, N, Z, Z);
  EXPECT_TRUE(m.linear.topLeftCorner(2, 2).isApprox(M));
  EXPECT_TRUE(m.linear.bottomRightCorner(2, 2).isApprox(M));
  EXPECT_TRUE(m.linear.topRightCorner(2, 2).isApprox(-N));
  EXPECT_TRUE(m.linear.bottomLeftCorner(2, 2).isApprox(-N));
}

// For every certificate (even a random one): V-dot = xi' Upsilon xi - X'QX - X+'Q+X+
// - X-'Q-X- - 2 X'Psi+X+ + 2 X'Psi-X- + delta' Gamma delta, with xi = [X; X+; -X-; delta].
TEST(Upsilon, QuadraticFormIsTheLyapunovDerivativeWithXiSignConvention) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  for (const bool metzler : {true, false}) {
    const UncertainDynamics d = random_dynamics(rng, 2, metzler);
    const PolytopicPredictor predictor(d, Eigen::MatrixXd::Identity(2, 2), InputBounds::zero(2));
    const Theorem1Matrices m = matrices_of(predictor, d);
    Theorem1Certificate c = Theorem1Certificate::zero(4);
    for (std::size_t k = 0; k < Theorem1Certificate::matrix_count; ++k)
      c.diagonal(k) = Eigen::VectorXd::NullaryExpr(4, [&] { return g(rng); });
    const Eigen::MatrixXd U = upsilon(m, c);
    ASSERT_TRUE(U.isApprox(U.transpose()));
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd X = Eigen::VectorXd::NullaryExpr(4, [&] { return g(rng); });
      const Eigen::VectorXd delta = Eigen::VectorXd::NullaryExpr(4, [&] { return g(rng); });
      const Eigen::VectorXd Xp = positive(X), Xm = negative(X);
      Eigen::VectorXd xi(16);
      xi << X, Xp, -Xm, delta;
      const double v_dot = lyapunov_rate(c, X, predictor_field(predictor, X) + delta);
      const double predicted =
          xi.dot(U * xi) - X.dot(c.Q.cwiseProduct(X)) - Xp.dot(c.Q_plus.cwiseProduct(Xp)) -
          Xm.dot(c.Q_minus.cwiseProduct(Xm)) - 2.0 * X.dot(c.Psi_plus.cwiseProduct(Xp)) +
          2.0 * X.dot(c.Psi_minus.cwiseProduct(Xm)) + delta.dot(c.Gamma.cwiseProduct(delta));
      EXPECT_NEAR(v_dot, predicted, 1e-9 * (1.0 + std::abs(v_dot)));
    }
  }
}

// The proof's claim for a returned certificate: V-dot <= -X' Omega X + delta' Gamma delta,
// Omega = Q + min(Q+, Q-) + 2 min(Psi+, Psi-) > 0, and V > 0.
TEST(Upsilon, CertificateGivesTheDissipationInequalityOfTheProof) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  const LpvSystem system = examples::motivating_example();
  const CertificationResult result = certify(system);
  ASSERT_TRUE(result.feasible) << result.diagnosis;
  const Theorem1Certificate& c = *result.certificate;
  const PolytopicPredictor predictor(system.dynamics(), system.B(), InputBounds::zero(1));
  const Eigen::VectorXd omega =
      c.Q + c.Q_plus.cwiseMin(c.Q_minus) + 2.0 * c.Psi_plus.cwiseMin(c.Psi_minus);
  ASSERT_GT(omega.minCoeff(), 0.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::VectorXd X = Eigen::VectorXd::NullaryExpr(2, [&] { return g(rng); });
    const Eigen::VectorXd delta = Eigen::VectorXd::NullaryExpr(2, [&] { return 0.3 * g(rng); });
    const double v = X.dot(c.P.cwiseProduct(X)) + X.dot(c.Z_plus.cwiseProduct(positive(X))) -
                     X.dot(c.Z_minus.cwiseProduct(negative(X)));
    EXPECT_GT(v, 0.0);
    const double v_dot = lyapunov_rate(c, X, predictor_field(predictor, X) + delta);
    EXPECT_LE(v_dot,
              -X.dot(omega.cwiseProduct(X)) + delta.dot(c.Gamma.cwiseProduct(delta)) + 1e-12);
  }
}

TEST(CheckCertificate, TamperedCertificateIsRejected) {
  const CertificationResult result = certify(examples::motivating_example());
  ASSERT_TRUE(result.feasible) << result.diagnosis;
  ASSERT_TRUE(check_certificate(result.matrices, *result.certificate).passes());

  Theorem1Certificate gamma_negative = *result.certificate;
  gamma_negative.Gamma(0) = -0.5;  // breaks Gamma > 0 (and Upsilon's last block stays <= 0)
  EXPECT_FALSE(check_certificate(result.matrices, gamma_negative).passes());
  EXPECT_LT(check_certificate(result.matrices, gamma_negative).min_positivity, 0.0);

  Theorem1Certificate q_large = *result.certificate;
  q_large.Q(1) += 10.0;  // keeps the strict rows, breaks Upsilon <= 0
  const CertificateCheck check = check_certificate(result.matrices, q_large);
  EXPECT_GT(check.max_eig_upsilon, 0.0);
  EXPECT_FALSE(check.passes());

  Theorem1Certificate wrong_size = *result.certificate;
  wrong_size.P.resize(1);
  EXPECT_FALSE(check_certificate(result.matrices, wrong_size).passes());

  Theorem1Certificate not_finite = *result.certificate;
  not_finite.Psi(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(check_certificate(result.matrices, not_finite).passes());
}

// The symmetry X -> -JX that lets theorem1_sdp search symmetric certificates only: the mirror
// of any certificate has the same Upsilon spectrum and the same strict rows, up to order.
TEST(Mirrored, PreservesUpsilonSpectrumAndStrictRows) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (const bool metzler : {true, false}) {
    const UncertainDynamics d = random_dynamics(rng, 3, metzler);
    const PolytopicPredictor predictor(d, Eigen::MatrixXd::Identity(3, 3), InputBounds::zero(3));
    const Theorem1Matrices m = matrices_of(predictor, d);
    Theorem1Certificate c = Theorem1Certificate::zero(6);
    for (std::size_t k = 0; k < Theorem1Certificate::matrix_count; ++k)
      c.diagonal(k) = Eigen::VectorXd::NullaryExpr(6, [&] { return g(rng); });
    const Theorem1Certificate c2 = mirrored(c);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> e1(upsilon(m, c)), e2(upsilon(m, c2));
    EXPECT_LT((e1.eigenvalues() - e2.eigenvalues()).norm(), 1e-10);
    Eigen::VectorXd r1 = strict_rows(c), r2 = strict_rows(c2);
    std::sort(r1.begin(), r1.end());
    std::sort(r2.begin(), r2.end());
    EXPECT_LT((r1 - r2).norm(), 1e-12);
    const Theorem1Certificate twice = mirrored(c2);
    for (std::size_t k = 0; k < Theorem1Certificate::matrix_count; ++k)
      EXPECT_EQ(twice.diagonal(k), c.diagonal(k));
  }
}

TEST(Mirrored, CertifyReturnsASymmetricCertificate) {
  const CertificationResult result = certify(examples::motivating_example());
  ASSERT_TRUE(result.feasible);
  const Theorem1Certificate mirror = mirrored(*result.certificate);
  for (std::size_t k = 0; k < Theorem1Certificate::matrix_count; ++k)
    EXPECT_EQ(mirror.diagonal(k), result.certificate->diagonal(k)) << Theorem1Certificate::names[k];
}

TEST(StrictRows, ExpandTheMinimaIntoAllSignCombinations) {
  Theorem1Certificate c = Theorem1Certificate::zero(1);
  c.P(0) = 1.0;
  c.Z_plus(0) = -0.5;
  c.Z_minus(0) = 2.0;
  c.Gamma(0) = 3.0;
  c.Q(0) = 1.0;
  c.Q_plus(0) = -0.25;
  c.Q_minus(0) = 0.5;
  c.Psi_plus(0) = 0.1;
  c.Psi_minus(0) = -0.3;
  const Eigen::VectorXd r = strict_rows(c);
  ASSERT_EQ(r.size(), 7);
  // P + min(Z+, Z-) = 0.5; Gamma = 3; Q + min(Q+,Q-) + 2 min(Psi+,Psi-) = 1 - 0.25 - 0.6 = 0.15.
  EXPECT_DOUBLE_EQ(r.minCoeff(), 0.15);
  EXPECT_DOUBLE_EQ(std::min(r(0), r(1)), 0.5);
  EXPECT_DOUBLE_EQ(r(2), 3.0);
}

}  // namespace
}  // namespace lpvbox
