#pragma once
/// @file
/// The change of coordinates of lemmas 2-3 that brings the polytope centre \f$A_0\f$ to a form
/// the polytopic predictor (eq. IP_main) can use.

#include <lpvbox/model/uncertain_dynamics.hpp>
#include <lpvbox/transform/rotating_frame.hpp>

#include <Eigen/Core>

#include <string>
#include <string_view>
#include <vector>

namespace lpvbox {

/// Which change of coordinates was chosen.
enum class TransformMethod {
  identity,     ///< A0 is already Metzler: S = I.
  eigen,        ///< A0 diagonalisable with real eigenvalues: S from its eigenvectors, S^-1 A0 S diagonal.
  real_jordan,  ///< complex eigenvalues a +- ib: real block-diagonal form, blocks [[a, b], [-b, a]].
  split,        ///< no transformation: A0 = M - N split in the model's own coordinates.
  /// The real Jordan basis S followed by the rotation R(t) of each pair (time-varying,
  /// issue 18): \f$w = R(t)^T S^{-1} (x - x_c)\f$ has the centre D, the diagonal of real parts.
  rotating,
  /// The real Schur basis (issue 23): \f$A_0 = U T U^T\f$, U orthogonal, T quasi-upper-
  /// triangular, each 2x2 block of a pair brought to [[a, b], [-b, a]] by its own real
  /// Jordan basis. Its symmetric mode has abscissa max Re(lambda) for real eigenvalues and
  /// cond(S) = 1 then; only among intersection_bases() (choose_metzler_transform does not
  /// pick it).
  schur,
};

std::string_view to_string(TransformMethod method);

/// \f$z = S^{-1}(x - x_c)\f$ and the split of the transformed centre \f$S^{-1} A_0 S = M - N\f$,
/// with \f$M\f$ Metzler and \f$N \ge 0\f$ zero on the diagonal.
///
/// With \f$N \ne 0\f$ the predictor uses the exact crosswise bounds
/// \f$\dot{\underline z} = M\underline z - N\overline z + \dots\f$,
/// \f$\dot{\overline z} = M\overline z - N\underline z + \dots\f$, sound because \f$M\f$ is Metzler
/// and \f$N(\overline z - z) \ge 0\f$. The linear part of the predictor on
/// \f$(\underline z, \overline z)\f$ is then \f$\begin{bmatrix} M & -N \\ -N & M\end{bmatrix}\f$,
/// whose eigenvalues are those of \f$M - N\f$ (similar to \f$A_0\f$) and of \f$M + N\f$: the
/// symmetric mode. For a 2x2 block \f$[[a, b], [-b, a]]\f$, \f$M + N = [[a, |b|], [|b|, a]]\f$
/// has eigenvalues \f$a \pm |b|\f$, so the split predictor is stable iff \f$a + |b| < 0\f$.
struct MetzlerTransform {
  TransformMethod method = TransformMethod::identity;
  Eigen::MatrixXd S;             ///< columns: the new basis, in original coordinates
  Eigen::MatrixXd S_inverse;
  Eigen::MatrixXd transformed_A0;  ///< S^-1 A0 S
  Eigen::MatrixXd metzler_part;    ///< M: transformed_A0 with negative off-diagonal entries zeroed
  Eigen::MatrixXd remainder;       ///< N = M - transformed_A0 >= 0
  double condition_number = 1.0;   ///< 2-norm condition number of S
  /// Largest real part of the eigenvalues of M + N (the symmetric mode); < 0 means the linear part
  /// of the predictor is Hurwitz.
  double symmetric_mode_abscissa = 0.0;
  /// Why this transformation was chosen, in a sentence.
  std::string rationale;
  /// The rotation of `rotating` (empty otherwise). Then `metzler_part` is its D (the diagonal
  /// of real parts), `remainder` is 0 and `symmetric_mode_abscissa` is the largest real part:
  /// the linear part of the rotating predictor.
  RotatingFrame frame;

