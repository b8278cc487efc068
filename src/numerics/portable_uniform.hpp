#pragma once
// A uniform draw in [0, 1) from std::mt19937_64's bits. std::uniform_real_distribution is
// implemented differently by each standard library, so a seed would not give the same random
// systems, validation runs or traffic everywhere; mt19937_64's output is fixed by the standard.

#include <random>

namespace lpvbox::detail {

/// The top 53 bits of one draw, scaled to [0, 1): every double of the form k 2^-53.
inline double uniform_unit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

}  // namespace lpvbox::detail
