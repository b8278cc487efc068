#pragma once
// Internal to the library: the bases of Coordinates::intersect beside a chosen one, for
// predict() without a cache (which has the chosen transform at hand already). Not installed.

#include <lpvbox/transform/metzler_transform.hpp>

#include <Eigen/Core>

#include <vector>

namespace lpvbox::detail {

/// intersection_bases(A0, options) without its first element, given that `chosen` is
/// choose_metzler_transform(A0, options): empty when the chosen one runs alone.
std::vector<MetzlerTransform> further_bases(const Eigen::MatrixXd& A0, const MetzlerTransform& chosen,
                                            const TransformOptions& options);

}  // namespace lpvbox::detail
