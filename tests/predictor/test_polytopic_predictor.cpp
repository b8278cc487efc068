#include <lpvbox/predictor/polytopic_predictor.hpp>

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

namespace lpvbox {

/// Switches a predictor's vertex term to its loops for any n, to compare them with the sized one.
struct PolytopicPredictorTestAccess {
  static void use_general_terms(PolytopicPredictor& predictor) {
    predictor.known_size_terms_ = false;
  }
};

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

InputBounds scalar_input(double lo, double hi) {
  return InputBounds::constant(VectorXd::Constant(1, lo), VectorXd::Constant(1, hi));
}

TEST(PolytopicPredictor, MotivatingExampleDerivativeByHand) {
  // A0 = -1.5, Delta A_+ = 1, Delta A_- = 0 (the paper's "motivating, continue"):
  // lower rate = -1.5 x_lo - 1 * x_lo^- - 0.1, upper rate = -1.5 x_hi + 1 * x_hi^+ + 0.1.
  const auto dynamics = UncertainDynamics::polytope(MatrixXd::Constant(1, 1, -1.5),
                                                    {MatrixXd::Zero(1, 1), MatrixXd::Ones(1, 1)});
  const PolytopicPredictor p(dynamics, MatrixXd::Identity(1, 1), scalar_input(-0.1, 0.1));
  VectorXd dl(1), du(1);
  p.derivative(0.0, VectorXd::Constant(1, 1.0), VectorXd::Constant(1, 1.1), dl, du);
  EXPECT_DOUBLE_EQ(dl(0), -1.6);
  EXPECT_DOUBLE_EQ(du(0), -1.5 * 1.1 + 1.1 + 0.1);
  p.derivative(0.0, VectorXd::Constant(1, -0.5), VectorXd::Constant(1, -0.2), dl, du);
  EXPECT_DOUBLE_EQ(dl(0), 0.75 - 0.5 - 0.1);  // -1.5 (-0.5) - (0.5) - 0.1
  EXPECT_DOUBLE_EQ(du(0), 0.3 + 0.0 + 0.1);   // -1.5 (-0.2) + 0 + 0.1
}

TEST(PolytopicPredictor, NonMetzlerCentreUsesCrosswiseBounds) {
  // A0 = [[-2, -1], [0.5, -3]] = M - N with M = [[-2, 0], [0.5, -3]], N = [[0, 1], [0, 0]];
  // no vertex uncertainty (a zero vertex), B = I, d = 0.
  MatrixXd A0(2, 2);
  A0 << -2, -1, 0.5, -3;
  const auto dynamics = UncertainDynamics::polytope(A0, {MatrixXd::Zero(2, 2)});
  const PolytopicPredictor p(dynamics, MatrixXd::Identity(2, 2), InputBounds::zero(2));
  MatrixXd N(2, 2);
  N << 0, 1, 0, 0;
  EXPECT_EQ(p.remainder(), N);
  VectorXd lo(2), hi(2), dl(2), du(2);
  lo << 1, -1;
  hi << 2, 3;
  p.derivative(0.0, lo, hi, dl, du);
  // lower_1 = -2 * 1 - 1 * 3 = -5 (x2 at its upper bound); upper_1 = -2 * 2 - 1 * (-1) = -3.
  // lower_2 = 0.5 * 1 - 3 * (-1) = 3.5;                      upper_2 = 0.5 * 2 - 3 * 3 = -8.
  EXPECT_DOUBLE_EQ(dl(0), -5.0);
  EXPECT_DOUBLE_EQ(du(0), -3.0);
  EXPECT_DOUBLE_EQ(dl(1), 3.5);
  EXPECT_DOUBLE_EQ(du(1), -8.0);
}

TEST(PolytopicPredictor, TimeVaryingInputIsEvaluatedAtTheStepTime) {
  const auto dynamics = UncertainDynamics::polytope(MatrixXd::Constant(1, 1, -1.0),
                                                    {MatrixXd::Zero(1, 1)});
  // d in [0, 0] at t = 0 rising linearly to [1, 2] at t = 2; B = -2 so B^- = 2.
  const auto input = InputBounds::piecewise_linear(
      {0.0, 2.0}, {VectorXd::Zero(1), VectorXd::Constant(1, 1.0)},
      {VectorXd::Zero(1), VectorXd::Constant(1, 2.0)});
  const PolytopicPredictor p(dynamics, MatrixXd::Constant(1, 1, -2.0), input);
  VectorXd dl(1), du(1);
  p.derivative(1.0, VectorXd::Zero(1), VectorXd::Zero(1), dl, du);
  // At t = 1: d in [0.5, 1]; B d in [-2 * 1, -2 * 0.5] = [-2, -1].
  EXPECT_DOUBLE_EQ(dl(0), -2.0);
  EXPECT_DOUBLE_EQ(du(0), -1.0);
}

TEST(PolytopicPredictor, BoundaryRatesBoundEveryAdmissibleVectorField) {
  // Kamke's condition for eq. (IP_main) with any A0 split into M - N: for x in the box with
  // x_i at a bound, every admissible (A0 + sum lambda_j Delta A_j) x + B d is on the right side.
  std::srand(5);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Index n = 1 + trial % 5, m = 1 + trial % 2, vertices = 1 + trial % 4;
    const MatrixXd A0 = MatrixXd::Random(n, n);
    std::vector<MatrixXd> delta;
    for (Eigen::Index v = 0; v < vertices; ++v) delta.push_back(0.5 * MatrixXd::Random(n, n));
    const MatrixXd B = MatrixXd::Random(n, m);
    const VectorXd d_lo = VectorXd::Random(m), d_hi = d_lo + VectorXd::Random(m).cwiseAbs();
    const PolytopicPredictor p(UncertainDynamics::polytope(A0, delta), B,
                               InputBounds::constant(d_lo, d_hi));
    const VectorXd x_lo = VectorXd::Random(n), x_hi = x_lo + VectorXd::Random(n).cwiseAbs();
    VectorXd dl(n), du(n);
    p.derivative(0.0, x_lo, x_hi, dl, du);
    VectorXd lambda = (VectorXd::Random(vertices).array() + 1.0).matrix();
    lambda /= lambda.sum();
    MatrixXd A = A0;
    for (Eigen::Index v = 0; v < vertices; ++v) A += lambda(v) * delta[static_cast<std::size_t>(v)];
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

/// The bounds of remainder_bounds and derivative at a few boxes, as exact bits.
std::vector<double> outputs(const PolytopicPredictor& p, Eigen::Index n) {
  std::vector<double> out;
  std::srand(11);
  for (int box = 0; box < 8; ++box) {
    const VectorXd lo = VectorXd::Random(n), hi = lo + VectorXd::Random(n).cwiseAbs();
    VectorXd l(n), u(n);
    p.remainder_bounds(0.0, 0.1, lo, hi, l, u);
    out.insert(out.end(), l.data(), l.data() + n);
    out.insert(out.end(), u.data(), u.data() + n);
    p.derivative(0.05, lo, hi, l, u);
    out.insert(out.end(), l.data(), l.data() + n);
    out.insert(out.end(), u.data(), u.data() + n);
  }
  return out;
}

TEST(PolytopicPredictor, SizedVertexTermGivesTheBitsOfTheGeneralOne) {
  // n = 3 to 8 compute the vertex term of a polytope or an interval form (the max
  // aggregations) on arrays of their size: the same bits as the loops for any n, in
  // remainder_bounds() and derivative(), over boxes that straddle 0 and boxes on one side of it.
  std::srand(23);
  for (int trial = 0; trial < 240; ++trial) {
    const Eigen::Index n = 3 + trial % 6, count = 1 + trial % 5;
    const Aggregation aggregation = trial % 2 == 0 ? Aggregation::max : Aggregation::max_lemma1;
    const bool interval = trial >= 120;
    const MatrixXd A0 = MatrixXd::Random(n, n), B = MatrixXd::Random(n, 1);
    std::vector<MatrixXd> vertices;
    for (Eigen::Index v = 0; v < count; ++v) vertices.push_back(MatrixXd::Random(n, n));
    const MatrixXd spread = MatrixXd::Random(n, n).cwiseAbs();
    const PolytopicPredictor sized(interval ? UncertainDynamics::interval(A0 - spread, A0 + spread)
                                            : UncertainDynamics::polytope(A0, vertices),
                                   B, scalar_input(-0.1, 0.2), aggregation);
    PolytopicPredictor general = sized;
    PolytopicPredictorTestAccess::use_general_terms(general);
    for (int box = 0; box < 3; ++box) {
      VectorXd lo = VectorXd::Random(n), hi = lo + VectorXd::Random(n).cwiseAbs();
      if (box == 1) lo = lo.cwiseAbs(), hi = lo + VectorXd::Ones(n);   // x >= 0
      if (box == 2) hi = -hi.cwiseAbs(), lo = hi - VectorXd::Ones(n);  // x <= 0
      VectorXd l1(n), u1(n), l2(n), u2(n);
      sized.remainder_bounds(0.0, 0.1, lo, hi, l1, u1);
      general.remainder_bounds(0.0, 0.1, lo, hi, l2, u2);
      EXPECT_EQ(0, std::memcmp(l1.data(), l2.data(), sizeof(double) * n)) << trial;
      EXPECT_EQ(0, std::memcmp(u1.data(), u2.data(), sizeof(double) * n)) << trial;
      sized.derivative(0.05, lo, hi, l1, u1);
      general.derivative(0.05, lo, hi, l2, u2);
      EXPECT_EQ(0, std::memcmp(l1.data(), l2.data(), sizeof(double) * n)) << trial;
      EXPECT_EQ(0, std::memcmp(u1.data(), u2.data(), sizeof(double) * n)) << trial;
    }
  }
}

TEST(PolytopicPredictor, AssignedVerticesGiveTheBoundsOfAFreshPredictor) {
  // A predictor that held other dynamics (and a model error), assigned new ones, gives the bits
  // of one built afresh from UncertainDynamics::polytope, for every aggregation; with fixed-size
  // (2x2) and dynamic vertices, and for the overload that keeps B, the input and aggregation.
  std::srand(3);
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::Index n = trial % 3 == 0 ? 3 : 2, count = 1 + trial % 8;
    const auto aggregation = static_cast<Aggregation>(trial % 3);
    const MatrixXd A0 = MatrixXd::Random(n, n), B = MatrixXd::Random(n, 2);
    std::vector<MatrixXd> vertices;
    for (Eigen::Index v = 0; v < count; ++v) vertices.push_back(MatrixXd::Random(n, n));
    const VectorXd d_lo = -VectorXd::Random(2).cwiseAbs(), d_hi = VectorXd::Random(2).cwiseAbs();
    const auto input = InputBounds::constant(d_lo, d_hi);
    const PolytopicPredictor fresh(UncertainDynamics::polytope(A0, vertices), B, input,
                                   aggregation);

    std::vector<MatrixXd> before{MatrixXd::Random(n, n), MatrixXd::Random(n, n)};
    const auto other_input = InputBounds::constant(-VectorXd::Ones(2), VectorXd::Ones(2));
    auto assigned = PolytopicPredictor::from_vertices(
        MatrixXd::Random(n, n), before, MatrixXd::Random(n, 2), other_input, Aggregation::sum);
    assigned->widen_for_model_error(VectorXd::Ones(n), VectorXd::Ones(n));
    assigned->assign_vertices(A0, vertices, B, input, aggregation);
    EXPECT_EQ(outputs(*assigned, n), outputs(fresh, n)) << trial;

    // Keeping B, the input and the aggregation: only A0 and the vertices change.
    auto kept =
        PolytopicPredictor::from_vertices(MatrixXd::Random(n, n), before, B, input, aggregation);
    kept->widen_for_model_error(VectorXd::Ones(n), VectorXd::Ones(n));
    kept->assign_vertices(A0, vertices);
    EXPECT_EQ(outputs(*kept, n), outputs(fresh, n)) << trial;

    if (n == 2) {
      std::vector<Eigen::Matrix2d> fixed(vertices.begin(), vertices.end());
      auto from_fixed =
          PolytopicPredictor::from_vertices(A0, before, B, other_input, Aggregation::sum);
      from_fixed->assign_vertices(A0, fixed, B, input, aggregation);
      EXPECT_EQ(outputs(*from_fixed, n), outputs(fresh, n)) << trial;
      EXPECT_EQ(outputs(*PolytopicPredictor::from_vertices(A0, fixed, B, input, aggregation), n),
                outputs(fresh, n))
          << trial;
    }
    // The model error is the widening given after the assignment, not the one before.
    const PolytopicPredictor reference(UncertainDynamics::polytope(A0, vertices), B, input,
                                       aggregation);
    PolytopicPredictor widened = reference;
    widened.widen_for_model_error(VectorXd::Constant(n, 0.5), VectorXd::Constant(n, 0.25));
    assigned->widen_for_model_error(VectorXd::Constant(n, 0.5), VectorXd::Constant(n, 0.25));
    VectorXd l(n), u(n), wl(n), wu(n);
    const VectorXd lo = -VectorXd::Ones(n), hi = VectorXd::Ones(n);
    assigned->remainder_bounds(0.0, 0.1, lo, hi, l, u);
    widened.remainder_bounds(0.0, 0.1, lo, hi, wl, wu);
    EXPECT_EQ(l, wl);
    EXPECT_EQ(u, wu);
    reference.remainder_bounds(0.0, 0.1, lo, hi, wl, wu);
    EXPECT_TRUE((l.array() < wl.array()).all() && (u.array() > wu.array()).all());
  }
}

}  // namespace
}  // namespace lpvbox
