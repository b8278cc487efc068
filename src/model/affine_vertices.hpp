#pragma once
// Internal (not installed): the vertices of an affine parameter box, shared by
// UncertainDynamics::affine (Eigen::MatrixXd) and the highway's lateral pieces (fixed-size
// 2x2, no heap matrix per vertex). The same operations for every matrix type, so the same values.

#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace lpvbox::detail {

/// A(p) = A + sum_j p_j M_j over the box lower_j <= p_j <= upper_j, j < count. `lower(j)`,
/// `upper(j)` and `matrix(j)` give the terms.

/// A at the middle of the box.
template <typename Matrix, typename Lower, typename Upper, typename Term>
Matrix affine_mean(const Matrix& A, std::size_t count, const Lower& lower, const Upper& upper, const Term& matrix) {
  Matrix mean = A;
  for (std::size_t j = 0; j < count; ++j) mean += 0.5 * (lower(j) + upper(j)) * matrix(j);
  return mean;
}

/// A(corner) - centre for every corner of the box (corner bit j: upper_j), sorted by their
/// entries in storage order, duplicates (a zero term, equal corners) removed: O(N log N).
/// Written into `vertices` (its storage reused).
template <typename Matrix, typename Lower, typename Upper, typename Term>
void affine_vertices(const Matrix& A, const Matrix& centre, std::size_t count, const Lower& lower,
                     const Upper& upper, const Term& matrix, std::vector<Matrix>& vertices) {
  const std::size_t corners = std::size_t{1} << count;
  vertices.assign(corners, A - centre);
  for (std::size_t corner = 0; corner < corners; ++corner) {
    for (std::size_t j = 0; j < count; ++j) {
      const double theta = (corner >> j) & 1U ? upper(j) : lower(j);
      vertices[corner] += theta * matrix(j);
    }
  }
  const auto less = [](const Matrix& a, const Matrix& b) {
    if constexpr (Matrix::SizeAtCompileTime != Eigen::Dynamic) {
      // std::lexicographical_compare's comparisons, unrolled for a known size.
      for (Eigen::Index i = 0; i < Matrix::SizeAtCompileTime; ++i) {
        if (a.data()[i] < b.data()[i]) return true;
        if (b.data()[i] < a.data()[i]) return false;
      }
      return false;
    } else {
      return std::lexicographical_compare(a.data(), a.data() + a.size(), b.data(),
                                          b.data() + b.size());
    }
  };
  std::sort(vertices.begin(), vertices.end(), less);
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
}

}  // namespace lpvbox::detail
