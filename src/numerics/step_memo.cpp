#include "step_memo.hpp"

#include <lpvbox/errors.hpp>

#include <algorithm>
#include <cstring>
#include <limits>

namespace lpvbox::detail {

void StepMemo::bind(const std::vector<double>& signature, double dt, Eigen::Index steps,
                    Eigen::Index width) {
  LPVBOX_DEMAND(dt > 0.0 && steps >= 0 && width > 0);
  const Eigen::Index capacity = std::min(steps + 1, max_numbers / width);
  const bool same =
      dt == dt_ && width == width_ && capacity == capacity_ &&
      signature.size() == signature_.size() &&
      (signature.empty() ||  // (memcmp must not see the null data of an empty vector)
       std::memcmp(signature.data(), signature_.data(), signature.size() * sizeof(double)) == 0);
  if (same) return;
  signature_ = signature;
  dt_ = dt;
  width_ = width;
  capacity_ = capacity;
  constexpr double none = std::numeric_limits<double>::quiet_NaN();
  t0s_.assign(static_cast<std::size_t>(capacity), none);
  t1s_.assign(static_cast<std::size_t>(capacity), none);
  numbers_.resize(static_cast<std::size_t>(capacity * width));
}

double* StepMemo::slot_for(double t0, double t1) {
  const Eigen::Index k = index(t0);
  if (k < 0) return nullptr;
  const auto at = static_cast<std::size_t>(k);
  if (t0s_[at] == t0 && t1s_[at] == t1) return numbers_.data() + k * width_;
  if (t0s_[at] == t0s_[at]) return nullptr;  // another interval's (not NaN)
  t0s_[at] = t0;
  t1s_[at] = t1;
  return numbers_.data() + k * width_;
}

}  // namespace lpvbox::detail
