#pragma once
// Internal to the library: the numbers in messages and rationales. Not installed.

#include <array>
#include <charconv>
#include <string>

namespace lpvbox::detail {

/// `value` with 4 significant digits, the text of printf's "%.4g" (and of an ostream at
/// precision 4), without a stream: predict() writes a few into every chosen basis's rationale.
inline std::string format_4g(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                    std::chars_format::general, 4);
  return std::string(buffer.data(), result.ptr);
}

}  // namespace lpvbox::detail
