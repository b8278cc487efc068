#include "numerics/format_number.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace {

std::string printf_4g(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

TEST(FormatNumber, MatchesPrintfFourSignificantDigits) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const double v : {0.0, -0.0, 1.0, -2.5, 0.1, 1.0 / 3.0, 12345.678, 1e-5, 0.00012345, 9.99951,
                         1e300, -1e-300, 4.9e-324, 1e15, inf, -inf}) {
    EXPECT_EQ(lpvbox::detail::format_4g(v), printf_4g(v)) << v;
  }
  EXPECT_EQ(lpvbox::detail::format_4g(1.0 / 3.0), "0.3333");
  EXPECT_EQ(lpvbox::detail::format_4g(1e-5), "1e-05");
  EXPECT_EQ(lpvbox::detail::format_4g(std::nan("")), "nan");
}

}  // namespace
