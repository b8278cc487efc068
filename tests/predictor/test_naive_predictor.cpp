#include <lpvbox/predictor/naive_predictor.hpp>

#include <gtest/gtest.h>

namespace lpvbox {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

TEST(NaivePredictor, MotivatingExampleDerivativeByHand) {
  // A in [-1.5, -0.5]: A_lo^+ = 0, A_lo^- = 1.5, A_hi^+ = 0, A_hi^- = 0.5; d in [-0.1, 0.1].
  // At (1, 1.1): lower rate = -1.5 * 1.1 - 0.1 = -1.75, upper rate = -0.5 * 1 + 0.1 = -0.4
  // (the paper's scalar form: -theta_hi x_hi^+ + theta_lo x_hi^- + d_lo, and its mirror).
  const NaivePredictor p({MatrixXd::Constant(1, 1, -1.5), MatrixXd::Constant(1, 1, -0.5)},
                         MatrixXd::Identity(1, 1),
                         InputBounds::constant(VectorXd::Constant(1, -0.1),
                                               VectorXd::Constant(1, 0.1)));
  VectorXd dl(1), du(1);
  p.derivative(0.0, VectorXd::Constant(1, 1.0), VectorXd::Constant(1, 1.1), dl, du);
  EXPECT_DOUBLE_EQ(dl(0), -1.75);
  EXPECT_DOUBLE_EQ(du(0), -0.4);
  // At (-2, 3): lower = -theta_hi * 3 + theta_lo * 0 - 0.1 = -4.6;
  // upper = -theta_lo * 0 + theta_hi * 2 + 0.1 = 3.1.
  p.derivative(0.0, VectorXd::Constant(1, -2.0), VectorXd::Constant(1, 3.0), dl, du);
  EXPECT_DOUBLE_EQ(dl(0), -4.6);
  EXPECT_DOUBLE_EQ(du(0), 3.1);
}

TEST(NaivePredictor, BoundaryRatesBoundEveryAdmissibleVectorField) {
  // Kamke's condition, which makes the predictor sound: if x lies in the box and x_i equals
  // the lower bound, then (A x + B d)_i >= lower rate_i (and symmetrically for the upper one).
  std::srand(3);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Index n = 1 + trial % 5, m = 1 + trial % 3;
    const MatrixXd lo = MatrixXd::Random(n, n), hi = lo + MatrixXd::Random(n, n).cwiseAbs();
    const MatrixXd B = MatrixXd::Random(n, m);
    const VectorXd d_lo = VectorXd::Random(m), d_hi = d_lo + VectorXd::Random(m).cwiseAbs();
    const NaivePredictor p({lo, hi}, B, InputBounds::constant(d_lo, d_hi));
    const VectorXd x_lo = VectorXd::Random(n), x_hi = x_lo + VectorXd::Random(n).cwiseAbs();
    VectorXd dl(n), du(n);
    p.derivative(0.0, x_lo, x_hi, dl, du);
    const MatrixXd mix = 0.5 * (MatrixXd::Random(n, n).array() + 1.0);
    const MatrixXd A = lo + mix.cwiseProduct(hi - lo);
    const VectorXd d = d_lo + (0.5 * (VectorXd::Random(m).array() + 1.0)).matrix().cwiseProduct(d_hi - d_lo);
    for (Eigen::Index i = 0; i < n; ++i) {
      VectorXd x = x_lo + (0.5 * (VectorXd::Random(n).array() + 1.0)).matrix().cwiseProduct(x_hi - x_lo);
      x(i) = x_lo(i);
      EXPECT_GE((A * x + B * d)(i), dl(i) - 1e-12);
      x(i) = x_hi(i);
      EXPECT_LE((A * x + B * d)(i), du(i) + 1e-12);
    }
  }
}

}  // namespace
}  // namespace lpvbox
