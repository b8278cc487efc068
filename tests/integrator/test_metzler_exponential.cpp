#include <lpvbox/errors.hpp>
#include <lpvbox/integrator/metzler_exponential.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace lpvbox {
namespace {

using Eigen::MatrixXd;

/// Checks lower <= exact <= upper entrywise and that the enclosure is tight (relative width).
void expect_encloses(const MatrixXd& lower, const MatrixXd& upper, const MatrixXd& exact,
                     double relative_width = 1e-11) {
  ASSERT_EQ(lower.rows(), exact.rows());
  for (Eigen::Index i = 0; i < exact.rows(); ++i) {
    for (Eigen::Index j = 0; j < exact.cols(); ++j) {
      // exact is itself a double computed with libm: allow it one part in 1e15.
      const double slack = 1e-15 * std::abs(exact(i, j));
      EXPECT_LE(lower(i, j), exact(i, j) + slack) << i << "," << j;
      EXPECT_GE(upper(i, j), exact(i, j) - slack) << i << "," << j;
      EXPECT_GE(lower(i, j), 0.0);
      EXPECT_LE(upper(i, j) - lower(i, j), relative_width * std::abs(exact(i, j)) + 1e-20)
          << i << "," << j;
    }
  }
}

TEST(MetzlerExponential, ScalarDecayHasTheClosedForm) {
  for (const double a : {0.5, 1.5, 40.0}) {
    for (const double h : {1e-3, 0.01, 0.5, 3.0}) {
      const auto e = enclose_metzler_exponential(MatrixXd::Constant(1, 1, -a), h, h);
      expect_encloses(e.exp_lower, e.exp_upper, MatrixXd::Constant(1, 1, std::exp(-a * h)));
      // Phi(h) = (1 - e^{-ah}) / a.
      expect_encloses(e.phi_lower, e.phi_upper,
                      MatrixXd::Constant(1, 1, -std::expm1(-a * h) / a));
    }
  }
}

TEST(MetzlerExponential, ZeroMatrixGivesTheIdentityAndhI) {
  const auto e = enclose_metzler_exponential(MatrixXd::Zero(3, 3), 0.25, 0.25);
  expect_encloses(e.exp_lower, e.exp_upper, MatrixXd::Identity(3, 3));
  // Off-diagonal entries of h I are 0: only a tiny absolute width is allowed there.
  EXPECT_TRUE(((e.phi_lower - 0.25 * MatrixXd::Identity(3, 3)).array().abs() < 1e-14).all());
  EXPECT_TRUE(((e.phi_upper - 0.25 * MatrixXd::Identity(3, 3)).array().abs() < 1e-14).all());
}

TEST(MetzlerExponential, SymmetricTwoByTwoByEigenvectors) {
  // J = [[-2, 1], [1, -2]]: eigenvalues -1 ([1, 1]) and -3 ([1, -1]).
  MatrixXd J(2, 2);
  J << -2, 1, 1, -2;
  const double h = 0.3;
  const double p = std::exp(-h), q = std::exp(-3 * h);
  MatrixXd exp(2, 2), phi(2, 2);
  exp << (p + q) / 2, (p - q) / 2, (p - q) / 2, (p + q) / 2;
  const double ip = 1 - p, iq = (1 - q) / 3;
  phi << (ip + iq) / 2, (ip - iq) / 2, (ip - iq) / 2, (ip + iq) / 2;
  const auto e = enclose_metzler_exponential(J, h, h);
  expect_encloses(e.exp_lower, e.exp_upper, exp);
  expect_encloses(e.phi_lower, e.phi_upper, phi);
}

TEST(MetzlerExponential, UnstableAndNilpotentParts) {
  // J = [[1, 1], [0, 1]]: e^{Jh} = e^h [[1, h], [0, 1]], Phi = [[e^h - 1, h e^h - e^h + 1], [0, e^h - 1]].
  MatrixXd J(2, 2);
  J << 1, 1, 0, 1;
  const double h = 0.7, eh = std::exp(h);
  MatrixXd exp(2, 2), phi(2, 2);
  exp << eh, h * eh, 0, eh;
  phi << eh - 1, h * eh - eh + 1, 0, eh - 1;
  const auto e = enclose_metzler_exponential(J, h, h);
  expect_encloses(e.exp_lower, e.exp_upper, exp);
  expect_encloses(e.phi_lower, e.phi_upper, phi);
}

TEST(MetzlerExponential, RangeOfStepLengthsEnclosesBothEnds) {
  const auto e = enclose_metzler_exponential(MatrixXd::Constant(1, 1, -2.0), 0.1, 0.2);
  EXPECT_LE(e.phi_lower(0, 0), -std::expm1(-0.2) / 2);
  EXPECT_GE(e.phi_upper(0, 0), -std::expm1(-0.4) / 2);
  EXPECT_LE(e.exp_lower(0, 0), std::exp(-0.4));
  EXPECT_GE(e.exp_upper(0, 0), std::exp(-0.2));
}

TEST(MetzlerExponential, RejectsANonMetzlerMatrixAsAnInternalError) {
  MatrixXd J(2, 2);
  J << -1, -1, 0, -1;
  EXPECT_THROW(enclose_metzler_exponential(J, 0.1, 0.1), InternalError);
}

}  // namespace
}  // namespace lpvbox