  /// True when R(t) varies (method rotating).
  bool is_time_varying() const { return method == TransformMethod::rotating; }
  /// True for eigen, real_jordan, rotating and schur (S != I); identity and split keep the
  /// coordinates.
  bool changes_coordinates() const;
  /// The admissible set in the predictor's coordinates: \f$S^{-1} A(\theta) S\f$ when the
  /// coordinates change, the set itself otherwise (no rounding from multiplying by I).
  UncertainDynamics apply(const UncertainDynamics& dynamics) const;
  /// True when N = 0 up to rounding (every entry <= 1e-12 max(1, |S^-1 A0 S|_max)).
  bool is_metzler() const;
};

/// Options of the choice.
struct TransformOptions {
  /// Candidates whose S has a larger 2-norm condition number are not considered.
  double max_condition_number = 1e8;
  /// Relative tolerance for "an eigenvalue is real" and "A0 is defective".
  double tolerance = 1e-9;
  /// Whether the time-varying `rotating` candidate may be chosen (callers with their own
  /// treatment of oscillatory pieces, such as the highway's lateral model, turn it off).
  bool time_varying = true;
};

/// Chooses the change of coordinates for \f$A_0\f$ (the rule is documented in
/// docs/architecture.md):
/// 1. A0 Metzler: identity.
/// 2. Otherwise every candidate that applies is built: `split` (always), `eigen` (real
///    eigenvalues, diagonalisable, cond(S) bounded), `real_jordan` (complex eigenvalues,
///    diagonalisable, cond(S) bounded). Among the candidates whose symmetric mode is Hurwitz
///    (abscissa \f$\alpha < 0\f$), the one with the smallest cond(S) / |\f$\alpha\f$| is chosen:
///    for a bounded input the steady-state width of a cooperative linear system scales like
///    1/|\f$\alpha\f$|, and mapping back with Lemma 1 widens it by up to cond(S).
/// 3. With `time_varying`, the `rotating` candidate (A0 has a complex pair, its real Jordan
///    basis applies, and A0 is Hurwitz: abscissa max Re(lambda) < 0) is chosen instead when no
///    static candidate is Hurwitz, or when its cond(S) / |alpha| is less than a quarter of the
///    best static one's (clearly more stable: its width comes with wrapping factors of up to 2
///    that the static candidates do not have).
/// 4. When no candidate is Hurwitz but some S-based one applies, the one with the smallest
///    abscissa (the predictor may diverge; A0 itself may not be Hurwitz).
/// @throws NumericalError when A0 is not Metzler, no S-based candidate applies (defective or
///   ill-conditioned A0) and the direct split is unstable; the message says what to try.
MetzlerTransform choose_metzler_transform(const Eigen::MatrixXd& A0,
                                          const TransformOptions& options = {});

/// The bases that PredictionOptions::coordinates `intersect` runs in at once (issue 23): the
/// chosen one (choose_metzler_transform) first, then every other candidate whose symmetric
/// mode (for `rotating`: its centre D) is Hurwitz, in the order `split`, `eigen`,
/// `real_jordan` (only where no `rotating` basis joins: the same S, whose rotation removes the
/// coupling |b| that the static one pays), `schur` (only where the eigenbasis is missing or has
/// cond(S) > 10), `rotating` (with `time_varying` only), each with its cond(S) within
/// `max_condition_number`. Only the chosen one when it is `identity` (A0 Metzler) or not
/// Hurwitz.
/// @throws as choose_metzler_transform.
std::vector<MetzlerTransform> intersection_bases(const Eigen::MatrixXd& A0,
                                                 const TransformOptions& options = {});

/// Builds one specific candidate (for tests and for users who want to force a method).
/// @throws NumericalError when that method does not apply to A0.
MetzlerTransform make_metzler_transform(const Eigen::MatrixXd& A0, TransformMethod method,
                                        const TransformOptions& options = {});

}  // namespace lpvbox
