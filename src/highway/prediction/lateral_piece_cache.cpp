#include "lateral_piece_cache.hpp"

#include <cstring>

namespace lpvbox::highway::detail {

LateralPieceCache::Key LateralPieceCache::make_key(const Eigen::Matrix2d& A0, const Bounds& speed,
                                                   bool rate_form, const ModelBounds& model) {
  Key key{};
  std::memcpy(key.data(), A0.data(), 4 * sizeof(double));
  std::memcpy(key.data() + 4, speed.data(), 2 * sizeof(double));
  key[6] = rate_form ? 1 : 0;
  std::memcpy(key.data() + 7, model.data(), 6 * sizeof(double));
  return key;
}

}  // namespace lpvbox::highway::detail
