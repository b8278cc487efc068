// certify(): the values of issue 3, derived independently of this code (the paper, the issue's
// cvxopt run, and the necessary conditions in closed form), random systems, and threads.
#include <lpvbox/certificate/certification_diagnosis.hpp>
#include <lpvbox/certificate/certification_writer.hpp>
#include <lpvbox/certificate/theorem1_certificate.hpp>
#include <lpvbox/examples.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <random>
#include <thread>

namespace lpvbox {
namespace {

using ::testing::HasSubstr;

LpvSystem scalar_system(double a0, double delta) {
  Eigen::MatrixXd A0(1, 1), dA(1, 1);
  A0 << a0;
  dA << delta;
  return LpvSystem(
      UncertainDynamics::polytope(A0, {dA}), Eigen::MatrixXd::Identity(1, 1),
      InputBounds::constant(Eigen::VectorXd::Constant(1, -0.1), Eigen::VectorXd::Constant(1, 0.1)),
      {Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, 1.1)});
}

LpvSystem system_of(const Eigen::MatrixXd& A0, const std::vector<Eigen::MatrixXd>& vertices) {
  const Eigen::Index n = A0.rows();
  return LpvSystem(
      UncertainDynamics::polytope(A0, vertices), Eigen::MatrixXd::Identity(n, n),
      InputBounds::constant(Eigen::VectorXd::Constant(n, -0.1), Eigen::VectorXd::Constant(n, 0.1)),
      {Eigen::VectorXd::Constant(n, -1.0), Eigen::VectorXd::Constant(n, 1.0)});
}

// The paper: "all conditions of Theorem 1 are verified"; the issue's cvxopt run of the same
// normalised SDP: optimal margin about 0.077.
TEST(Certify, MotivatingExampleIsCertifiedWithTheIssueMargin) {
  const CertificationResult result = certify(examples::motivating_example());
  ASSERT_TRUE(result.feasible) << result.diagnosis;
  ASSERT_TRUE(result.margin.has_value());
  EXPECT_NEAR(*result.margin, 0.077, 1e-3);
  EXPECT_TRUE(result.diagnosis.empty());
  ASSERT_TRUE(result.check.has_value());
  EXPECT_LT(result.check->max_eig_upsilon, 0.0);
  EXPECT_GT(result.check->min_positivity, 0.0);
  EXPECT_NEAR(result.check->min_positivity, *result.margin, 1e-5);
  EXPECT_THAT(result.solver, HasSubstr("CSDP"));
  EXPECT_EQ(result.transform.method, TransformMethod::identity);
}

// Scalar: on [-z, z] the predictor is dz/dt = (A0 + dA) z, so A0 + dA >= 0 rules out a
// certificate (A0 = -0.5, -0.95); A0 = -1.05 leaves a symmetric mode -0.05.
TEST(Certify, ScalarSystemsFollowTheSymmetricMode) {
  const CertificationResult half = certify(scalar_system(-0.5, 1.0));
  EXPECT_FALSE(half.feasible);
  EXPECT_THAT(half.diagnosis, HasSubstr("symmetric mode"));
  const CertificationResult stable = certify(scalar_system(-1.05, 1.0));
  EXPECT_TRUE(stable.feasible) << stable.diagnosis;
  EXPECT_GT(*stable.margin, 1e-6);
  const CertificationResult unstable = certify(scalar_system(-0.95, 1.0));
  EXPECT_FALSE(unstable.feasible);
  EXPECT_THAT(unstable.diagnosis, HasSubstr("symmetric mode"));
  EXPECT_FALSE(unstable.certificate.has_value() && unstable.margin.value_or(1.0) > 1e-6);
}

TEST(Certify, StableMetzler3x3WithSmallVerticesIsCertified) {
  Eigen::MatrixXd A0(3, 3), d1(3, 3), d2(3, 3);
  A0 << -2.0, 0.5, 0.2, 0.3, -1.5, 0.4, 0.1, 0.2, -1.8;
  d1 << 0.1, -0.05, 0.0, 0.0, 0.1, 0.05, -0.05, 0.0, 0.1;
  d2 = -d1;
  const CertificationResult result = certify(system_of(A0, {d1, d2}));
  EXPECT_TRUE(result.feasible) << result.diagnosis;
  EXPECT_EQ(result.certificate->P.size(), 6);
}

TEST(Certify, NotHurwitzCentreIsDiagnosed) {
  const CertificationResult result = certify(scalar_system(0.2, 0.1));
  EXPECT_FALSE(result.feasible);
  EXPECT_THAT(result.diagnosis, HasSubstr("A0 is not Hurwitz"));
}

// The vehicle model of the paper: A(theta) [1, 1, 0, 0]' = 0 for every theta.
TEST(Certify, CommonZeroEigenvalueIsDiagnosed) {
  Eigen::MatrixXd A0(4, 4), d1(4, 4), d2(4, 4);
  A0 << -1, 1, 0.5, 0, 1, -1, 0, 0.5, 0, 0, -2, 0.3, 0, 0, 0.3, -2;
  d1 << -0.5, 0.5, 0, 0, 0.5, -0.5, 0, 0, 0, 0, 0.1, 0, 0, 0, 0, 0.1;
  d2 = -d1;
  const CertificationResult result = certify(system_of(A0, {d1, d2}));
  EXPECT_FALSE(result.feasible);
  EXPECT_THAT(result.diagnosis, HasSubstr("eigenvalue 0"));
  EXPECT_THAT(result.diagnosis, HasSubstr("[1, 1, 0, 0]"));
}

// Complex eigenvalues a +- ib: whatever coordinates are chosen, N != 0 and the symmetric mode
// is a + |b| (docs/architecture.md).
TEST(Certify, ComplexEigenvaluesUseTheSplitLinearPart) {
  Eigen::MatrixXd A0(2, 2), d1(2, 2);
  A0 << -3.0, 1.0, -1.0, -3.0;  // -3 +- i: a + |b| = -2
  d1 << 0.1, 0.0, 0.0, 0.1;
  const CertificationResult stable = certify(system_of(A0, {d1, -d1}));
  EXPECT_TRUE(stable.feasible) << stable.diagnosis;
  EXPECT_FALSE(stable.transform.is_metzler());
  // The off-diagonal blocks of the linear part are -N, not 0.
  EXPECT_FALSE(stable.matrices.linear.topRightCorner(2, 2).isZero());
  EXPECT_TRUE(stable.matrices.linear.topRightCorner(2, 2).isApprox(-stable.transform.remainder));

  A0 << -1.0, 2.0, -2.0, -1.0;  // -1 +- 2i: Hurwitz, but a + |b| = 1 > 0
  CertifyOptions static_only;
  static_only.transform.time_varying = false;
  const CertificationResult split_unstable = certify(system_of(A0, {0.0 * d1}), static_only);
  EXPECT_FALSE(split_unstable.feasible);
  EXPECT_THAT(split_unstable.diagnosis, HasSubstr("symmetric mode"));
}

TEST(Certify, RotatingCoordinatesCertifyThroughTheDominatingPredictor) {
  // -1 +- 2i with vertices +-0.1 I: in rotating coordinates D = -I and, as 0.1 I commutes with
  // the rotation, K = 0.1 I (by hand); the dominating predictor's symmetric mode D + 2K = -0.8 I.
  Eigen::MatrixXd A0(2, 2), d1(2, 2);
  A0 << -1.0, 2.0, -2.0, -1.0;
  d1 << 0.1, 0.0, 0.0, 0.1;
  const CertificationResult rotating = certify(system_of(A0, {d1, -d1}));
  EXPECT_EQ(rotating.transform.method, TransformMethod::rotating);
  EXPECT_TRUE(rotating.feasible) << rotating.diagnosis;
  EXPECT_TRUE(rotating.matrices.linear.topRightCorner(2, 2).isZero());  // D is Metzler: N = 0
  // Vertices +-0.6 I: K = 0.6 I, D + 2K = 0.2 I is unstable; the diagnosis says so, in the
  // rotating coordinates.
  const CertificationResult too_wide = certify(system_of(A0, {6.0 * d1, -6.0 * d1}));
  EXPECT_FALSE(too_wide.feasible);
  EXPECT_THAT(too_wide.diagnosis, HasSubstr("rotating coordinates"));
  EXPECT_THAT(too_wide.diagnosis, HasSubstr("0.2"));
}

// Random systems: certified exactly when no necessary condition fails, up to the SDP being
// only sufficient (so: an obstruction always means no certificate, and small perturbations of a
// strongly stable Metzler centre are always certified).
TEST(Certify, RandomSystemsAgreeWithTheDiagnosis) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 12; ++trial) {
    const Eigen::Index n = 2 + trial % 3;
    Eigen::MatrixXd A0 = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return u(rng); });
    // Gershgorin: diagonal below -(row sum) - 0.5 makes the Metzler A0 Hurwitz with room.
    const bool stable = trial % 2 == 0;
    for (Eigen::Index i = 0; i < n; ++i)
      A0(i, i) = stable ? -(A0.row(i).sum() + 0.5) : A0.row(i).sum() + 0.5;
    Eigen::MatrixXd d1 = 0.05 * Eigen::MatrixXd::NullaryExpr(n, n, [&] { return u(rng) - 0.5; });
    const CertificationResult result = certify(system_of(A0, {d1, -d1}));
    if (stable) {
      EXPECT_TRUE(result.feasible) << "trial " << trial << ": " << result.diagnosis;
    } else {
      EXPECT_FALSE(result.feasible) << "trial " << trial;
      EXPECT_THAT(result.diagnosis, HasSubstr("A0 is not Hurwitz")) << "trial " << trial;
    }
    // An obstruction is a proof of the opposite: never together with a certificate.
    const UncertainDynamics dynamics = UncertainDynamics::polytope(A0, {d1, -d1});
    const auto obstruction = find_obstruction(dynamics, dynamics, result.transform);
    EXPECT_EQ(obstruction.has_value(), !stable) << "trial " << trial;
  }
}

