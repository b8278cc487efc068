#pragma once
/// @file
/// Front and rear neighbours on the road. A vehicle belongs to its *target lane* (the lane its
/// lateral controller tracks), for every vehicle including the ego: see driver.hpp for why this
/// is the definition the predictor's LPV form can follow.

#include <lpvbox/highway/traffic/traffic_snapshot.hpp>

#include <cstddef>
#include <optional>
#include <span>

namespace lpvbox::highway {

/// The nearest vehicle strictly ahead of vehicle `self` (larger x) among those other than `self`
/// whose target lane is `lane`; `lanes[j]` is vehicle j's target lane. Ties (equal x) go to the
/// lower index.
[[nodiscard]] std::optional<std::size_t> front_vehicle(std::span<const VehicleState> states,
                                                       std::span<const int> lanes,
                                                       std::size_t self, int lane);

/// The nearest vehicle at or behind vehicle `self` (x <= x_self) in `lane`, `self` excluded.
[[nodiscard]] std::optional<std::size_t> rear_vehicle(std::span<const VehicleState> states,
                                                      std::span<const int> lanes,
                                                      std::size_t self, int lane);

}  // namespace lpvbox::highway
