// The change of coordinates of lemmas 2-3 and the rule that chooses it.

#include <lpvbox/errors.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include <Eigen/Eigenvalues>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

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

void expect_consistent(const MetzlerTransform& t, const MatrixXd& A0) {
  const auto n = A0.rows();
  EXPECT_TRUE((t.S * t.S_inverse).isApprox(MatrixXd::Identity(n, n), 1e-12));
  EXPECT_TRUE((t.S_inverse * A0 * t.S).isApprox(t.transformed_A0, 1e-12));
  if (t.is_time_varying()) {
    // The rotating frame: S^-1 A0 S = D + Omega up to rounding, D its linear part.
    EXPECT_TRUE((t.frame.real_parts() + t.frame.generator()).isApprox(t.transformed_A0, 1e-9));
    EXPECT_EQ(t.metzler_part, t.frame.real_parts());
    EXPECT_TRUE((t.remainder.array() == 0.0).all());
    return;
  }
  EXPECT_TRUE((t.metzler_part - t.remainder).isApprox(t.transformed_A0, 1e-15));
  EXPECT_TRUE((t.remainder.array() >= 0.0).all());
  for (Eigen::Index i = 0; i < n; ++i) {
    EXPECT_EQ(t.remainder(i, i), 0.0);
    for (Eigen::Index j = 0; j < n; ++j)
      if (i != j) {
        EXPECT_GE(t.metzler_part(i, j), 0.0);
      }
  }
}

TEST(MetzlerTransform, MetzlerCentreNeedsNoChange) {
  const MatrixXd A0 = mat2(-2, 1, 0.5, -3);
  const auto t = choose_metzler_transform(A0);
  EXPECT_EQ(t.method, TransformMethod::identity);
  EXPECT_TRUE(t.is_metzler());
  EXPECT_EQ(t.S, MatrixXd::Identity(2, 2));
  EXPECT_EQ(t.condition_number, 1.0);
  expect_consistent(t, A0);
}

TEST(MetzlerTransform, RealEigenvaluesGiveADiagonalCentreWhenTheSplitIsUnstable) {
  // A0 = [[-1, 4], [-2, -7]]: trace -8, det 15, eigenvalues -3 and -5 (by hand).
  // Direct split: M + N = [[-1, 4], [2, -7]] has det -1 < 0, hence a positive eigenvalue.
  const MatrixXd A0 = mat2(-1, 4, -2, -7);
  const auto split = make_metzler_transform(A0, TransformMethod::split);
  EXPECT_GT(split.symmetric_mode_abscissa, 0.0);
  const auto t = choose_metzler_transform(A0);
  EXPECT_EQ(t.method, TransformMethod::eigen);
  EXPECT_TRUE(t.is_metzler());  // up to rounding residues of S^-1 A0 S
  EXPECT_NEAR(t.transformed_A0(0, 0), -3.0, 1e-12);  // ordered by decreasing real part
  EXPECT_NEAR(t.transformed_A0(1, 1), -5.0, 1e-12);
  EXPECT_NEAR(t.symmetric_mode_abscissa, -3.0, 1e-9);
  EXPECT_GT(t.condition_number, 1.0);
  expect_consistent(t, A0);
}

TEST(MetzlerTransform, PrefersTheDirectSplitWhenItIsStableAndBetterConditioned) {
  // A0 = [[-1, -3], [0, -4]]: the split M + N = [[-1, 3], [0, -4]] has eigenvalues -1, -4, the
  // same abscissa as the eigenvector basis, and cond(S) = 1 < cond(eigenvectors).
  const MatrixXd A0 = mat2(-1, -3, 0, -4);
  const auto t = choose_metzler_transform(A0);
  EXPECT_EQ(t.method, TransformMethod::split);
  EXPECT_EQ(t.S, MatrixXd::Identity(2, 2));
  EXPECT_EQ(t.remainder, mat2(0, 3, 0, 0));
  EXPECT_NEAR(t.symmetric_mode_abscissa, -1.0, 1e-12);
  expect_consistent(t, A0);
}

