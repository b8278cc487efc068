#pragma once
/// @file
/// The built-in scenarios A-E of spec/highway.md ("Scenarios"), also shipped as
/// examples/scenarios/{A,B,C,D,E}.json (a test checks that the files read back to these).

#include <lpvbox/highway/traffic/scenario.hpp>

#include <optional>
#include <string_view>
#include <vector>

namespace lpvbox::highway {

/// A, lone target (paper Fig. 3a/3b): 3 lanes; the target in lane 2 at x = 100 m, v = v0 =
/// 23 m/s; the ego in lane 1 at x = 75 m, 25 m/s, idle.
[[nodiscard]] Scenario scenario_lone_target();

/// B, cut-in (Fig. 3c): the target of A; the ego in lane 1 at x = 110 m, 20 m/s, LANE_RIGHT at
/// t = 0, into the target's lane in front of it.
[[nodiscard]] Scenario scenario_cut_in();

/// C, right-hand traffic (Fig. 3d): lane_model right; 2 lanes; the target in lane 0 at
/// x = 100 m, 20 m/s; the ego in lane 1 at x = 60 m, 25 m/s.
[[nodiscard]] Scenario scenario_right_hand_traffic();

/// D, dense traffic: 3 lanes; the ego in lane 1 at x = 0, 20 m/s; 10 random vehicles ahead
/// (traffic {count 10, spacing 80 m}, highway-env's density 1), theta drawn in Pi, lane changes
/// on; seed 7; the default target speeds {20, 25, 30} m/s.
[[nodiscard]] Scenario scenario_dense_traffic();

/// E, dense traffic with a slower ego: D at 40 m per lane (traffic {count 10, spacing 40 m},
/// highway-env's density 2) and the ego's target speeds {10, 15, 20, 25, 30} m/s, so that it can
/// follow traffic that brakes below 20 m/s.
[[nodiscard]] Scenario scenario_dense_traffic_slow_ego();

/// "A", "B", "C", "D", "E".
[[nodiscard]] std::vector<std::string_view> builtin_scenario_names();

/// The built-in scenario of that name, or nothing.
[[nodiscard]] std::optional<Scenario> builtin_scenario(std::string_view name);

}  // namespace lpvbox::highway
