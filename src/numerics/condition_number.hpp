#pragma once
// The 2-norm condition number of a change of coordinates S: how much S^-1 (.) S can amplify
// errors. The transform limits it and the random systems draw bases under a bound on it.

#include <Eigen/Core>
#include <Eigen/SVD>

#include <limits>

namespace lpvbox::detail {

/// \f$\sigma_{max}(S) / \sigma_{min}(S)\f$ of a non-empty matrix; +infinity when S is singular
/// (sigma_min = 0), where the quotient would be undefined for S = 0.
inline double condition_number(const Eigen::MatrixXd& S) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(S);
  const auto& sigma = svd.singularValues();
  const double smallest = sigma(sigma.size() - 1);
  return smallest > 0.0 ? sigma(0) / smallest : std::numeric_limits<double>::infinity();
}

}  // namespace lpvbox::detail
