#include <lpvbox/errors.hpp>
#include <lpvbox/highway/traffic/neighbours.hpp>

namespace lpvbox::highway {

std::optional<std::size_t> front_vehicle(std::span<const VehicleState> states,
                                         std::span<const int> lanes, std::size_t self,
                                         int lane) {
  LPVBOX_DEMAND(states.size() == lanes.size() && self < states.size());
  std::optional<std::size_t> best;
  const double x = states[self].x;
  for (std::size_t j = 0; j < states.size(); ++j) {
    if (j == self || lanes[j] != lane || !(states[j].x > x)) continue;
    if (!best || states[j].x < states[*best].x) best = j;
  }
  return best;
}

std::optional<std::size_t> rear_vehicle(std::span<const VehicleState> states,
                                        std::span<const int> lanes, std::size_t self, int lane) {
  LPVBOX_DEMAND(states.size() == lanes.size() && self < states.size());
  std::optional<std::size_t> best;
  const double x = states[self].x;
  for (std::size_t j = 0; j < states.size(); ++j) {
    if (j == self || lanes[j] != lane || !(states[j].x <= x)) continue;
    if (!best || states[j].x > states[*best].x) best = j;
  }
  return best;
}

}  // namespace lpvbox::highway
