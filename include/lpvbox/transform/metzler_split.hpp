#pragma once
/// @file
/// The split of a matrix into its Metzler part and a nonnegative remainder.

#include <Eigen/Core>

namespace lpvbox {

/// \f$A = M - N\f$ with \f$M\f$ Metzler (A with its negative off-diagonal entries set to 0) and
/// \f$N \ge 0\f$, zero on the diagonal. The one definition used by the change of coordinates,
/// the polytopic predictor and the certificate, so that all three see the same M and N.
struct MetzlerSplit {
  Eigen::MatrixXd metzler_part;  ///< M
  Eigen::MatrixXd remainder;     ///< N

  explicit MetzlerSplit(const Eigen::MatrixXd& A);
  /// Splits `A` into this object's storage (no allocation when A has the size of the last one).
  void assign(const Eigen::MatrixXd& A);
  /// True when A is Metzler (N = 0 exactly).
  bool is_exact() const { return (remainder.array() == 0.0).all(); }
};

/// True when every off-diagonal entry of A is nonnegative.
bool is_metzler(const Eigen::MatrixXd& A);

}  // namespace lpvbox
