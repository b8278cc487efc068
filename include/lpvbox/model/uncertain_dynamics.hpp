#pragma once
/// @file
/// The admissible set \f$\{A(\theta) : \theta \in \Pi\}\f$ of an LPV system, in the three forms
/// of spec/model-format.md, reduced to what the two predictors need.

#include <lpvbox/interval/interval_matrix.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace lpvbox {

/// One term \f$\theta_j M_j\f$ of an affine parametrisation, with \f$\theta_j \in [lo_j, hi_j]\f$.
struct AffineTerm {
  std::string param;
  double range_lower = 0.0;
  double range_upper = 0.0;
  Eigen::MatrixXd matrix;
};

/// How the admissible set was given.
enum class DynamicsForm { polytope, affine, interval };

/// The admissible set of state matrices.
///
/// Assumption 3 of the paper: \f$A(\theta) = A_0 + \sum_i \lambda_i(\theta) \Delta A_i\f$ with
/// \f$\lambda\f$ in the unit simplex. The polytopic predictor (eq. IP_main) needs \f$A_0\f$ and
/// two nonnegative matrices \f$\Delta A_\pm\f$ such that, for every admissible
/// \f$\Delta A = A(\theta) - A_0\f$ and every \f$\underline{x} \le x \le \overline{x}\f$,
/// \f[ -\Delta A_+ \underline{x}^- - \Delta A_- \overline{x}^+ \le \Delta A\, x \le
///     \Delta A_+ \overline{x}^+ + \Delta A_- \underline{x}^- \f]
/// (proof of Theorem 1). For a polytope, \f$\Delta A_\pm = \sum_i \Delta A_i^\pm\f$; for an
/// interval matrix \f$[\underline{A}, \overline{A}]\f$, \f$\Delta A_+ = \overline{A} - A_0\f$ and
/// \f$\Delta A_- = A_0 - \underline{A}\f$. The naive predictor (eq. IP_direct) needs the
/// elementwise hull \f$[\underline{A}, \overline{A}]\f$.
class UncertainDynamics {
 public:
  /// Polytope form: \f$A_0\f$ and the vertices \f$\Delta A_i\f$ (N >= 1, all n x n).
  /// @throws InputError on empty vertices, non-square or mismatched shapes, non-finite entries.
  static UncertainDynamics polytope(Eigen::MatrixXd A0, std::vector<Eigen::MatrixXd> vertices);

  /// Affine form \f$A(\theta) = A + \sum_j \theta_j M_j\f$ on a box of parameters; turned into a
  /// polytope over the \f$2^p\f$ corners (duplicates removed), \f$A_0 = A(\theta_{mean})\f$ unless
  /// `A0` is given (non-empty).
  static UncertainDynamics affine(const Eigen::MatrixXd& A, const std::vector<AffineTerm>& terms,
                                  const Eigen::MatrixXd& A0 = {});

  /// Interval form \f$\underline{A} \le A \le \overline{A}\f$. Default \f$A_0\f$ (when `A0` is
  /// empty): \f$\underline{A}\f$ with each negative off-diagonal entry raised to
  /// \f$\min(0, \overline{A}_{ij})\f$, the Metzler matrix of the box nearest its lower corner.
  static UncertainDynamics interval(Eigen::MatrixXd lower, Eigen::MatrixXd upper,
                                    Eigen::MatrixXd A0 = {});

  /// The same set seen in coordinates \f$z = S^{-1} x\f$: \f$S^{-1} A(\theta) S\f$. Vertices are
  /// mapped exactly; an interval form is enclosed by `similarity_enclosure` (Lemma 1).
  UncertainDynamics similarity(const Eigen::MatrixXd& S, const Eigen::MatrixXd& S_inverse) const;

  DynamicsForm form() const { return form_; }
  Eigen::Index dimension() const { return A0_.rows(); }
  /// The polytope centre \f$A_0\f$.
  const Eigen::MatrixXd& A0() const { return A0_; }
  /// The vertices \f$\Delta A_i\f$ (empty for the interval form).
  const std::vector<Eigen::MatrixXd>& vertices() const { return vertices_; }
  /// \f$\Delta A_+ \ge 0\f$ of eq. IP_main.
  const Eigen::MatrixXd& delta_plus() const { return delta_plus_; }
  /// \f$\Delta A_- \ge 0\f$ of eq. IP_main.
  const Eigen::MatrixXd& delta_minus() const { return delta_minus_; }
  /// The elementwise hull \f$[\underline{A}, \overline{A}]\f$ used by eq. IP_direct.
  const IntervalMatrix& hull() const { return hull_; }

 private:
  UncertainDynamics() = default;
  void finish_polytope();

  DynamicsForm form_ = DynamicsForm::polytope;
  Eigen::MatrixXd A0_;
  std::vector<Eigen::MatrixXd> vertices_;
  Eigen::MatrixXd delta_plus_;
  Eigen::MatrixXd delta_minus_;
  IntervalMatrix hull_;
};

}  // namespace lpvbox
