// The cells of the parameter set for the subdivision method (include/lpvbox/predictor/
// subdivision.hpp): they cover it and their hulls contain A; split = 1 is the whole hull; the
// cell cap. Expected values come from closed forms or from loops written out here, never from
// the code.

#include <lpvbox/errors.hpp>
#include <lpvbox/examples.hpp>
#include <lpvbox/model/uncertain_dynamics.hpp>
#include <lpvbox/predictor/subdivision.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace lpvbox {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::ContainsRegex;
using testing::ThrowsMessage;

std::vector<ParameterCell> all_cells(const UncertainDynamics& dynamics, int split) {
  ParameterSubdivision subdivision(dynamics, split);
  std::vector<ParameterCell> cells;
  ParameterCell cell;
  while (subdivision.next(cell)) cells.push_back(cell);
  return cells;
}

double binomial(int top, int bottom) {
  double b = 1.0;
  for (int j = 1; j <= bottom; ++j) b = b * (top - bottom + j) / j;
  return b;
}

// ---------------------------------------------------------------------------------------------
// Cells.

TEST(ParameterSubdivision, MotivatingExampleCellsAreTheSubRangesOfTheta) {
  // A = -theta, theta in [0.5, 1.5]: cell k is theta in [0.5 + k/s, 0.5 + (k+1)/s].
  const LpvSystem system = examples::motivating_example();
  const UncertainDynamics& dynamics = system.dynamics();
  for (const int s : {1, 2, 3, 4, 7, 8}) {
    const auto cells = all_cells(dynamics, s);
    ASSERT_EQ(static_cast<int>(cells.size()), s);
    EXPECT_EQ(ParameterSubdivision::cell_count(dynamics, s), s);
    for (int k = 0; k < s; ++k) {
      ASSERT_EQ(cells[static_cast<std::size_t>(k)].index, std::vector<int>{k});
      const IntervalMatrix& hull = cells[static_cast<std::size_t>(k)].hull;
      // Up to the outward rounding margin of a mixture of two vertices (a few ulps).
      EXPECT_NEAR(hull.lower(0, 0), -(0.5 + (k + 1.0) / s), 1e-14);
      EXPECT_NEAR(hull.upper(0, 0), -(0.5 + static_cast<double>(k) / s), 1e-14);
    }
    EXPECT_EQ(cells.front().hull.upper(0, 0), -0.5);  // the ends are exact vertex values
    EXPECT_EQ(cells.back().hull.lower(0, 0), -1.5);
  }
}

TEST(ParameterSubdivision, SplitOneIsTheWholeHullExactly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<MatrixXd> vertices;
  for (int i = 0; i < 4; ++i) vertices.push_back(MatrixXd::NullaryExpr(3, 3, [&] { return u(rng); }));
  const auto dynamics = UncertainDynamics::polytope(MatrixXd::NullaryExpr(3, 3, [&] { return u(rng); }),
                                                    vertices);
  const auto cells = all_cells(dynamics, 1);
  ASSERT_EQ(cells.size(), 1U);
  EXPECT_EQ(cells[0].hull.lower, dynamics.hull().lower);
  EXPECT_EQ(cells[0].hull.upper, dynamics.hull().upper);
}

TEST(ParameterSubdivision, RejectsSplitBelowOneAndTooManyCells) {
  const LpvSystem system = examples::motivating_example();
  const UncertainDynamics& dynamics = system.dynamics();
  EXPECT_THAT([&] { ParameterSubdivision(dynamics, 0); },
              ThrowsMessage<InputError>(ContainsRegex("^split: expected an integer >= 1, got 0$")));
  // 16 uncertain entries: 4^16 cells.
  const auto box =
      UncertainDynamics::interval(MatrixXd::Constant(4, 4, -1.0), MatrixXd::Zero(4, 4));
  EXPECT_THAT(
      [&] { ParameterSubdivision(box, 4); },
      ThrowsMessage<InputError>(ContainsRegex("^split: expected at most 100000 cells of the "
                                              "parameter set, got 4294967296 for split 4 over 16 "
                                              "uncertain coordinates \\(lower the split\\)$")));
}

/// Random lambda in the simplex of N vertices: a vertex, a point of a rational grid (cell
/// boundaries included) or a continuous sample.
VectorXd random_lambda(std::mt19937& rng, int N, int split) {
  VectorXd lambda = VectorXd::Zero(N);
  const int kind = *rc::gen::inRange(0, 3);
  if (kind == 0) {
    lambda(*rc::gen::inRange(0, N)) = 1.0;
  } else if (kind == 1) {
    const int total = split * *rc::gen::inRange(1, 4);
    std::uniform_int_distribution<int> pick(0, N - 1);
    for (int j = 0; j < total; ++j) lambda(pick(rng)) += 1.0;
    lambda /= total;
  } else {
    std::exponential_distribution<double> e(1.0);
    for (int i = 0; i < N; ++i) lambda(i) = e(rng);
    lambda /= lambda.sum();
  }
  return lambda;
}

