#pragma once
/// @file
/// Whether the truth of an episode lies in the boxes predicted for it: box k of the prediction
/// made at decision time t0 against the true state at t0 + k dt, wherever the episode reaches.

#include <lpvbox/highway/episode/simulation.hpp>

#include <optional>
#include <string_view>

namespace lpvbox::highway {

/// Where the truth is farthest outside a box.
struct ContainmentMiss {
  double t0 = 0.0;             ///< time of the prediction [s]
  double t = 0.0;              ///< time of the box [s]
  int id = 0;                  ///< vehicle
  std::string_view component;  ///< "x", "y", "v" or "heading"
  double value = 0.0;          ///< the true value
  double lower = 0.0;
  double upper = 0.0;
  double excess = 0.0;  ///< distance outside [lower, upper] (m, m/s or rad)
};

/// Counts over every (prediction, vehicle, step) whose time the episode reaches.
struct ContainmentReport {
  long long checked = 0;  ///< boxes compared with the truth
  /// Boxes with a component outside by more than the tolerance, or, for a vehicle with modes,
  /// where no mode's box contains the truth (spec/highway.md: the union of the modes does).
  long long outside = 0;
  long long outside_modes = 0;  ///< of `outside`: inside the hull but in no mode
  std::optional<ContainmentMiss> worst;  ///< the largest excess, over all components
};

/// Compares every predicted box, and the union of the modes' boxes, with the truth; with a planner (episode.plans not empty) only the
/// boxes up to the next decision, k <= decision_steps: a prediction assumes the ego follows the
/// sequence just planned, which it does only until it decides again. A component counts as
/// outside when it exceeds its bound by more than `tolerance` (default 1e-9: the truth's own
/// Runge-Kutta error is far below it, and a sound box may be exact).
[[nodiscard]] ContainmentReport check_containment(const Episode& episode,
                                                  double tolerance = 1e-9);

}  // namespace lpvbox::highway
