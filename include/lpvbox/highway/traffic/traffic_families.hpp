#pragma once
/// @file
/// The traffic families of issue 19 (docs/planner.md, "Traffic families"), on which the robust
/// planner is measured (bench/measure_planner_families) and tested: 20 s episodes, the ego in
/// lane 1 at x = 0 and 25 m/s, random traffic ahead with lane changes (`traffic`, spec/highway.md),
/// the novel predictor, lane model `model`, every other field the Scenario default.

#include <lpvbox/highway/traffic/scenario.hpp>

#include <array>
#include <cstdint>
#include <string_view>

namespace lpvbox::highway {

/// highway-env's densities 1 and 2 on its 3-lane road with 10 vehicles and its default 4-lane
/// road with 50.
enum class TrafficFamily {
  d80,  ///< 3 lanes, 10 vehicles, 80 m per lane; the default target speeds {20, 25, 30} m/s
  d40,  ///< 3 lanes, 10 vehicles, 40 m per lane; target speeds {10, 15, 20, 25, 30} m/s
  l85,  ///< 4 lanes, 50 vehicles, 85 m per lane; the default target speeds
  l42,  ///< 4 lanes, 50 vehicles, 42 m per lane; target speeds {10, ..., 30} m/s
};

/// Every family, in the order of docs/planner.md's tables.
inline constexpr std::array<TrafficFamily, 4> kTrafficFamilies{
    TrafficFamily::d80, TrafficFamily::d40, TrafficFamily::l85, TrafficFamily::l42};

/// "D80", "D40", "L85", "L42" (also the scenario's name).
[[nodiscard]] std::string_view to_string(TrafficFamily family);

/// The episode of `family` drawn from `seed`.
[[nodiscard]] Scenario traffic_family_scenario(TrafficFamily family, std::uint64_t seed);

}  // namespace lpvbox::highway
