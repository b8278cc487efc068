#pragma once
/// @file
/// The linear matrix inequalities of Theorem 1 of the paper: the decision variables, the matrix
/// \f$\Upsilon\f$, the strict elementwise conditions, their independent re-check, and the
/// normalised semidefinite program that searches for them.
#include <lpvbox/certificate/sdp_problem.hpp>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <string_view>

namespace lpvbox {

/// The decision variables of Theorem 1: ten diagonal \f$2n \times 2n\f$ matrices, each stored as
/// its diagonal (2n numbers).
struct Theorem1Certificate {
  Eigen::VectorXd P, Q, Q_plus, Q_minus, Z_plus, Z_minus, Psi_plus, Psi_minus, Psi, Gamma;

  static constexpr std::size_t matrix_count = 10;
  /// The names of spec/cli.md, in the order of `diagonal(k)`.
  static constexpr std::array<std::string_view, matrix_count> names = {
      "P", "Q", "Q_plus", "Q_minus", "Z_plus", "Z_minus", "Psi_plus", "Psi_minus", "Psi", "Gamma"};
  Eigen::VectorXd& diagonal(std::size_t k);
  const Eigen::VectorXd& diagonal(std::size_t k) const;
  /// All ten diagonals of size 2n, zero.
  static Theorem1Certificate zero(Eigen::Index two_n);
};

/// The predictor of eq. (IP_main) on \f$X = [\underline{x}; \overline{x}]\f$, in the form of the
/// proof of Theorem 1: \f$\dot X = \mathcal{A} X + R_+ X^+ - R_- X^- + \delta\f$, with
/// \f[ R_+ = \begin{bmatrix} 0 & -\Delta A_- \\ 0 & \Delta A_+ \end{bmatrix},\quad
///     R_- = \begin{bmatrix} \Delta A_+ & 0 \\ -\Delta A_- & 0 \end{bmatrix}. \f]
/// For a Metzler centre \f$\mathcal{A} = \mathrm{diag}(A_0, A_0)\f$ (the paper). With the centre
/// split \f$A_0 = M - N\f$ (metzler_transform.hpp) the predictor is
/// \f$\dot{\underline x} = M\underline x - N\overline x + \dots\f$,
/// \f$\dot{\overline x} = M\overline x - N\underline x + \dots\f$, so
/// \f$\mathcal{A} = \begin{bmatrix} M & -N \\ -N & M \end{bmatrix}\f$ and \f$R_\pm\f$ are
/// unchanged; the proof only uses the form of \f$\dot X\f$, so \f$\Upsilon\f$ keeps its blocks.
struct Theorem1Matrices {
  Eigen::MatrixXd linear;   ///< \f$\mathcal{A}\f$, 2n x 2n
  Eigen::MatrixXd R_plus;   ///< \f$R_+\f$, 2n x 2n
  Eigen::MatrixXd R_minus;  ///< \f$R_-\f$, 2n x 2n
  Eigen::Index two_n() const { return linear.rows(); }
};

/// Builds \f$\mathcal{A}, R_\pm\f$ from the split centre \f$M\f$ (Metzler), \f$N \ge 0\f$ (zero
/// for a Metzler centre) and \f$\Delta A_\pm \ge 0\f$. All n x n.
Theorem1Matrices theorem1_matrices(const Eigen::MatrixXd& M, const Eigen::MatrixXd& N,
                                   const Eigen::MatrixXd& delta_plus,
                                   const Eigen::MatrixXd& delta_minus);

/// The symmetric \f$8n \times 8n\f$ matrix of Theorem 1, acting on
/// \f$\xi = [X; X^+; -X^-; \delta]\f$:
/// \f[ \Upsilon = \begin{bmatrix} \Upsilon_{11} & \Upsilon_{12} & \Upsilon_{13} & P
///   \\ \cdot & \Upsilon_{22} & \Upsilon_{23} & Z_+ \\ \cdot & \cdot & \Upsilon_{33} & Z_-
///   \\ P & Z_+ & Z_- & -\Gamma \end{bmatrix}, \f]
/// \f$\Upsilon_{11} = \mathcal{A}^\top P + P\mathcal{A} + Q\f$,
/// \f$\Upsilon_{12} = \mathcal{A}^\top Z_+ + P R_+ + \Psi_+\f$,
/// \f$\Upsilon_{13} = \mathcal{A}^\top Z_- + P R_- + \Psi_-\f$,
/// \f$\Upsilon_{22} = Z_+ R_+ + R_+^\top Z_+ + Q_+\f$,
/// \f$\Upsilon_{23} = Z_+ R_- + R_+^\top Z_- + \Psi\f$,
/// \f$\Upsilon_{33} = Z_- R_- + R_-^\top Z_- + Q_-\f$.
/// Along the predictor, \f$V(X) = X^\top P X + X^\top Z_+ X^+ - X^\top Z_- X^-\f$ has
/// \f$\dot V = \xi^\top \Upsilon \xi - X^\top Q X - X^{+\top} Q_+ X^+ - X^{-\top} Q_- X^-
///   - 2X^\top\Psi_+X^+ + 2X^\top\Psi_-X^- + \delta^\top\Gamma\delta\f$ (tests/certificate).
Eigen::MatrixXd upsilon(const Theorem1Matrices& matrices, const Theorem1Certificate& c);

/// The strict conditions of Theorem 1, one linear row per entry, each required > 0
/// (the minima of the paper expanded): for i = 1..2n, in this order,
/// \f$P_i + Z_{+,i}\f$, \f$P_i + Z_{-,i}\f$, \f$\Gamma_i\f$,
/// \f$Q_i + Q_{\pm,i} + 2\Psi_{\pm,i}\f$ (the four sign combinations: \f$(+,+), (+,-), (-,+),
/// (-,-)\f$). 7 x 2n numbers, grouped by condition.
Eigen::VectorXd strict_rows(const Theorem1Certificate& c);

/// The independent re-check of a certificate, in double precision, from its diagonals alone.
struct CertificateCheck {
  double max_eig_upsilon = 0.0;  ///< largest eigenvalue of \f$\Upsilon\f$ rebuilt by upsilon()
  double min_positivity = 0.0;   ///< smallest of strict_rows()
  /// Bound on the rounding error of max_eig_upsilon (100 eps ||Upsilon||_F); the check demands
  /// max_eig_upsilon <= -rounding_bound so that rounding cannot turn a "no" into a "yes".
  double rounding_bound = 0.0;
  bool passes() const;
};

/// Rebuilds \f$\Upsilon\f$ and the strict rows from `c` and checks them (Eigen's symmetric
/// eigensolver; nothing from the SDP solver is reused). A certificate with the wrong sizes or a
/// non-finite entry fails.
CertificateCheck check_certificate(const Theorem1Matrices& matrices, const Theorem1Certificate& c);

/// The mirror of a certificate under the symmetry of the predictor: with J swapping the lower
/// and upper halves, \f$X \mapsto -JX\f$ maps trajectories of eq. (IP_main) to trajectories,
/// and maps V to the V of \f$P' = JPJ\f$, \f$Z_\pm' = JZ_\mp J\f$, \f$Q_\pm' = JQ_\mp J\f$,
/// \f$\Psi_\pm' = J\Psi_\mp J\f$, \f$Q' = JQJ\f$, \f$\Psi' = J\Psi J\f$, \f$\Gamma' = J\Gamma J\f$.
/// \f$\Upsilon(c') = T\Upsilon(c)T\f$ for a signed permutation T, and the strict rows are
/// permuted, so the conditions hold for c iff they hold for c'.
Theorem1Certificate mirrored(const Theorem1Certificate& c);

/// The SDP's variables: a mirror-symmetric certificate (c = mirrored(c)) has 5 x 2n free
/// entries: P_i, Q_i, Psi_i, Gamma_i for i < n (the upper half equal), and Q_plus, Z_plus,
/// Psi_plus in full (Q_minus, Z_minus, Psi_minus their mirrors). The margin t is the last one.
struct Theorem1Sdp {
  SdpProblem problem;
  Eigen::Index two_n = 0;
  Eigen::Index margin_variable() const { return 5 * two_n; }
  /// The (symmetric) certificate of a solution y.
  Theorem1Certificate certificate(const Eigen::VectorXd& y) const;
};

/// The normalised SDP: maximise t subject to \f$\Upsilon + tI \preceq 0\f$, every strict row
/// \f$\ge t\f$, every diagonal entry in [-1, 1] and \f$t \in [-1, 1]\f$. All conditions of
/// Theorem 1 are homogeneous, so a certificate exists (with \f$\Upsilon \prec 0\f$) iff the
/// optimum t* > 0; the box only fixes the scale. t = 0 with all variables 0 is always feasible.
///
/// The problem is convex and invariant under mirrored(), so the average of an optimum and its
/// mirror is an optimum: the search is restricted to symmetric certificates without loss
/// (half the variables), and for those \f$T\Upsilon T = \Upsilon\f$, so \f$\Upsilon\f$ is
/// block diagonal in the eigenvectors \f$e_a \pm e_b\f$ of T: the 8n x 8n LMI becomes two
/// 4n x 4n ones, \f$V_\pm^\top(\Upsilon + tI)V_\pm \preceq 0\f$ (\f$V_\pm^\top V_\pm = 2I\f$).
Theorem1Sdp theorem1_sdp(const Theorem1Matrices& matrices);

}  // namespace lpvbox
