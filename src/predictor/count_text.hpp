#pragma once
// How the subdivision's messages write counts of cells and runs, which may be astronomically
// large (they are doubles: binomials and powers of the split).

#include <cstdio>
#include <string>

namespace lpvbox::detail {

/// "1234" for integral values below 1e15, "1.2e+30" for larger ones.
inline std::string count_text(double value) {
  if (value < 1e15) return std::to_string(static_cast<long long>(value));
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

}  // namespace lpvbox::detail
