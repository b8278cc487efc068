#pragma once
// The spectral abscissa max Re lambda(A): the stability margin that the change of coordinates,
// the certificate's diagnosis and the random systems all score matrices by. One definition so
// that the three agree to the bit on the same matrix.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <cmath>

namespace lpvbox::detail {

/// \f$\max \mathrm{Re}\,\lambda(A)\f$ of a square A (eigenvalues only, no eigenvectors);
/// -infinity for the empty matrix, which has no eigenvalue.
inline double spectral_abscissa(const Eigen::MatrixXd& A) {
  if (A.size() == 0) return -INFINITY;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(A, /*computeEigenvectors=*/false);
  return solver.eigenvalues().real().maxCoeff();
}

}  // namespace lpvbox::detail