TEST(MetzlerTransform, ComplexEigenvaluesUseTheRealJordanForm) {
  // Lane keeping at v = 20 m/s: A0 = [[0, 20], [-0.416, -5]], trace -5, det 8.32:
  // eigenvalues -2.5 +- i sqrt(8.32 - 6.25) = -2.5 +- 1.4387i (by hand).
  const MatrixXd A0 = mat2(0, 20, -0.416, -5);
  const double b = std::sqrt(8.32 - 6.25);
  const auto t = choose_metzler_transform(A0);
  EXPECT_EQ(t.method, TransformMethod::real_jordan);
  EXPECT_FALSE(t.is_metzler());
  EXPECT_NEAR(t.transformed_A0(0, 0), -2.5, 1e-10);
  EXPECT_NEAR(t.transformed_A0(1, 1), -2.5, 1e-10);
  // Block [[a, b'], [-b'', a]] with b' b'' = b^2 (columns scaled separately), opposite signs.
  EXPECT_NEAR(t.transformed_A0(0, 1) * t.transformed_A0(1, 0), -b * b, 1e-9);
  // Stable split iff a + |b| < 0: here -2.5 + 1.4387 = -1.0613.
  EXPECT_NEAR(t.symmetric_mode_abscissa, -2.5 + b, 1e-9);
  // In the original coordinates the split would be unstable (det of M + N = -8.32 < 0).
  EXPECT_GT(make_metzler_transform(A0, TransformMethod::split).symmetric_mode_abscissa, 0.0);
  expect_consistent(t, A0);
}

TEST(MetzlerTransform, ComplexPairWithLargeRotationIsReportedUnstable) {
  // a = -1, b = 3: a + |b| = 2 > 0 in any real Jordan basis; the split is no better. With the
  // static candidates only, the least unstable one.
  const MatrixXd A0 = mat2(-1, 3, -3, -1);
  const auto t = choose_metzler_transform(A0, {.time_varying = false});
  EXPECT_EQ(t.method, TransformMethod::real_jordan);
  EXPECT_NEAR(t.symmetric_mode_abscissa, 2.0, 1e-9);
  EXPECT_THAT(t.rationale, ContainsRegex("may diverge"));
}

TEST(MetzlerTransform, ComplexPairWithLargeRotationTurnsWithItsFrequency) {
  // The same centre: no static candidate is stable, so the rotating one, with the frame read off
  // the real Jordan block [[-1, 3], [-3, -1]] (eigenvalues -1 +- 3i, by hand): D = -I, b = 3.
  const MatrixXd A0 = mat2(-1, 3, -3, -1);
  const auto t = choose_metzler_transform(A0);
  EXPECT_EQ(t.method, TransformMethod::rotating);
  EXPECT_TRUE(t.is_time_varying());
  EXPECT_TRUE(t.changes_coordinates());
  ASSERT_EQ(t.frame.blocks().size(), 1u);
  EXPECT_EQ(t.frame.blocks()[0].size, 2);
  EXPECT_NEAR(t.frame.blocks()[0].real_part, -1.0, 1e-12);
  EXPECT_NEAR(t.frame.blocks()[0].frequency, 3.0, 1e-12);
  EXPECT_NEAR(t.symmetric_mode_abscissa, -1.0, 1e-12);
  EXPECT_THAT(t.rationale, ContainsRegex("no static candidate"));
  expect_consistent(t, A0);
}

TEST(MetzlerTransform, RotatingFrameOfAMixedSpectrum) {
  // Eigenvalues -0.5 +- 4i and -2 (block diagonal by hand): one pair, one real block; the basis
  // V mixes them. The pair's columns share one scale, so S^-1 A0 S is D + Omega exactly up to
  // rounding (separately normalised columns would give [[a, b beta], [-b / beta, a]]).
  MatrixXd J = MatrixXd::Zero(3, 3);
  J << -0.5, 4, 0, -4, -0.5, 0, 0, 0, -2;
  MatrixXd V(3, 3);
  V << 1, 0.3, 0.2, -0.4, 2, 0.1, 0.3, 0.5, 1;
  const MatrixXd A0 = V * J * V.inverse();
  const auto t = choose_metzler_transform(A0);
  ASSERT_EQ(t.method, TransformMethod::rotating);
  expect_consistent(t, A0);
  ASSERT_EQ(t.frame.blocks().size(), 2u);
  EXPECT_EQ(t.frame.frequencies(), std::vector<double>{t.frame.blocks()[0].frequency});
  EXPECT_NEAR(t.frame.blocks()[0].frequency, 4.0, 1e-9);
  EXPECT_NEAR(t.frame.blocks()[1].real_part, -2.0, 1e-9);
  EXPECT_NEAR(t.frame.abscissa(), -0.5, 1e-9);
}

TEST(MetzlerTransform, StaticCandidatesStayWhereTheyAreStable) {
  // a = -2, b = 0.5: the split (here the real Jordan form itself, cond 1) has a + |b| = -1.5,
  // stable, and the rotating predictor's |a| = 2 is not 4 times better: the static choice.
  const auto t = choose_metzler_transform(mat2(-2, 0.5, -0.5, -2));
  EXPECT_EQ(t.method, TransformMethod::split);
  EXPECT_NEAR(t.symmetric_mode_abscissa, -1.5, 1e-12);
}

