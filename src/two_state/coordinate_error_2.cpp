#include "coordinate_error_2.hpp"

#include <array>
#include <cstring>

namespace lpvbox::detail {

const TransformError& remembered_rows(const MetzlerTransform& transform, const char* hint) {
  struct Entry {
    Eigen::MatrixXd S, S_inverse;
    TransformError rows;
    bool filled = false;
  };
  constexpr std::size_t slots = 4;
  thread_local std::array<Entry, slots> entries;
  thread_local std::size_t next = 0;
  const auto same_bits = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() &&
           std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) ==
               0;
  };
  for (const Entry& entry : entries) {
    if (entry.filled && same_bits(entry.S, transform.S) &&
        same_bits(entry.S_inverse, transform.S_inverse)) {
      return entry.rows;
    }
  }
  Entry& entry = entries[next];
  next = (next + 1) % slots;
  entry.filled = false;  // until filled (transform_error may throw)
  entry.S = transform.S;
  entry.S_inverse = transform.S_inverse;
  entry.rows = transform_error(transform, hint);
  entry.filled = true;
  return entry.rows;
}

CoordinateError2 coordinate_error_2(const MetzlerTransform& transform, const TransformError& own,
                                    const Eigen::Matrix2d& A_abs, double d_max) {
  const Eigen::Matrix2d Pa = transform.S_inverse.cwiseAbs(), Sa = transform.S.cwiseAbs();
  Eigen::Matrix2d PA;
  for (Eigen::Index i = 0; i < 2; ++i) {
    for (Eigen::Index j = 0; j < 2; ++j) PA(i, j) = Pa(i, 0) * A_abs(0, j) + Pa(i, 1) * A_abs(1, j);
  }
  const double g = rounding::gamma(2 * 2 + 2), g_input = rounding::gamma(2 + 2);
  CoordinateError2 e;
  for (Eigen::Index i = 0; i < 2; ++i) {
    // gamma (PA Sa) + delta PA 1 1^T, summed over the row.
    double row[2];
    for (Eigen::Index j = 0; j < 2; ++j) {
      row[j] = g * (PA(i, 0) * Sa(0, j) + PA(i, 1) * Sa(1, j)) +
               own.delta * (PA(i, 0) * 1.0 + PA(i, 1) * 1.0);
    }
    e.state_rows(i) = (row[0] + row[1]) * (1.0 + 1e-10);
    // gamma(m + 2) (|P| I) 1 d_max.
    e.input_pad(i) =
        g_input * ((Pa(i, 0) * 1.0 + Pa(i, 1) * 0.0) + (Pa(i, 0) * 0.0 + Pa(i, 1) * 1.0)) * d_max;
  }
  return e;
}

}  // namespace lpvbox::detail
