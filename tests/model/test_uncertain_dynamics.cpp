#include <lpvbox/errors.hpp>
#include <lpvbox/model/uncertain_dynamics.hpp>

#include <gmock/gmock.h>
#include <Eigen/LU>
#include <gtest/gtest.h>

namespace lpvbox {
namespace {

using Eigen::MatrixXd;
using testing::ContainsRegex;
using testing::ThrowsMessage;

MatrixXd mat2(double a, double b, double c, double d) {
  MatrixXd m(2, 2);
  m << a, b, c, d;
  return m;
}

TEST(UncertainDynamics, PolytopeSumsPositiveAndNegativePartsOfVertices) {
  // Theorem 1: Delta A_+ = sum_i Delta A_i^+, Delta A_- = sum_i Delta A_i^-.
  const auto d = UncertainDynamics::polytope(mat2(-2, 1, 0, -3),
                                             {mat2(1, -1, 0, 0), mat2(-0.5, 2, 0.25, 0)});
  EXPECT_EQ(d.delta_plus(), mat2(1, 2, 0.25, 0));
  EXPECT_EQ(d.delta_minus(), mat2(0.5, 1, 0, 0));
  // Hull of A0 + vertex over both vertices.
  EXPECT_EQ(d.hull().lower, mat2(-2.5, 0, 0, -3));
  EXPECT_EQ(d.hull().upper, mat2(-1, 3, 0.25, -3));
}

TEST(UncertainDynamics, AffineBecomesAPolytopeOverTheCorners) {
  // A(theta) = A + theta1 M1 + theta2 M2, theta1 in [0, 2], theta2 in [-1, 1].
  const MatrixXd A = mat2(-1, 0, 0, -1), M1 = mat2(-1, 0, 0, 0), M2 = mat2(0, 1, 0, 0);
  const auto d = UncertainDynamics::affine(A, {{"theta1", 0, 2, M1}, {"theta2", -1, 1, M2}});
  EXPECT_EQ(d.form(), DynamicsForm::affine);
  EXPECT_EQ(d.A0(), mat2(-2, 0, 0, -1));  // A(theta_mean) with theta_mean = (1, 0)
  ASSERT_EQ(d.vertices().size(), 4U);
  // Corners minus A0: theta1 - 1 in {-1, 1} on entry (0,0), theta2 in {-1, 1} on entry (0,1).
  for (const auto& v : d.vertices()) {
    EXPECT_EQ(std::abs(v(0, 0)), 1.0);
    EXPECT_EQ(std::abs(v(0, 1)), 1.0);
    EXPECT_EQ(v(1, 0), 0.0);
    EXPECT_EQ(v(1, 1), 0.0);
  }
  EXPECT_EQ(d.delta_plus(), mat2(2, 2, 0, 0));  // two corners each with +1
  EXPECT_EQ(d.hull().lower, mat2(-3, -1, 0, -1));
}

TEST(UncertainDynamics, AffineRemovesDuplicateCornersAndKeepsAGivenA0) {
  const MatrixXd A = mat2(-1, 0, 0, -1);
  const auto d = UncertainDynamics::affine(
      A, {{"a", 0, 1, mat2(-1, 0, 0, 0)}, {"unused", 0, 1, MatrixXd::Zero(2, 2)}}, A);
  EXPECT_EQ(d.vertices().size(), 2U);
  EXPECT_EQ(d.A0(), A);
}

TEST(UncertainDynamics, IntervalDefaultCentreIsTheNearestMetzlerCorner) {
  // lower [[-3, -2], [-1, -4]], upper [[-1, 1], [-0.5, -2]]: off-diagonal (0,1) -> min(0, 1) = 0,
  // (1,0) -> min(0, -0.5) = -0.5.
  const auto d = UncertainDynamics::interval(mat2(-3, -2, -1, -4), mat2(-1, 1, -0.5, -2));
  EXPECT_EQ(d.A0(), mat2(-3, 0, -0.5, -4));
  EXPECT_EQ(d.delta_plus(), mat2(2, 1, 0, 2));
  EXPECT_EQ(d.delta_minus(), mat2(0, 2, 0.5, 0));
  // The paper's scalar example: [-1.5, -0.5] -> A0 = -1.5, Delta A_+ = 1, Delta A_- = 0.
  const auto scalar = UncertainDynamics::interval(MatrixXd::Constant(1, 1, -1.5),
                                                  MatrixXd::Constant(1, 1, -0.5));
  EXPECT_EQ(scalar.A0()(0, 0), -1.5);
  EXPECT_EQ(scalar.delta_plus()(0, 0), 1.0);
  EXPECT_EQ(scalar.delta_minus()(0, 0), 0.0);
}

TEST(UncertainDynamics, SimilarityMapsVerticesExactly) {
  const auto d = UncertainDynamics::polytope(mat2(-2, 1, 0, -3), {mat2(1, -1, 0, 0)});
  const MatrixXd S = mat2(1, 1, 0, 1), S_inverse = mat2(1, -1, 0, 1);
  const auto moved = d.similarity(S, S_inverse);
  EXPECT_EQ(moved.A0(), S_inverse * d.A0() * S);
  EXPECT_EQ(moved.vertices().front(), S_inverse * d.vertices().front() * S);
}

TEST(UncertainDynamics, SimilarityEnclosesAnIntervalForm) {
  const auto d = UncertainDynamics::interval(mat2(-3, -1, 0, -2), mat2(-2, 1, 0.5, -1),
                                             mat2(-2.5, 0, 0.25, -1.5));
  const MatrixXd S = mat2(2, 1, -1, 1);
  const MatrixXd S_inverse = S.inverse();
  const auto moved = d.similarity(S, S_inverse);
  for (double a : {0.0, 0.3, 1.0})
    for (double b : {0.0, 0.7, 1.0}) {
      const MatrixXd A = d.hull().lower + MatrixXd::Constant(2, 2, a).cwiseProduct(
                                              d.hull().upper - d.hull().lower);
      MatrixXd A2 = A;
      A2(0, 1) = d.hull().lower(0, 1) + b * (d.hull().upper(0, 1) - d.hull().lower(0, 1));
      const MatrixXd delta = S_inverse * (A2 - d.A0()) * S;
      EXPECT_TRUE(((delta.array() <= moved.delta_plus().array() + 1e-12)).all());
      EXPECT_TRUE(((-delta.array() <= moved.delta_minus().array() + 1e-12)).all());
    }
}

TEST(UncertainDynamics, RejectsMalformedSets) {
  EXPECT_THAT([] { UncertainDynamics::polytope(MatrixXd::Zero(2, 2), {}); },
              ThrowsMessage<InputError>(ContainsRegex("vertices: expected at least one vertex")));
  EXPECT_THAT([] { UncertainDynamics::polytope(MatrixXd::Zero(2, 2), {MatrixXd::Zero(2, 3)}); },
              ThrowsMessage<InputError>(
                  ContainsRegex("vertices\\[0\\]: expected a 2x2 matrix, got 2x3")));
  EXPECT_THAT([] { UncertainDynamics::interval(mat2(0, 0, 0, 1), mat2(0, 0, 0, 0)); },
              ThrowsMessage<InputError>(
                  ContainsRegex("lower\\[1\\]\\[1\\]: expected lower <= upper, got 1.* > 0")));
  EXPECT_THAT([] { UncertainDynamics::interval(mat2(-1, 0, 0, -1), mat2(0, 0, 0, 0),
                                               mat2(1, 0, 0, 0)); },
              ThrowsMessage<InputError>(ContainsRegex("A0: expected a matrix inside")));
  EXPECT_THAT([] {
    UncertainDynamics::polytope(mat2(std::nan(""), 0, 0, 0), {MatrixXd::Zero(2, 2)});
  }, ThrowsMessage<InputError>(ContainsRegex("A0: expected finite numbers")));
  EXPECT_THAT([] {
    UncertainDynamics::affine(mat2(0, 0, 0, 0), {{"t", 1, 0, MatrixXd::Zero(2, 2)}});
  }, ThrowsMessage<InputError>(ContainsRegex("terms\\[0\\].range: expected finite lo <= hi")));
}

}  // namespace
}  // namespace lpvbox
