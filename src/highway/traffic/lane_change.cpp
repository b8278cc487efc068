#include <lpvbox/errors.hpp>
#include <lpvbox/highway/traffic/lane_change.hpp>
#include <lpvbox/highway/traffic/neighbours.hpp>

#include <array>

namespace lpvbox::highway {

namespace {

const VehicleState* state_of(std::span<const VehicleState> states,
                             const std::optional<std::size_t>& index) {
  return index ? &states[*index] : nullptr;
}

}  // namespace

std::optional<int> lane_change_decision(std::span<const VehicleState> states,
                                        std::span<const int> lanes, std::size_t self,
                                        const Road& road, const AccelerationModel& acceleration,
                                        const LaneChangeRule& rule) {
  LPVBOX_DEMAND(states.size() == lanes.size() && self < states.size());
  const int lane = lanes[self];
  if (road.lane_of(states[self].y) != lane) return std::nullopt;  // still changing lanes

  const auto old_front = front_vehicle(states, lanes, self, lane);
  const auto old_rear = rear_vehicle(states, lanes, self, lane);
  const double self_before = acceleration(self, state_of(states, old_front));
  // The old follower's gain: it gets i's front vehicle as its own (politeness term only).
  double old_rear_gain = 0.0;
  if (old_rear) {
    old_rear_gain = acceleration(*old_rear, state_of(states, old_front)) -
                    acceleration(*old_rear, &states[self]);
  }

  std::optional<int> best;
  double best_gain = 0.0;
  for (const int candidate : std::array<int, 2>{lane - 1, lane + 1}) {
    if (!road.has_lane(candidate)) continue;
    const auto new_front = front_vehicle(states, lanes, self, candidate);
    const auto new_rear = rear_vehicle(states, lanes, self, candidate);
    double new_rear_gain = 0.0;
    if (new_rear) {
      const double after = acceleration(*new_rear, &states[self]);
      if (after < -rule.safe_braking) continue;  // unsafe for the new follower
      new_rear_gain = after - acceleration(*new_rear, state_of(states, new_front));
    }
    const double gain = acceleration(self, state_of(states, new_front)) - self_before +
                        rule.politeness * (new_rear_gain + old_rear_gain);
    if (gain < rule.gain_threshold) continue;
    if (!best || gain > best_gain) {
      best = candidate;
      best_gain = gain;
    }
  }
  return best;
}

}  // namespace lpvbox::highway
