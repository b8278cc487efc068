// Lemma 1 (eq. Interval1 and Interval2): hand-computed cases and property tests.

#include <lpvbox/interval/interval_arithmetic.hpp>

#include <Eigen/LU>
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <random>

namespace lpvbox {
namespace {

Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v(i++) = x;
  return v;
}

TEST(Interval1, HandComputedTwoByTwo) {
  // Row 1: x1 - 2 x2 with x1 in [-1, 2], x2 in [1, 4]: min -1 - 8 = -9, max 2 - 2 = 0.
  // Row 2: 3 x2 in [3, 12].
  Eigen::MatrixXd A(2, 2);
  A << 1, -2, 0, 3;
  const Box y = multiply(A, Box(vec({-1, 1}), vec({2, 4})));
  EXPECT_EQ(y.lower, vec({-9, 3}));
  EXPECT_EQ(y.upper, vec({0, 12}));
}

TEST(Interval2, HandComputedScalarsAndRows) {
  // a in [-1, 2], x in [-3, 1]: eq. (Interval2) gives
  //   lower = 0 * 0 - 2 * 3 - 1 * 1 + 0 * 0 = -7,  upper = 2 * 1 - 0 * 0 - 0 * 0 + 1 * 3 = 5,
  // a sound enclosure of the exact range [-6, 3] (corner products {3, -1, -6, 2}), wider
  // because both factors straddle zero.
  IntervalMatrix A{Eigen::MatrixXd::Constant(1, 1, -1.0), Eigen::MatrixXd::Constant(1, 1, 2.0)};
  Box y = multiply(A, Box(vec({-3}), vec({1})));
  EXPECT_EQ(y.lower(0), -7.0);
  EXPECT_EQ(y.upper(0), 5.0);
  // a in [1, 2], x in [1, 3] -> [1, 6].
  A = {Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Constant(1, 1, 2.0)};
  y = multiply(A, Box(vec({1}), vec({3})));
  EXPECT_EQ(y.lower(0), 1.0);
  EXPECT_EQ(y.upper(0), 6.0);
  // [a b] with a in [-1, 1], b in [2, 3]; x1 in [0, 1], x2 in [-2, -1]:
  // a x1 in [-1, 1], b x2 in [-6, -2] -> [-7, -1].
  Eigen::MatrixXd lo(1, 2), hi(1, 2);
  lo << -1, 2;
  hi << 1, 3;
  y = multiply(IntervalMatrix{lo, hi}, Box(vec({0, -2}), vec({1, -1})));
  EXPECT_EQ(y.lower(0), -7.0);
  EXPECT_EQ(y.upper(0), -1.0);
}

TEST(Interval2, ReducesToInterval1ForADegenerateMatrix) {
  Eigen::MatrixXd A(2, 3);
  A << 1.5, -2, 0.25, -1, 0, 3;
  const Box x(vec({-1, 0.5, -2}), vec({2, 1, -1}));
  const Box a = multiply(A, x), b = multiply(IntervalMatrix{A, A}, x);
  EXPECT_TRUE(a.lower.isApprox(b.lower, 1e-15));
  EXPECT_TRUE(a.upper.isApprox(b.upper, 1e-15));
}

/// A random box of dimension n and a random point inside it.
std::pair<Box, Eigen::VectorXd> box_and_point(std::mt19937& rng, Eigen::Index n) {
  std::uniform_real_distribution<double> u(-3.0, 3.0), w(0.0, 2.0), s(0.0, 1.0);
  Box b{Eigen::VectorXd(n), Eigen::VectorXd(n)};
  Eigen::VectorXd x(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    b.lower(i) = u(rng);
    b.upper(i) = b.lower(i) + w(rng);
    x(i) = b.lower(i) + s(rng) * (b.upper(i) - b.lower(i));
  }
  return {b, x};
}

RC_GTEST_PROP(Interval1, ProductOfPointsLiesInProductOfBoxes, (unsigned seed)) {
  std::mt19937 rng(seed);
  const auto n = static_cast<Eigen::Index>(*rc::gen::inRange(1, 7));
  const auto m = static_cast<Eigen::Index>(*rc::gen::inRange(1, 7));
  const Eigen::MatrixXd A = 3.0 * Eigen::MatrixXd::Random(m, n);
  const auto [x_box, x] = box_and_point(rng, n);
  const Box y = multiply(A, x_box);
  const Eigen::VectorXd ax = A * x;
  const double tol = 1e-12 * (1.0 + ax.cwiseAbs().maxCoeff());
  RC_ASSERT(((y.lower.array() - tol) <= ax.array()).all());
  RC_ASSERT((ax.array() <= (y.upper.array() + tol)).all());
}

RC_GTEST_PROP(Interval2, ProductOfPointsLiesInProductOfBoxes, (unsigned seed)) {
  std::mt19937 rng(seed);
  const auto n = static_cast<Eigen::Index>(*rc::gen::inRange(1, 7));
  const auto m = static_cast<Eigen::Index>(*rc::gen::inRange(1, 7));
  const Eigen::MatrixXd centre = 3.0 * Eigen::MatrixXd::Random(m, n);
  const Eigen::MatrixXd radius = Eigen::MatrixXd::Random(m, n).cwiseAbs();
  const Eigen::MatrixXd mix = 0.5 * (Eigen::MatrixXd::Random(m, n).array() + 1.0);  // in [0, 1]
  const Eigen::MatrixXd A = centre - radius + 2.0 * mix.cwiseProduct(radius);
  const auto [x_box, x] = box_and_point(rng, n);
  const Box y = multiply(IntervalMatrix{centre - radius, centre + radius}, x_box);
  const Eigen::VectorXd ax = A * x;
  const double tol = 1e-12 * (1.0 + ax.cwiseAbs().maxCoeff());
  RC_ASSERT(((y.lower.array() - tol) <= ax.array()).all());
  RC_ASSERT((ax.array() <= (y.upper.array() + tol)).all());
}

RC_GTEST_PROP(SimilarityEnclosure, ContainsEveryTransformedMatrixAndIsAttained, ()) {
  const auto n = static_cast<Eigen::Index>(*rc::gen::inRange(1, 5));
  const Eigen::MatrixXd S = Eigen::MatrixXd::Random(n, n) + 2.0 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd S_inverse = S.inverse();
  const Eigen::MatrixXd lo = -Eigen::MatrixXd::Random(n, n).cwiseAbs();
  const Eigen::MatrixXd hi = Eigen::MatrixXd::Random(n, n).cwiseAbs();
  const IntervalMatrix enclosure = similarity_enclosure(S_inverse, {lo, hi}, S);
  const Eigen::MatrixXd mix = 0.5 * (Eigen::MatrixXd::Random(n, n).array() + 1.0);
  const Eigen::MatrixXd D = lo + mix.cwiseProduct(hi - lo);
  const Eigen::MatrixXd moved = S_inverse * D * S;
  RC_ASSERT(((enclosure.lower.array() - 1e-12) <= moved.array()).all());
  RC_ASSERT((moved.array() <= (enclosure.upper.array() + 1e-12)).all());
  // Exactness of entry (0, 0): its upper bound is reached at the corner D_kl = hi where the
  // coefficient (S^-1)_0k S_l0 is positive, lo elsewhere.
  Eigen::MatrixXd corner(n, n);
  for (Eigen::Index k = 0; k < n; ++k)
    for (Eigen::Index l = 0; l < n; ++l)
      corner(k, l) = S_inverse(0, k) * S(l, 0) >= 0.0 ? hi(k, l) : lo(k, l);
  RC_ASSERT(std::abs((S_inverse * corner * S)(0, 0) - enclosure.upper(0, 0)) < 1e-10);
}

TEST(Lemma1Product, EverySizeHasTheBitsOfTheRowByRowSums) {
  // The sizes compiled apart (3..8 rows) and the loop for the others: each row summed from 0
  // over the columns in order, M+ v first, M- v subtracted (the definition, written out here).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Eigen::Index rows = 1; rows <= 10; ++rows) {
    for (Eigen::Index cols = 1; cols <= 5; ++cols) {
      Eigen::MatrixXd M(rows, cols);
      Eigen::VectorXd v_lower(cols), v_upper(cols);
      for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = u(rng) * 1e3;
      for (Eigen::Index j = 0; j < cols; ++j) {
        v_lower(j) = u(rng);
        v_upper(j) = v_lower(j) + std::abs(u(rng)) * 10.0;
      }
      const Eigen::MatrixXd plus = M.cwiseMax(0.0), minus = (-M).cwiseMax(0.0);
      Eigen::VectorXd lower(rows), upper(rows);
      detail::lemma1_product(plus.data(), minus.data(), rows, cols, v_lower.data(), v_upper.data(),
                             lower, upper);
      for (Eigen::Index i = 0; i < rows; ++i) {
        double pl = 0.0, pu = 0.0, ml = 0.0, mu = 0.0;
        for (Eigen::Index j = 0; j < cols; ++j) {
          pl += plus(i, j) * v_lower(j);
          pu += plus(i, j) * v_upper(j);
          ml += minus(i, j) * v_upper(j);
          mu += minus(i, j) * v_lower(j);
        }
        EXPECT_EQ(lower(i), (pl + 0.0) - ml) << rows << "x" << cols << ", row " << i;
        EXPECT_EQ(upper(i), (pu + 0.0) - mu) << rows << "x" << cols << ", row " << i;
      }
    }
  }
}

}  // namespace
}  // namespace lpvbox
