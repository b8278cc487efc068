#include "lateral_piece_cache.hpp"

#include <cstring>

namespace lpvbox::highway::detail {

LateralPieceCache::Key LateralPieceCache::make_key(const Eigen::Matrix2d& A0, const Bounds& speed,
                                                   bool rate_form, const Bounds& input,
                                                   const std::array<double, 5>& theta_and_sinc) {
  Key key{};
  std::memcpy(key.data(), A0.data(), 4 * sizeof(double));
  std::memcpy(key.data() + 4, speed.data(), 2 * sizeof(double));
  key[6] = rate_form ? 1 : 0;
  std::memcpy(key.data() + 7, input.data(), 2 * sizeof(double));
  std::memcpy(key.data() + 9, theta_and_sinc.data(), 5 * sizeof(double));
  return key;
}

}  // namespace lpvbox::highway::detail
