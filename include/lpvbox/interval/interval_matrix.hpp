#pragma once
/// @file
/// Interval matrices [lower, upper] of R^{n x m}.

#include <Eigen/Core>

namespace lpvbox {

/// The set \f$\{A : \underline{A} \le A \le \overline{A}\}\f$ (elementwise).
struct IntervalMatrix {
  Eigen::MatrixXd lower;
  Eigen::MatrixXd upper;

  bool contains(const Eigen::MatrixXd& A) const {
    return A.rows() == lower.rows() && A.cols() == lower.cols() &&
           (lower.array() <= A.array()).all() && (A.array() <= upper.array()).all();
  }
  bool is_valid() const {
    return lower.rows() == upper.rows() && lower.cols() == upper.cols() &&
           (lower.array() <= upper.array()).all();
  }
};

}  // namespace lpvbox
