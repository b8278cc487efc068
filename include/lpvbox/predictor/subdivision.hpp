#pragma once
/// @file
/// Cells of the parameter set for the subdivision method (Method::subdivision): the approach
/// the paper compares with (its reference Leurent 2018, after Adrot 2003). The naive predictor,
/// eq. (IP_direct), runs on the interval hull of \f$A\f$ over each cell and on each sub-box of
/// the initial box; the prediction is the hull of the runs. Sound only when \f$\theta\f$ is
/// constant in time: a time-varying \f$\theta(t)\f$ may cross cells.

#include <lpvbox/interval/interval_matrix.hpp>
#include <lpvbox/model/uncertain_dynamics.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <utility>
#include <vector>

namespace lpvbox {

/// The most naive-predictor runs one subdivision prediction may make:
/// (cells of the parameter set) x split^(uncertain initial states). Above it, predict() throws
/// InputError naming PredictionOptions::split. 10^5 runs of a 1000-step horizon are about 10^8
/// predictor steps.
inline constexpr double max_subdivision_runs = 1e5;

/// One cell \f$C\f$ of the parameter set and the interval hull of \f$A\f$ over it.
struct ParameterCell {
  /// Lattice coordinates of the cell (see ParameterSubdivision).
  std::vector<int> index;
  /// \f$[\underline{A}_C, \overline{A}_C] \ni A(\theta)\f$ for every \f$\theta \in C\f$, pushed
  /// outward by a bound on its rounding error where it is not computed exactly.
  IntervalMatrix hull;
};

/// The cells of the admissible set \f$\{A(\theta)\}\f$ for `split` = s sub-intervals per
/// uncertain dimension. Their union is the whole set.
///
/// **Polytope and affine forms.** \f$A(\lambda) = \sum_{i=1}^N \lambda_i V_i\f$,
/// \f$V_i = A_0 + \Delta A_i\f$, \f$\lambda\f$ in the unit simplex. (The affine form reaches the
/// library as the polytope of its \f$2^p\f$ corners, duplicates removed: UncertainDynamics keeps
/// the vertices, not the terms. The set is the same, \f$A\f$ being affine in \f$\theta\f$; for one
/// parameter the cells are exactly the s sub-ranges of \f$\theta\f$.) The free coordinates
/// \f$\lambda_1..\lambda_{N-1}\f$ are cut into the boxes
/// \f[ C_k = \{\lambda \in \Delta_N : k_i/s \le \lambda_i \le (k_i+1)/s,\ i < N\},
///     \qquad k \in \mathbb{N}^{N-1},\ \textstyle\sum_i k_i \le s - 1, \f]
/// \f$\binom{s+N-2}{N-1}\f$ cells. They cover the simplex: take \f$k_i = \max(0, \lceil
/// s\lambda_i\rceil - 1)\f$; then \f$k_i < s\lambda_i\f$ whenever \f$k_i > 0\f$, so
/// \f$\sum k_i < s\sum\lambda_i \le s\f$ unless every \f$k_i = 0\f$. The hull is exact: entry
/// (r, c) of \f$A\f$ is linear in \f$\lambda\f$, \f$a(\lambda) = v_N + \sum_{i<N}(v_i - v_N)
/// \lambda_i\f$, and its maximum over \f$C_k\f$ is a fractional knapsack with budget
/// \f$b = 1 - \sum_i k_i/s\f$, an integer multiple of 1/s: start at \f$\lambda_i = k_i/s\f$ and
/// raise by a full 1/s the \f$s - \sum k_i\f$ coordinates (at most) with the largest
/// \f$v_i > v_N\f$. Hence the maximum is \f$\frac1s\sum_i m_i v_i\f$ with integers
/// \f$m_i \ge 0\f$, \f$\sum m_i = s\f$ (a vertex of the cell), and the minimum likewise. With
/// s = 1 the single cell's hull is exactly UncertainDynamics::hull().
///
/// **Interval form.** Each uncertain entry's range \f$[\underline{A}_{rc}, \overline{A}_{rc}]\f$
/// (lower < upper) is cut at \f$\beta_j = \underline{A}_{rc} + j(\overline{A}_{rc} -
/// \underline{A}_{rc})/s\f$ (rounded, monotone, \f$\beta_0\f$ and \f$\beta_s\f$ the exact ends, so
/// neighbours share their bound and nothing is lost); a cell is one piece per uncertain entry,
/// \f$s^q\f$ cells for q uncertain entries, and is its own hull.
///
/// The cells are produced one at a time by next(), reusing the caller's ParameterCell: no
/// allocation per cell once the first has been written.
class ParameterSubdivision {
 public:
  /// @throws InputError naming `split` when split < 1 or there are more than
  /// max_subdivision_runs cells.
  ParameterSubdivision(const UncertainDynamics& dynamics, int split);

  /// The number of cells for `split` (as a double: it may be astronomically large), without
  /// building anything: \f$\binom{s+N-2}{N-1}\f$ for N vertices, \f$s^q\f$ for q uncertain
  /// interval entries. Requires split >= 1.
  static double cell_count(const UncertainDynamics& dynamics, int split);
  /// The number of subdivided coordinates: N - 1, or q for the interval form.
  static Eigen::Index cell_dimension(const UncertainDynamics& dynamics);

  double size() const { return count_; }
  Eigen::Index dimension() const { return dimension_; }
  int split() const { return split_; }
  /// For the interval form: the uncertain entries, as (row, column), in the order of
  /// ParameterCell::index.
  const std::vector<std::pair<Eigen::Index, Eigen::Index>>& uncertain_entries() const {
    return entries_;
  }

  /// Writes the next cell into `cell`; false once every cell has been written (then start()
  /// begins again).
  bool next(ParameterCell& cell);
  /// Starts again from the first cell.
  void start() { started_ = false; }

 private:
  bool advance();
  void polytope_hull(IntervalMatrix& hull) const;
  void interval_hull(IntervalMatrix& hull) const;

  bool interval_form_ = false;
  int split_ = 1;
  Eigen::Index n_ = 0;
  Eigen::Index dimension_ = 0;
  double count_ = 1.0;
  bool started_ = false;
  bool done_ = false;
  std::vector<int> k_;  // the lattice coordinates of the current cell
  int k_sum_ = 0;
  // Polytope: V_i = A0 + Delta A_i, and per entry (column-major) the vertices i < N with
  // v_i > v_N by decreasing value and those with v_i < v_N by increasing value.
  std::vector<Eigen::MatrixXd> V_;
  std::vector<std::vector<int>> rising_, falling_;
  mutable std::vector<int> multiplicity_;  // m_i of the current entry
  // The hull of the whole set (the cells' hulls are clipped to it); for the interval form also
  // the cells' template, with the uncertain entries and their breakpoints beta_0..beta_s.
  IntervalMatrix box_;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> entries_;
  std::vector<std::vector<double>> breaks_;
};

/// Breakpoints \f$\beta_0 = lo \le \beta_1 \le \dots \le \beta_s = hi\f$ cutting [lo, hi] into s
/// pieces (rounded to nearest, then made monotone and kept inside [lo, hi]); consecutive pieces
/// share their common bound, so their union is exactly [lo, hi].
std::vector<double> subdivision_breakpoints(double lo, double hi, int split);

}  // namespace lpvbox