// CSDP is not reentrant: certify() serialises it. Two threads at once must both succeed and
// agree with a sequential run.
TEST(Certify, TwoThreadsCertifyingAtOnce) {
  const LpvSystem a = examples::motivating_example();
  const LpvSystem b = scalar_system(-1.05, 1.0);
  const double margin_a = *certify(a).margin, margin_b = *certify(b).margin;
  CertificationResult ra, rb;
  for (int round = 0; round < 5; ++round) {
    std::thread ta([&] { ra = certify(a); });
    std::thread tb([&] { rb = certify(b); });
    ta.join();
    tb.join();
    ASSERT_TRUE(ra.feasible && rb.feasible);
    EXPECT_DOUBLE_EQ(*ra.margin, margin_a);
    EXPECT_DOUBLE_EQ(*rb.margin, margin_b);
  }
}

TEST(CertificationJson, HasTheKeysOfTheSpec) {
  const auto feasible =
      nlohmann::json::parse(certification_to_json(certify(examples::motivating_example())));
  EXPECT_TRUE(feasible.at("feasible").get<bool>());
  EXPECT_THAT(feasible.at("solver").get<std::string>(), HasSubstr("CSDP"));
  EXPECT_TRUE(feasible.at("margin").is_number());
  for (const auto name : Theorem1Certificate::names)
    EXPECT_EQ(feasible.at("certificate").at(std::string(name)).size(), 2u) << name;
  EXPECT_LT(feasible.at("check").at("max_eig_upsilon").get<double>(), 0.0);
  EXPECT_GT(feasible.at("check").at("min_positivity").get<double>(), 0.0);
  EXPECT_FALSE(feasible.contains("diagnosis"));

  const auto infeasible =
      nlohmann::json::parse(certification_to_json(certify(scalar_system(-0.5, 1.0))));
  EXPECT_FALSE(infeasible.at("feasible").get<bool>());
  EXPECT_FALSE(infeasible.contains("certificate"));
  EXPECT_THAT(infeasible.at("diagnosis").get<std::string>(), HasSubstr("symmetric mode"));
}

}  // namespace
}  // namespace lpvbox
