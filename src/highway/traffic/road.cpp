#include <lpvbox/highway/traffic/road.hpp>

#include <algorithm>
#include <cmath>

namespace lpvbox::highway {

int Road::lane_of(double y) const {
  // floor(y / w + 1/2): a marking belongs to the lane on its right, as documented.
  const double index = std::floor(y / kLaneWidth + 0.5);
  if (!(index > 0.0)) return 0;  // also NaN: the leftmost lane
  if (index >= static_cast<double>(lanes - 1)) return lanes - 1;
  return static_cast<int>(index);
}

}  // namespace lpvbox::highway
