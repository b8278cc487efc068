#pragma once
// Internal to the library: input bounds whose copies share their last enclosure, so that the
// bases of one intersected prediction (src/prediction_intersect.cpp), which each enclose the
// input over the same step, compute it once. Not installed.

#include <lpvbox/model/input_bounds.hpp>

#include <Eigen/Core>

#include <limits>
#include <memory>

namespace lpvbox::detail {

/// The last InputBounds::enclose() of a set of copies: a function of [t0, t1] alone (the
/// samples are immutable), so returning it again for the same interval gives the same bits.
/// NaN times until the first enclosure: they equal no interval.
struct EnclosureMemo {
  double t0 = std::numeric_limits<double>::quiet_NaN();
  double t1 = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd lower, upper;  // m values, sized once
};

/// The friend of InputBounds that makes such copies.
struct SharedEnclosures {
  /// A copy of `input` with a fresh memo, shared by the copies made from it. Not thread-safe:
  /// for copies used by one thread (the bases of one prediction run in turn).
  static InputBounds of(const InputBounds& input) {
    InputBounds shared = input;
    if (input.is_constant()) return shared;  // its enclosure is its one sample: nothing to share
    shared.memo_ = std::make_shared<EnclosureMemo>();
    shared.memo_->lower.resize(input.dimension());
    shared.memo_->upper.resize(input.dimension());
    return shared;
  }
};

}  // namespace lpvbox::detail
