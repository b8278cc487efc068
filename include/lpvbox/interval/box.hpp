#pragma once
/// @file
/// Boxes (interval vectors) [lower, upper] of R^n.

#include <Eigen/Core>

namespace lpvbox {

/// A box \f$[\underline{x}, \overline{x}] = \{x : \underline{x} \le x \le \overline{x}\}\f$,
/// the elementwise order of the paper's Section II-A.
struct Box {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;

  Box() = default;
  Box(Eigen::VectorXd lower_bound, Eigen::VectorXd upper_bound)
      : lower(std::move(lower_bound)), upper(std::move(upper_bound)) {}

  /// The degenerate box {x}.
  static Box point(const Eigen::VectorXd& x) { return {x, x}; }

  Eigen::Index size() const { return lower.size(); }
  Eigen::VectorXd width() const { return upper - lower; }
  /// True when lower <= x <= upper elementwise.
  bool contains(const Eigen::VectorXd& x) const {
    return (lower.array() <= x.array()).all() && (x.array() <= upper.array()).all();
  }
  /// True when lower <= upper elementwise (and no entry is NaN).
  bool is_valid() const {
    return lower.size() == upper.size() && (lower.array() <= upper.array()).all();
  }
};

}  // namespace lpvbox
