#pragma once
/// @file
/// A semidefinite program in the linear-matrix-inequality form that Theorem 1 produces, and the
/// interface a solver implements (CSDP today, see csdp_solver.hpp).
#include <Eigen/Core>

#include <string>
#include <vector>

namespace lpvbox {

/// One nonzero coefficient of an affine matrix function: entry (row, col) of \f$F_{variable}\f$.
/// Only row <= col is stored; the matrix is symmetric by construction. 0-based.
struct SdpEntry {
  Eigen::Index variable = 0;
  Eigen::Index row = 0;
  Eigen::Index col = 0;
  double value = 0.0;
};

/// One block \f$F_0 + \sum_i y_i F_i \succeq 0\f$ of the constraint. A `diagonal` block is a set
/// of scalar linear inequalities (only row == col entries).
struct SdpBlock {
  enum class Kind { dense, diagonal };
  Kind kind = Kind::dense;
  Eigen::Index size = 0;
  /// \f$F_0\f$: size x size (symmetric) for a dense block, size x 1 for a diagonal one.
  Eigen::MatrixXd constant;
  std::vector<SdpEntry> coefficients;
};

/// \f[ \max_{y \in \mathbb{R}^m} c^\top y \quad\text{subject to}\quad
///     F_0^{(b)} + \sum_{i=1}^m y_i F_i^{(b)} \succeq 0 \text{ for every block } b. \f]
/// (CSDP's dual form, with \f$A_i = F_i\f$, \f$C = -F_0\f$, \f$a = -c\f$.)
struct SdpProblem {
  Eigen::Index variable_count = 0;
  Eigen::VectorXd objective;  ///< c
  std::vector<SdpBlock> blocks;
};

/// What the solver concluded.
enum class SdpStatus {
  optimal,           ///< solved to the solver's full accuracy
  reduced_accuracy,  ///< solved, but less accurately than asked
  infeasible,        ///< the LMIs have no solution (a certificate of infeasibility was found)
  unbounded,         ///< the objective is unbounded
  failed,            ///< iteration limit, numerical trouble: no conclusion
};

struct SdpResult {
  SdpStatus status = SdpStatus::failed;
  Eigen::VectorXd solution;  ///< y (meaningful for optimal and reduced_accuracy)
  double objective_value = 0.0;
  int solver_code = -1;  ///< the solver's own return code, for messages
};

/// A semidefinite-programming solver. Implementations must be safe to call from several
/// threads (serialising internally when the underlying library is not reentrant).
class SdpSolver {
 public:
  virtual ~SdpSolver() = default;
  /// Solves `problem`. Malformed problems (wrong sizes, an entry outside its block, a variable
  /// appearing nowhere) are an internal error: they are never handed to the library.
  virtual SdpResult solve(const SdpProblem& problem) const = 0;
  /// Name and version, e.g. "CSDP 6.2.0".
  virtual std::string name() const = 0;
};

}  // namespace lpvbox