TEST(MetzlerTransform, AnUnstableOscillatoryCentreIsNotRotated) {
  // a = 0.1 > 0: the rotating predictor would diverge as A0 does; the least unstable static one.
  const auto t = choose_metzler_transform(mat2(0.1, 2, -2, 0.1));
  EXPECT_EQ(t.method, TransformMethod::real_jordan);
  EXPECT_THAT(t.rationale, ContainsRegex("may diverge"));
}

TEST(MetzlerTransform, DefectiveOscillatoryCentreIsStillANumericalFailure) {
  // A repeated pair -0.1 +- 2i in one Jordan chain ([[J, I], [0, J]]): no basis diagonalises it
  // (the rotating candidate needs the real Jordan one), and the split is unstable.
  MatrixXd A0 = MatrixXd::Zero(4, 4);
  A0.block(0, 0, 2, 2) = mat2(-0.1, 2, -2, -0.1);
  A0.block(2, 2, 2, 2) = mat2(-0.1, 2, -2, -0.1);
  A0.block(0, 2, 2, 2) = MatrixXd::Identity(2, 2);
  EXPECT_THAT([&] { choose_metzler_transform(A0); },
              ThrowsMessage<NumericalError>(ContainsRegex("What to try")));
  EXPECT_THAT([&] { make_metzler_transform(A0, TransformMethod::rotating); },
              ThrowsMessage<NumericalError>(ContainsRegex("rotating change of coordinates does not apply")));
}

TEST(MetzlerTransform, DefectiveCentreWithUnstableSplitIsANumericalFailure) {
  // [[0, 20], [-0.3125, -5]]: trace -5, det 6.25, a double eigenvalue -2.5 with a Jordan
  // block (A0 + 2.5 I != 0); the split M + N = [[0, 20], [0.3125, -5]] has det -6.25 < 0.
  const MatrixXd A0 = mat2(0, 20, -0.3125, -5);
  EXPECT_THAT([&] { choose_metzler_transform(A0); },
              ThrowsMessage<NumericalError>(ContainsRegex("What to try")));
  EXPECT_THAT([&] { make_metzler_transform(A0, TransformMethod::identity); },
              ThrowsMessage<NumericalError>(ContainsRegex("not Metzler")));
}

TEST(MetzlerTransform, RandomDiagonalisableCentresAreTransformedConsistently) {
  std::srand(7);
  for (int trial = 0; trial < 50; ++trial) {
    const auto n = static_cast<Eigen::Index>(1 + trial % 6);
    const MatrixXd A0 = MatrixXd::Random(n, n) - 2.0 * MatrixXd::Identity(n, n);
    const auto t = choose_metzler_transform(A0);
    expect_consistent(t, A0);
    EXPECT_LE(t.condition_number, 1e8);
    // The symmetric mode is never more stable than A0 itself (M + N dominates |A0'|).
    const double alpha_A0 =
        Eigen::EigenSolver<MatrixXd>(A0, false).eigenvalues().real().maxCoeff();
    EXPECT_GE(t.symmetric_mode_abscissa, alpha_A0 - 1e-9);
  }
}

TEST(MetzlerTransform, SchurBasisOfARealSpectrumIsOrthogonalAndTriangular) {
  // A0 = V diag(-0.5, -1, -2) V^-1 with a V far from orthogonal (not Metzler): the real Schur
  // basis is orthogonal (cond 1), S^-1 A0 S is upper triangular with the eigenvalues on its
  // diagonal, so M + N is too and its abscissa is the largest eigenvalue, -0.5 (by hand).
  MatrixXd V(3, 3);
  V << 1.0, 0.9, -0.3, 0.2, 1.0, 0.8, -0.7, 0.1, 1.0;
  const Eigen::Vector3d d(-0.5, -1.0, -2.0);
  const MatrixXd A0 = V * d.asDiagonal() * V.inverse();
  const MetzlerTransform t = make_metzler_transform(A0, TransformMethod::schur);
  expect_consistent(t, A0);
  EXPECT_NEAR(t.condition_number, 1.0, 1e-12);
  EXPECT_TRUE((t.S.transpose() * t.S).isApprox(MatrixXd::Identity(3, 3), 1e-12));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < i; ++j) EXPECT_NEAR(t.transformed_A0(i, j), 0.0, 1e-12);
  std::vector<double> diagonal{t.transformed_A0(0, 0), t.transformed_A0(1, 1), t.transformed_A0(2, 2)};
  std::sort(diagonal.begin(), diagonal.end());
  EXPECT_NEAR(diagonal[0], -2.0, 1e-10);
  EXPECT_NEAR(diagonal[1], -1.0, 1e-10);
  EXPECT_NEAR(diagonal[2], -0.5, 1e-10);
  EXPECT_NEAR(t.symmetric_mode_abscissa, -0.5, 1e-10);
}