/// Checks, for lambda in the simplex of `V`: some cell contains lambda, and every cell that
/// contains it has A(lambda) = sum_i lambda_i V_i in its hull (up to the rounding of A(lambda)).
void check_covered(const std::vector<ParameterCell>& cells, const std::vector<MatrixXd>& V,
                   const VectorXd& lambda, int split) {
  const auto N = static_cast<int>(V.size());
  MatrixXd A = MatrixXd::Zero(V[0].rows(), V[0].cols());
  double scale = 0.0;
  for (int i = 0; i < N; ++i) {
    A += lambda(i) * V[static_cast<std::size_t>(i)];
    scale = std::max(scale, V[static_cast<std::size_t>(i)].cwiseAbs().maxCoeff());
  }
  const double tol = 1e-13 * (1.0 + scale), lambda_tol = 1e-14;
  int containing = 0;
  for (const auto& cell : cells) {
    RC_ASSERT(static_cast<int>(cell.index.size()) == N - 1);
    bool inside = true;
    for (int i = 0; i + 1 < N; ++i) {
      const double k = cell.index[static_cast<std::size_t>(i)];
      inside = inside && lambda(i) >= k / split - lambda_tol && lambda(i) <= (k + 1) / split + lambda_tol;
    }
    if (!inside) continue;
    ++containing;
    RC_ASSERT(((cell.hull.lower.array() - tol) <= A.array()).all());
    RC_ASSERT((A.array() <= (cell.hull.upper.array() + tol)).all());
  }
  RC_ASSERT(containing >= 1);
}

RC_GTEST_PROP(ParameterSubdivision, PolytopeCellsCoverTheSimplexAndContainA, (unsigned seed)) {
  std::mt19937 rng(seed);
  const auto n = static_cast<Eigen::Index>(*rc::gen::inRange(1, 4));
  const int N = *rc::gen::inRange(1, 6), split = *rc::gen::inRange(1, 6);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const MatrixXd A0 = MatrixXd::NullaryExpr(n, n, [&] { return u(rng); });
  std::vector<MatrixXd> deltas, V;
  for (int i = 0; i < N; ++i) {
    deltas.push_back(MatrixXd::NullaryExpr(n, n, [&] { return u(rng); }));
    V.push_back(A0 + deltas.back());
  }
  const auto dynamics = UncertainDynamics::polytope(A0, deltas);
  const auto cells = all_cells(dynamics, split);
  // binom(s + N - 2, N - 1) cells: the lattice points k >= 0 with sum k <= s - 1.
  RC_ASSERT(static_cast<double>(cells.size()) == binomial(split + N - 2, N - 1));
  RC_ASSERT(ParameterSubdivision::cell_count(dynamics, split) == binomial(split + N - 2, N - 1));
  for (int trial = 0; trial < 20; ++trial) check_covered(cells, V, random_lambda(rng, N, split), split);
  // The cells' hulls make up the whole hull: the extreme vertices are attained exactly.
  MatrixXd lo = cells[0].hull.lower, hi = cells[0].hull.upper;
  for (const auto& cell : cells) {
    RC_ASSERT((cell.hull.lower.array() <= cell.hull.upper.array()).all());
    RC_ASSERT((cell.hull.lower.array() >= dynamics.hull().lower.array()).all());
    RC_ASSERT((cell.hull.upper.array() <= dynamics.hull().upper.array()).all());
    lo = lo.cwiseMin(cell.hull.lower);
    hi = hi.cwiseMax(cell.hull.upper);
  }
  RC_ASSERT(lo == dynamics.hull().lower);
  RC_ASSERT(hi == dynamics.hull().upper);
}

