#pragma once
// Internal to the library: the rounding accounting of the novel method's change of coordinates
// (docs/soundness.md section 5, lpvbox::detail::coordinate_error) for 2 states, in fixed size and
// without heap temporaries, for the fixed-size runs (fixed_basis_runner.hpp,
// affine_model_runner.hpp). The same values as the general path's. Not installed.

#include <lpvbox/interval/box.hpp>
#include <lpvbox/interval/interval_arithmetic.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include "../novel_path.hpp"
#include "../prediction_detail.hpp"

#include <Eigen/Core>

namespace lpvbox::detail {

/// transform_error(), which depends on S and S^-1 only, remembered per thread for the last few
/// transforms (the lanes, decisions and pieces of a vehicle use the same one), keyed by the exact
/// bits of S and S^-1: the same values as computing them afresh. `hint` ends the message when it
/// throws.
const TransformError& remembered_rows(const MetzlerTransform& transform, const char* hint);

/// coordinate_error()'s state_rows and input_pad for 2 states and B = I.
struct CoordinateError2 {
  Eigen::Vector2d state_rows, input_pad;
};

/// coordinate_error()'s state_rows and input_pad for 2 states and B = I, its operations written
/// out for 2 x 2 (Eigen's small dynamic products are coefficient-based, with a scalar factor
/// applied to the sum): the same values, without heap temporaries. (`A_abs` bounds |A| over the
/// admissible set, `d_max` the input.)
CoordinateError2 coordinate_error_2(const MetzlerTransform& transform, const TransformError& own,
                                    const Eigen::Matrix2d& A_abs, double d_max);

/// lpvbox::multiply(A, x) (eq. Interval1) for a 2 x 2 A: the operations of its Eigen products
/// (lemma1_product), without heap temporaries.
inline void multiply_2(const Eigen::MatrixXd& A, const Box& x, Eigen::Ref<Eigen::VectorXd> lower,
                       Eigen::Ref<Eigen::VectorXd> upper) {
  LPVBOX_DEMAND(A.rows() == 2 && A.cols() == 2 && x.size() == 2);
  const Eigen::Matrix2d plus = positive_part(A), minus = negative_part(A);
  lemma1_product(plus.data(), minus.data(), 2, 2, x.lower.data(), x.upper.data(), lower, upper);
}

/// z0 = S^-1 x0 as predict() maps the initial box of 2 states: eq. (Interval1), and with
/// `outward` (guaranteed) widened by its rounding, gamma(2n + 2) |S^-1| 1 ||x0||_inf per row
/// (pad_initial_z_box).
inline void initial_z_box(const MetzlerTransform& transform, const Box& x0, bool outward,
                          Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper) {
  multiply_2(transform.S_inverse, x0, lower, upper);
  if (!outward) return;
  const Eigen::Vector2d forward_rows =
      rounding::gamma(2 * 2 + 2) * transform.S_inverse.cwiseAbs().rowwise().sum();
  pad_initial_z_box(forward_rows, x0, lower, upper);
}

}  // namespace lpvbox::detail