TEST(MetzlerTransform, SchurBasisBringsEachPairToItsRotationBlock) {
  // A0 = V (J(-1, 2) + [-3]) V^-1, J(a, b) = [[a, b], [-b, a]]: in the Schur basis the pair's
  // 2x2 block is [[a, b'], [-b', a]] with |b'| = 2 and a = -1 (its eigenvalues -1 +- 2i), and
  // the entries below the blocks vanish.
  MatrixXd V(3, 3);
  V << 1.0, 0.4, 0.2, -0.3, 1.0, 0.5, 0.6, -0.2, 1.0;
  MatrixXd J = MatrixXd::Zero(3, 3);
  J << -1.0, 2.0, 0.0, -2.0, -1.0, 0.0, 0.0, 0.0, -3.0;
  const MatrixXd A0 = V * J * V.inverse();
  const MetzlerTransform t = make_metzler_transform(A0, TransformMethod::schur);
  expect_consistent(t, A0);
  const MatrixXd& T = t.transformed_A0;
  // Where the pair's block sits (first or last) is Eigen's choice.
  const Eigen::Index p = std::abs(T(1, 0)) > 1e-9 ? 0 : 1;
  const Eigen::Index r = p == 0 ? 2 : 0;
  EXPECT_NEAR(T(p, p), -1.0, 1e-10);
  EXPECT_NEAR(T(p + 1, p + 1), -1.0, 1e-10);
  EXPECT_NEAR(std::abs(T(p, p + 1)), 2.0, 1e-10);
  EXPECT_NEAR(T(p, p + 1), -T(p + 1, p), 1e-10);
  EXPECT_NEAR(T(r, r), -3.0, 1e-10);
  for (Eigen::Index i = 0; i < 3; ++i) {
    for (Eigen::Index j = 0; j < i; ++j) {
      if (i == p + 1 && j == p) continue;  // inside the pair's block
      EXPECT_NEAR(T(i, j), 0.0, 1e-12) << i << ", " << j;
    }
  }
}