RC_GTEST_PROP(ParameterSubdivision, AffineCellsCoverTheParameterBoxAndContainA, (unsigned seed)) {
  std::mt19937 rng(seed);
  const auto n = static_cast<Eigen::Index>(*rc::gen::inRange(1, 4));
  const int p = *rc::gen::inRange(1, 4), split = *rc::gen::inRange(1, 5);
  std::uniform_real_distribution<double> u(-2.0, 2.0), w(0.0, 1.0);
  const MatrixXd A = MatrixXd::NullaryExpr(n, n, [&] { return u(rng); });
  std::vector<AffineTerm> terms;
  for (int j = 0; j < p; ++j) {
    const double lo = u(rng);
    terms.push_back({"theta" + std::to_string(j), lo, lo + w(rng),
                     MatrixXd::NullaryExpr(n, n, [&] { return u(rng); })});
  }
  const auto dynamics = UncertainDynamics::affine(A, terms);
  std::vector<MatrixXd> V;
  for (const auto& vertex : dynamics.vertices()) V.push_back(dynamics.A0() + vertex);
  const auto cells = all_cells(dynamics, split);
  const auto A_of = [&](const VectorXd& theta) {
    MatrixXd out = A;
    for (int j = 0; j < p; ++j) out += theta(j) * terms[static_cast<std::size_t>(j)].matrix;
    return out;
  };
  for (int trial = 0; trial < 20; ++trial) {
    // theta in the box (corners and edges included), t_j its position in [0, 1] on each range.
    VectorXd t(p);
    for (int j = 0; j < p; ++j) {
      const int kind = *rc::gen::inRange(0, 3);
      t(j) = kind == 0 ? 0.0 : kind == 1 ? 1.0 : w(rng);
    }
    // Barycentric coordinates of A(theta) over the corners: the multilinear weights
    // prod_j (t_j or 1 - t_j), each corner matched to its vertex (duplicates add up).
    VectorXd lambda = VectorXd::Zero(static_cast<Eigen::Index>(V.size()));
    for (int corner = 0; corner < (1 << p); ++corner) {
      VectorXd theta(p);
      double weight = 1.0;
      for (int j = 0; j < p; ++j) {
        const bool high = ((corner >> j) & 1) != 0;
        const auto& term = terms[static_cast<std::size_t>(j)];
        theta(j) = high ? term.range_upper : term.range_lower;
        weight *= high ? t(j) : 1.0 - t(j);
      }
      const MatrixXd Ac = A_of(theta);
      Eigen::Index nearest = 0;
      for (std::size_t i = 0; i < V.size(); ++i) {
        if ((V[i] - Ac).norm() < (V[static_cast<std::size_t>(nearest)] - Ac).norm()) {
          nearest = static_cast<Eigen::Index>(i);
        }
      }
      RC_ASSERT((V[static_cast<std::size_t>(nearest)] - Ac).norm() <= 1e-12 * (1.0 + Ac.norm()));
      lambda(nearest) += weight;
    }
    check_covered(cells, V, lambda, split);
    // And A(theta) itself, computed from theta, is in some cell's hull.
    VectorXd theta(p);
    for (int j = 0; j < p; ++j) {
      const auto& term = terms[static_cast<std::size_t>(j)];
      theta(j) = term.range_lower + t(j) * (term.range_upper - term.range_lower);
    }
    const MatrixXd At = A_of(theta);
    const double tol = 1e-12 * (1.0 + At.cwiseAbs().maxCoeff());
    RC_ASSERT(std::any_of(cells.begin(), cells.end(), [&](const ParameterCell& cell) {
      return ((cell.hull.lower.array() - tol) <= At.array()).all() &&
             (At.array() <= (cell.hull.upper.array() + tol)).all();
    }));
  }
}

RC_GTEST_PROP(ParameterSubdivision, IntervalCellsCoverTheBoxExactly, (unsigned seed)) {
  std::mt19937 rng(seed);
  const auto n = static_cast<Eigen::Index>(*rc::gen::inRange(1, 4));
  const int split = *rc::gen::inRange(1, 4);
  std::uniform_real_distribution<double> u(-2.0, 2.0), w(0.0, 1.0);
  MatrixXd lower(n, n), upper(n, n);
  int uncertain = 0;
  for (Eigen::Index c = 0; c < n; ++c)
    for (Eigen::Index r = 0; r < n; ++r) {
      lower(r, c) = u(rng);
      const bool certain = *rc::gen::inRange(0, 3) == 0;
      upper(r, c) = certain ? lower(r, c) : lower(r, c) + 0.01 + w(rng);
      uncertain += certain ? 0 : 1;
    }
  if (uncertain > 6) return;  // keeps the enumeration small (s^q cells)
  const auto dynamics = UncertainDynamics::interval(lower, upper, lower);
  const auto cells = all_cells(dynamics, split);
  RC_ASSERT(static_cast<double>(cells.size()) == std::pow(split, uncertain));
  for (int trial = 0; trial < 20; ++trial) {
    // An entry at an end, at a breakpoint lo + j (hi - lo)/s, or anywhere in its range.
    MatrixXd A(n, n);
    for (Eigen::Index c = 0; c < n; ++c)
      for (Eigen::Index r = 0; r < n; ++r) {
        const int kind = *rc::gen::inRange(0, 3);
        const double s = kind == 0 ? *rc::gen::inRange(0, 2)
                         : kind == 1 ? static_cast<double>(*rc::gen::inRange(0, split + 1)) / split
                                     : w(rng);
        A(r, c) = std::min(upper(r, c), lower(r, c) + s * (upper(r, c) - lower(r, c)));
      }
    // The cells are their own hulls: exact containment, no tolerance.
    RC_ASSERT(std::any_of(cells.begin(), cells.end(),
                          [&](const ParameterCell& cell) { return cell.hull.contains(A); }));
  }
}

}  // namespace
}  // namespace lpvbox
