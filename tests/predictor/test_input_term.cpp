#include <lpvbox/interval/interval_arithmetic.hpp>
#include <lpvbox/predictor/input_term.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

namespace lpvbox {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

TEST(InputTerm, ConstantBoundsAreEquationInterval1ByHand) {
  // B = [[1, -2], [0.5, 0]], d in [-1, 1] x [0, 2]: B+ d_lo - B- d_hi and B+ d_hi - B- d_lo,
  // row 0: 1 (-1) - 2 (2) = -5 and 1 (1) - 2 (0) = 1; row 1: 0.5 (-1) = -0.5 and 0.5 (1) = 0.5.
  MatrixXd B(2, 2);
  B << 1.0, -2.0, 0.5, 0.0;
  VectorXd lo(2), hi(2);
  lo << -1.0, 0.0;
  hi << 1.0, 2.0;
  const InputTerm term(B, InputBounds::constant(lo, hi));
  VectorXd l(2), u(2);
  term.evaluate(3.0, l, u);
  EXPECT_EQ(l(0), -5.0);
  EXPECT_EQ(u(0), 1.0);
  EXPECT_EQ(l(1), -0.5);
  EXPECT_EQ(u(1), 0.5);
  // The enclosure contains them, pushed out by at most the rounding bound of its products.
  term.enclose(0.0, 1.0, l, u);
  EXPECT_LE(l(0), -5.0);
  EXPECT_GE(u(0), 1.0);
  EXPECT_NEAR(l(0), -5.0, 1e-14);
  EXPECT_NEAR(u(1), 0.5, 1e-14);
}

/// evaluate() and enclose() at a few times, as exact bits.
std::vector<double> outputs(const InputTerm& term, Eigen::Index n) {
  std::vector<double> out;
  VectorXd l(n), u(n);
  for (const double t : {0.0, 0.3, 1.0, 2.5}) {
    term.evaluate(t, l, u);
    out.insert(out.end(), l.data(), l.data() + n);
    out.insert(out.end(), u.data(), u.data() + n);
    term.enclose(t, t + 0.7, l, u);
    out.insert(out.end(), l.data(), l.data() + n);
    out.insert(out.end(), u.data(), u.data() + n);
  }
  return out;
}

TEST(InputTerm, AssignedTermEqualsAFreshOne) {
  // A term that held another B and input, assigned new ones, gives the bits of one built afresh,
  // for constant and time-varying inputs; its constant bounds are Eigen's products (the ones the
  // term computed before it wrote them out).
  std::srand(9);
  for (int trial = 0; trial < 200; ++trial) {
    // Every (n, m) with n <= 6 and m <= 5, each with a constant and a time-varying input.
    const Eigen::Index n = 1 + (trial / 2) % 6, m = 1 + (trial / 12) % 5;
    const MatrixXd B = MatrixXd::Random(n, m) * static_cast<double>(1 + trial % 7);
    const VectorXd lo = VectorXd::Random(m), hi = lo + VectorXd::Random(m).cwiseAbs();
    const InputBounds input =
        trial % 2 == 0 ? InputBounds::constant(lo, hi)
                       : InputBounds::piecewise_linear({0.0, 1.0}, {lo, 2.0 * lo - hi}, {hi, hi});
    const InputTerm fresh(B, input);
    InputTerm assigned(MatrixXd::Random(n, m),
                       InputBounds::constant(-VectorXd::Ones(m), VectorXd::Ones(m)));
    assigned.assign(B, input);
    EXPECT_EQ(outputs(assigned, n), outputs(fresh, n)) << trial;
    if (trial % 2 == 0) {
      VectorXd l(n), u(n);
      fresh.evaluate(0.0, l, u);
      // (B+ and B- as matrices, as the term held them: a product with the unevaluated
      // expression sums in another order.)
      const MatrixXd B_plus = positive_part(B), B_minus = negative_part(B);
      const VectorXd eigen_lower = B_plus * lo - B_minus * hi;
      const VectorXd eigen_upper = B_plus * hi - B_minus * lo;
      EXPECT_EQ(l, eigen_lower) << trial;
      EXPECT_EQ(u, eigen_upper) << trial;
    }
  }
}

}  // namespace
}  // namespace lpvbox