TEST(MetzlerTransform, IntersectionBasesAreTheStableCandidates) {
  // Metzler: the identity alone. Real eigenvalues -1, -3 with a stable split (M + N =
  // [[-2, 1], [1, -2]], abscissa -1) and an orthogonal eigenbasis: split and eigen, the rule's
  // choice first (the Schur basis only stands in for an ill-conditioned eigenbasis).
  EXPECT_EQ(intersection_bases(mat2(-2.0, 1.0, 0.5, -3.0)).size(), 1u);
  const MatrixXd real_A0 = mat2(-2.0, -1.0, -1.0, -2.0);
  const auto real = intersection_bases(real_A0);
  ASSERT_EQ(real.size(), 2u);
  EXPECT_EQ(real[0].method, choose_metzler_transform(real_A0).method);
  std::vector<TransformMethod> real_methods{real[0].method, real[1].method};
  std::sort(real_methods.begin(), real_methods.end());
  EXPECT_EQ(real_methods, (std::vector<TransformMethod>{TransformMethod::eigen, TransformMethod::split}));
  // [[-1, -20], [0, -2]] = V diag(-1, -2) V^-1 with V = [[1, 1], [0, 0.05]] (by hand): the
  // eigenbasis has cond(S) ~ 40 > 10, so the Schur basis joins.
  const auto skewed = intersection_bases(mat2(-1.0, -20.0, 0.0, -2.0));
  std::vector<TransformMethod> skewed_methods;
  for (const auto& t : skewed) skewed_methods.push_back(t.method);
  std::sort(skewed_methods.begin(), skewed_methods.end());
  EXPECT_EQ(skewed_methods, (std::vector<TransformMethod>{TransformMethod::eigen, TransformMethod::split,
                                                          TransformMethod::schur}));
  // [[-0.5, 2], [-5, -5.5]]: eigenvalues -3 +- 1.94i (by hand: mean -3, half-difference 2.5,
  // product of the off-diagonals -10), so a + |b| = -1.06 < 0 while the split's symmetric mode
  // -3 + sqrt(2.5^2 + 10) = 1.03 > 0.
  const MatrixXd A0 = mat2(-0.5, 2.0, -5.0, -5.5);
  const auto pair = intersection_bases(A0);
  ASSERT_EQ(pair.size(), 2u);
  EXPECT_EQ(pair[0].method, choose_metzler_transform(A0).method);
  std::vector<TransformMethod> methods;
  for (const auto& t : pair) {
    methods.push_back(t.method);
    EXPECT_LT(t.symmetric_mode_abscissa, 0.0);
  }
  std::sort(methods.begin(), methods.end());
  EXPECT_EQ(methods, (std::vector<TransformMethod>{TransformMethod::real_jordan, TransformMethod::rotating}));
  // Without time-varying coordinates, no rotating basis.
  TransformOptions fixed;
  fixed.time_varying = false;
  EXPECT_EQ(intersection_bases(A0, fixed).size(), 1u);
  // [[-3, 1], [-1, -3]] = -3 I + a rotation: eigenvalues -3 +- i, already in real Jordan form
  // (S = I). Split (M + N = [[-3, 1], [1, -3]], abscissa -2) and real-Jordan (a + |b| = -2) are
  // stable, and so is the rotating basis (a = -3); beside the rotating one, the static real-
  // Jordan basis is left out.
  const MatrixXd turning = mat2(-3.0, 1.0, -1.0, -3.0);
  std::vector<TransformMethod> turning_methods;
  for (const auto& t : intersection_bases(turning)) turning_methods.push_back(t.method);
  EXPECT_EQ(turning_methods,
            (std::vector<TransformMethod>{TransformMethod::split, TransformMethod::rotating}));
  // Without the rotating basis, the real-Jordan one stays.
  std::vector<TransformMethod> fixed_methods;
  for (const auto& t : intersection_bases(turning, fixed)) fixed_methods.push_back(t.method);
  EXPECT_EQ(fixed_methods,
            (std::vector<TransformMethod>{TransformMethod::split, TransformMethod::real_jordan}));
}

TEST(MetzlerTransform, IntersectionBasesAreTheStandaloneTransforms) {
  // intersection_bases builds its candidates once for the choice and the list (one eigen-
  // decomposition for eigen, real-Jordan and rotating): each basis must be, bit for bit, the
  // transform built on its own, and the first one the standalone choice (rationale included).
  std::srand(23);
  int complex_centres = 0, rotating_bases = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Index n = 3 + trial % 4;
    const MatrixXd A0 = MatrixXd::Random(n, n) * 2.0 - 2.5 * MatrixXd::Identity(n, n);
    const std::vector<MetzlerTransform> bases = intersection_bases(A0);
    const MetzlerTransform chosen = choose_metzler_transform(A0);
    ASSERT_FALSE(bases.empty());
    EXPECT_EQ(bases.front().method, chosen.method);
    EXPECT_EQ(bases.front().rationale, chosen.rationale);
    Eigen::EigenSolver<MatrixXd> solver(A0);
    if ((solver.eigenvalues().array().imag().abs() > 1e-9).any()) ++complex_centres;
    for (const MetzlerTransform& t : bases) {
      const MetzlerTransform alone = make_metzler_transform(A0, t.method);
      SCOPED_TRACE(std::string(to_string(t.method)) + ", trial " + std::to_string(trial));
      EXPECT_EQ(t.S, alone.S);
      EXPECT_EQ(t.S_inverse, alone.S_inverse);
      EXPECT_EQ(t.metzler_part, alone.metzler_part);
      EXPECT_EQ(t.remainder, alone.remainder);
      EXPECT_EQ(t.condition_number, alone.condition_number);
      EXPECT_EQ(t.symmetric_mode_abscissa, alone.symmetric_mode_abscissa);
      if (t.is_time_varying()) {
        ++rotating_bases;
        EXPECT_EQ(t.frame.real_parts(), alone.frame.real_parts());
        EXPECT_EQ(t.frame.generator(), alone.frame.generator());
      }
    }
  }
  // The trials cover complex centres and rotating bases (else the sharing is not exercised).
  EXPECT_GT(complex_centres, 5);
  EXPECT_GT(rotating_bases, 0);
}

TEST(MetzlerTransform, RejectsANonSquareCentre) {
  EXPECT_THAT([] { choose_metzler_transform(MatrixXd::Zero(2, 3)); },
              ThrowsMessage<InputError>(ContainsRegex("expected a finite non-empty square")));
}

}  // namespace
}  // namespace lpvbox
