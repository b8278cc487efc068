#pragma once
// What the tests read of a StepMemo (src/numerics/step_memo.hpp) and spoil in it, to show that a
// prediction takes its kept records.

#include "numerics/step_memo.hpp"

#include <algorithm>

namespace lpvbox::detail {

struct StepMemoTestAccess {
  /// Records stored.
  static Eigen::Index stored(const StepMemo& memo) {
    return static_cast<Eigen::Index>(
        std::count_if(memo.t0s_.begin(), memo.t0s_.end(), [](double t) { return t == t; }));
  }
  /// The record of grid step k when one is stored, or null.
  static double* stored_record(StepMemo& memo, Eigen::Index k) {
    if (k < 0 || k >= memo.capacity_ ||
        !(memo.t0s_[static_cast<std::size_t>(k)] == memo.t0s_[static_cast<std::size_t>(k)]))
      return nullptr;
    return memo.numbers_.data() + k * memo.width_;
  }
};

}  // namespace lpvbox::detail
