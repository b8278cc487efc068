#pragma once
// Bit-for-bit comparison of predictions, for the tests of what must not change a single bit
// (a PredictionCache's memos).

#include <lpvbox/prediction.hpp>

#include <cstring>

namespace lpvbox::test_support {

inline bool same_bits(const TimeSeries& a, const TimeSeries& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

/// Every bound and tube of two predictions, bit for bit.
inline bool same_bits(const Prediction& a, const Prediction& b) {
  if (!same_bits(a.lower, b.lower) || !same_bits(a.upper, b.upper)) return false;
  if (a.tube_lower.has_value() != b.tube_lower.has_value()) return false;
  return !a.tube_lower ||
         (same_bits(*a.tube_lower, *b.tube_lower) && same_bits(*a.tube_upper, *b.tube_upper));
}

}  // namespace lpvbox::test_support
