#pragma once
/// @file
/// Lemma 1 of the paper: products of a (constant or interval) matrix with a box.
///
/// Notation (Section II-A): \f$A^+ = \max(0, A)\f$, \f$A^- = A^+ - A\f$ (both elementwise and
/// nonnegative), so \f$A = A^+ - A^-\f$ and \f$|A| = A^+ + A^-\f$.

#include <lpvbox/interval/box.hpp>
#include <lpvbox/interval/interval_matrix.hpp>

#include <Eigen/Core>

namespace lpvbox {

/// \f$A^+ = \max(0, A)\f$ elementwise.
template <typename Derived>
auto positive_part(const Eigen::MatrixBase<Derived>& a) {
  return a.cwiseMax(typename Derived::Scalar(0));
}

/// \f$A^- = \max(0, -A)\f$ elementwise (so that \f$A = A^+ - A^-\f$).
template <typename Derived>
auto negative_part(const Eigen::MatrixBase<Derived>& a) {
  return (-a).cwiseMax(typename Derived::Scalar(0));
}

/// Eq. (Interval1): for a constant \f$A\f$ and \f$\underline{x} \le x \le \overline{x}\f$,
/// \f[ A^+\underline{x} - A^-\overline{x} \le Ax \le A^+\overline{x} - A^-\underline{x}. \f]
/// The bound is exact: each row's extreme is reached at a corner of the box.
Box multiply(const Eigen::MatrixXd& A, const Box& x);

/// Eq. (Interval2): for \f$\underline{A} \le A \le \overline{A}\f$ and
/// \f$\underline{x} \le x \le \overline{x}\f$,
/// \f[ \underline{A}^+\underline{x}^+ - \overline{A}^+\underline{x}^- - \underline{A}^-\overline{x}^+
///     + \overline{A}^-\overline{x}^- \le Ax \le
///     \overline{A}^+\overline{x}^+ - \underline{A}^+\overline{x}^- - \overline{A}^-\underline{x}^+
///     + \underline{A}^-\underline{x}^-. \f]
Box multiply(const IntervalMatrix& A, const Box& x);

/// Enclosure of \f$\{S^{-1} D S : \underline{D} \le D \le \overline{D}\}\f$ by an interval
/// matrix: entry (i, j) is linear in D, so its exact range is the sum over (k, l) of the range of
/// \f$(S^{-1})_{ik} S_{lj} D_{kl}\f$. Used to carry an interval-matrix model through a change of
/// coordinates.
IntervalMatrix similarity_enclosure(const Eigen::MatrixXd& S_inverse, const IntervalMatrix& D,
                                    const Eigen::MatrixXd& S);

namespace detail {

/// lemma1_product for `Rows` rows known when compiling: each row's four sums over the columns in
/// the same order (the same bits), the rows side by side in fixed-size arrays so that they
/// vectorise (SSE2 pairs of rows; plain arrays were vectorised along the columns instead).
template <int Rows, typename Out>
inline void lemma1_product_rows(const double* __restrict plus, const double* __restrict minus,
                                Eigen::Index cols, const double* __restrict v_lower,
                                const double* __restrict v_upper, Out& lower, Out& upper) {
  using Column = Eigen::Array<double, Rows, 1>;
  using In = Eigen::Map<const Column>;
  Column pl = Column::Zero(), pu = Column::Zero(), ml = Column::Zero(), mu = Column::Zero();
  for (Eigen::Index j = 0; j < cols; ++j) {
    const In p(plus + j * Rows), m(minus + j * Rows);
    pl += p * v_lower[j];
    pu += p * v_upper[j];
    ml += m * v_upper[j];
    mu += m * v_lower[j];
  }
  for (int i = 0; i < Rows; ++i) {
    lower(i) = (pl(i) + 0.0) - ml(i);
    upper(i) = (pu(i) + 0.0) - mu(i);
  }
}

/// Lemma 1's product for a point matrix \f$M = M^+ - M^-\f$ (column-major, rows x cols) and
/// \f$v \in [\underline v, \overline v]\f$: \f$\underline x = M^+\underline v - M^-\overline v\f$,
/// \f$\overline x = M^+\overline v - M^-\underline v\f$, computed with exactly the operations
/// of Eigen's matrix-vector product for these sizes (each row summed from 0 over the columns in
/// order, the first product added to a zeroed result, the second subtracted): the same bits,
/// without its four calls. Not rounded outward (the callers account for the rounding). Rows
/// 3..8 run compiled for their size (time-varying inputs take it in every step of every basis).
template <typename Out>
inline void lemma1_product(const double* __restrict plus, const double* __restrict minus,
                           Eigen::Index rows, Eigen::Index cols, const double* __restrict v_lower,
                           const double* __restrict v_upper, Out& lower, Out& upper) {
  switch (rows) {
    case 3:
      return lemma1_product_rows<3>(plus, minus, cols, v_lower, v_upper, lower, upper);
    case 4:
      return lemma1_product_rows<4>(plus, minus, cols, v_lower, v_upper, lower, upper);
    case 5:
      return lemma1_product_rows<5>(plus, minus, cols, v_lower, v_upper, lower, upper);
    case 6:
      return lemma1_product_rows<6>(plus, minus, cols, v_lower, v_upper, lower, upper);
    case 7:
      return lemma1_product_rows<7>(plus, minus, cols, v_lower, v_upper, lower, upper);
    case 8:
      return lemma1_product_rows<8>(plus, minus, cols, v_lower, v_upper, lower, upper);
    default:
      break;
  }
  for (Eigen::Index i = 0; i < rows; ++i) {
    double pl = 0.0, pu = 0.0, ml = 0.0, mu = 0.0;
    for (Eigen::Index j = 0; j < cols; ++j) {
      pl += plus[i + j * rows] * v_lower[j];
      pu += plus[i + j * rows] * v_upper[j];
    }
    for (Eigen::Index j = 0; j < cols; ++j) {
      ml += minus[i + j * rows] * v_upper[j];
      mu += minus[i + j * rows] * v_lower[j];
    }
    lower(i) = (pl + 0.0) - ml;
    upper(i) = (pu + 0.0) - mu;
  }
}

}  // namespace detail

}  // namespace lpvbox
