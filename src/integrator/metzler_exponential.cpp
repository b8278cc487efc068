#include <lpvbox/errors.hpp>
#include <lpvbox/integrator/metzler_exponential.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/transform/metzler_split.hpp>

#include "../numerical_checks.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace lpvbox {
namespace {

/// Lower and upper bounds of a nonnegative matrix.
template <typename Matrix>
struct Nonnegative {
  Matrix lower, upper;
};

/// Rounding of a computed nonnegative value v that approximates a nonnegative exact value with
/// relative error at most g: the exact value lies in [v (1 - g), v (1 + g)] up to underflow.
template <typename Matrix>
void widen(Nonnegative<Matrix>& a, double g, double absolute) {
  a.lower = (a.lower * (1.0 - g)).array() - absolute;
  a.lower = a.lower.cwiseMax(0.0);
  a.upper = (a.upper * (1.0 + g)).array() + absolute;
}

/// Product of nonnegative enclosures: every term is nonnegative, so lower * lower and
/// upper * upper bound the product, each within gamma(m) of its computed value.
template <typename Matrix>
Nonnegative<Matrix> multiply(const Nonnegative<Matrix>& a, const Nonnegative<Matrix>& b) {
  const int m = static_cast<int>(a.lower.cols());
  Nonnegative<Matrix> c;
  if constexpr (Matrix::RowsAtCompileTime != Eigen::Dynamic) {
    // Fixed size: coefficient-based, without the GEMM kernel's blocking set-up.
    c = {a.lower.lazyProduct(b.lower), a.upper.lazyProduct(b.upper)};
  } else {
    c = {a.lower * b.lower, a.upper * b.upper};
  }
  widen(c, rounding::gamma(m + 2), rounding::underflow(m + 2));
  return c;
}

/// Enclosure of e^x for x in [x_lower, x_upper], 0 <= x <= 1/2 (positive Taylor terms).
void enclose_scalar_exp(double x_lower, double x_upper, double& lower, double& upper) {
  constexpr int order = 24;
  double term_lower = 1.0, term_upper = 1.0, sum_lower = 1.0, sum_upper = 1.0;
  for (int k = 1; k <= order; ++k) {
    term_lower = rounding::down(rounding::down(term_lower * x_lower) / k);
    term_upper = rounding::up(rounding::up(term_upper * x_upper) / k);
    sum_lower = rounding::down(sum_lower + term_lower);
    sum_upper = rounding::up(sum_upper + term_upper);
  }
  // Tail: sum_{k > order} x^k / k! <= term_order * x / (order + 1) / (1 - x / (order + 2)).
  const double tail = term_upper * x_upper / (order + 1) / (1.0 - x_upper / (order + 2));
  lower = sum_lower;
  upper = rounding::up(sum_upper + rounding::up(2.0 * tail));
}

/// enclose_metzler_exponential() with K' stored in `Matrix` (a stack matrix for small J).
template <typename Matrix>
MetzlerExponential enclose(const Eigen::MatrixXd& J, double h_lower, double h_upper) {
  using Nonnegative = Nonnegative<Matrix>;
  const Eigen::Index m = J.rows();
  const double c = std::max(0.0, -J.diagonal().minCoeff());

  // K' = [[J + cI, I], [0, cI]] >= 0; J_ii + c is rounded, so it is bracketed.
  Nonnegative shifted{Matrix::Zero(2 * m, 2 * m), Matrix::Zero(2 * m, 2 * m)};
  for (Eigen::Index j = 0; j < m; ++j) {
    for (Eigen::Index i = 0; i < m; ++i) {
      if (i == j) {
        const double v = J(i, i) + c;
        shifted.lower(i, i) = std::max(0.0, rounding::down(v));
        shifted.upper(i, i) = std::max(0.0, rounding::up(v));
      } else {
        shifted.lower(i, j) = shifted.upper(i, j) = J(i, j);
      }
    }
    shifted.lower(j, m + j) = shifted.upper(j, m + j) = 1.0;
    shifted.lower(m + j, m + j) = shifted.upper(m + j, m + j) = c;
  }
  if (c != 0.0) {  // c is exact, but c rounded up for the bottom block is harmless and simpler
    for (Eigen::Index j = 0; j < m; ++j) shifted.upper(m + j, m + j) = rounding::up(c);
  }

  // Scale X = K' h / 2^s so that ||X||_inf <= 1/2 (powers of two scale exactly).
  const double norm = shifted.upper.rowwise().sum().maxCoeff() * h_upper * (1.0 + 4 * rounding::unit);
  // A step with ||K'|| dt <= 500 neither overflows e^{K' dt} nor squares it more than ~10 times.
  const double step_limit = 500.0 / shifted.upper.rowwise().sum().maxCoeff();
  if (!std::isfinite(norm)) {
    throw detail::ScaleError(
        "guaranteed integrator: the step is too long for the dynamics (||J|| dt = " +
            std::to_string(norm) + ")",
        "shorten PredictionOptions::horizon (at most 1e8 steps)", step_limit);
  }
  int s = 0;
  while (std::ldexp(norm, -s) > 0.5) ++s;
  const double scale_lower = std::ldexp(h_lower, -s), scale_upper = std::ldexp(h_upper, -s);
  Nonnegative X{shifted.lower * scale_lower, shifted.upper * scale_upper};
  widen(X, rounding::gamma(1), 0.0);
  const double x_norm = X.upper.rowwise().sum().maxCoeff();
  LPVBOX_DEMAND(x_norm <= 0.5 * (1.0 + 1e-12));

  // Taylor series of e^X with nonnegative terms; the tail's entries are bounded by
  // sum_{k > q} ||X||^k / k! (every entry of X^k is at most ||X||_inf^k).
  constexpr int order = 20;
  const Matrix identity = Matrix::Identity(2 * m, 2 * m);
  Nonnegative term{identity, identity};
  Nonnegative sum{identity, identity};
  double norm_power = 1.0;
  for (int k = 1; k <= order; ++k) {
    term = multiply(term, X);
    term.lower /= k;
    term.upper /= k;
    widen(term, rounding::gamma(1), 0.0);
    sum.lower += term.lower;
    sum.upper += term.upper;
    norm_power = norm_power * x_norm / k;
  }
  widen(sum, rounding::gamma(order + 1), 0.0);
  const double tail = 2.0 * norm_power * x_norm / (order + 1) / (1.0 - x_norm / (order + 2));
  sum.upper.array() += tail;

  // e^{-c h / 2^s} = 1 / e^{c h / 2^s}, with c h / 2^s <= ||X|| <= 1/2 (c is on K' diagonal).
  double e_lower = 1.0, e_upper = 1.0;
  if (c > 0.0) {
    double x_lo = rounding::down(c * scale_lower), x_hi = rounding::up(c * scale_upper);
    x_lo = std::max(0.0, x_lo);
    double exp_lo = 1.0, exp_hi = 1.0;
    enclose_scalar_exp(x_lo, x_hi, exp_lo, exp_hi);
    e_lower = rounding::down(1.0 / exp_hi);
    e_upper = rounding::up(1.0 / exp_lo);
  }
  Nonnegative E{sum.lower * e_lower, sum.upper * e_upper};
  widen(E, rounding::gamma(1), 0.0);
  for (int k = 0; k < s; ++k) E = multiply(E, E);
  if (!E.upper.allFinite()) {
    throw detail::ScaleError("guaranteed integrator: e^{J dt} overflows",
                             "shorten PredictionOptions::horizon (at most 1e8 steps)", step_limit);
  }

  MetzlerExponential out;
  out.exp_lower = E.lower.topLeftCorner(m, m);
  out.exp_upper = E.upper.topLeftCorner(m, m);
  out.phi_lower = E.lower.topRightCorner(m, m);
  out.phi_upper = E.upper.topRightCorner(m, m);
  return out;
}

}  // namespace

MetzlerExponential enclose_metzler_exponential(const Eigen::MatrixXd& J, double h_lower, double h_upper) {
  LPVBOX_DEMAND(J.rows() == J.cols() && is_metzler(J) && J.allFinite());
  LPVBOX_DEMAND(std::isfinite(h_lower) && std::isfinite(h_upper) && 0.0 <= h_lower &&
                h_lower <= h_upper);
  // K' is 2m x 2m: for m = 2 and m = 4 (the integrator's J of a 2-state model, without and
  // with its cross part) a fixed-size matrix, without a heap temporary per product.
  if (J.rows() == 2) return enclose<Eigen::Matrix4d>(J, h_lower, h_upper);
  if (J.rows() == 4) return enclose<Eigen::Matrix<double, 8, 8>>(J, h_lower, h_upper);
  return enclose<Eigen::MatrixXd>(J, h_lower, h_upper);
}

}  // namespace lpvbox
