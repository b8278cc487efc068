#pragma once
// Internal to the library: the one place where a run-time dimension picks the routine compiled
// for it (the guaranteed step, the vertex term, the intersection's back-maps). Not installed.

#include <Eigen/Core>

#include <type_traits>

namespace lpvbox::detail {

/// `sized(std::integral_constant<int, N>{})` for n = N in [Low, High], else `any()`.
template <int Low, int High, typename Sized, typename Any>
decltype(auto) with_size(Eigen::Index n, Sized&& sized, Any&& any) {
  if constexpr (Low > High) {
    return any();
  } else {
    if (n == Low) return sized(std::integral_constant<int, Low>{});
    return with_size<Low + 1, High>(n, sized, any);
  }
}

}  // namespace lpvbox::detail
