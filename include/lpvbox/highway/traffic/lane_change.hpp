#pragma once
/// @file
/// The MOBIL-like lane-change rule of the other vehicles (spec/highway.md "Vehicles", after
/// Kesting, Treiber, Helbing 2007 as in highway-env), checked at decision times.
///
/// For vehicle i in lane L, a neighbour lane L' is a candidate when, with n' its new follower and
/// o its old follower (accelerations with a tilde after the change):
/// - safety: \f$\tilde a_{n'} \ge -b_\text{safe}\f$ (the new follower need not brake harder than
///   2 m/s²);
/// - incentive: \f$\tilde a_i - a_i + p\,(\tilde a_{n'} - a_{n'} + \tilde a_o - a_o) \ge
///   \Delta a_\text{th}\f$, politeness p = 0 and threshold 0.2 m/s² by default.
///
/// The accelerations are the drivers' commands before saturation (what they would like to do).
/// Among the candidates the one with the larger incentive wins, the left one on a tie. A vehicle
/// still moving to its target lane (its y in another lane) does not start another change.

#include <lpvbox/highway/traffic/road.hpp>
#include <lpvbox/highway/traffic/traffic_snapshot.hpp>

#include <cstddef>
#include <functional>
#include <optional>
#include <span>

namespace lpvbox::highway {

/// The parameters of the rule (defaults: spec/highway.md).
struct LaneChangeRule {
  double politeness = 0.0;      ///< p
  double gain_threshold = 0.2;  ///< \f$\Delta a_\text{th}\f$ [m/s²]
  double safe_braking = 2.0;    ///< \f$b_\text{safe}\f$ [m/s²]
};

/// The acceleration vehicle `vehicle` would command behind `front` (nullptr: no front vehicle).
using AccelerationModel =
    std::function<double(std::size_t vehicle, const VehicleState* front)>;

/// The lane vehicle `self` changes to now, or nothing. `lanes[j]` is vehicle j's target lane.
[[nodiscard]] std::optional<int> lane_change_decision(std::span<const VehicleState> states,
                                                      std::span<const int> lanes,
                                                      std::size_t self, const Road& road,
                                                      const AccelerationModel& acceleration,
                                                      const LaneChangeRule& rule = {});

}  // namespace lpvbox::highway
