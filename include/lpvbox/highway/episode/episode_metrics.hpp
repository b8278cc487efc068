#pragma once
/// @file
/// What an episode of `lpvbox highway` achieved (issue 6): collisions of the ego with the true
/// vehicles, the time it needs to overtake the target, its average speed and the planner's
/// decision latency.

#include <lpvbox/highway/episode/simulation.hpp>

#include <optional>
#include <string>

namespace lpvbox::highway {

/// Measured on the truth of an episode.
struct EpisodeMetrics {
  int collisions = 0;  ///< true vehicles whose footprint the ego's overlapped (each counted once)
  std::optional<double> first_collision_time;  ///< [s]
  /// First time the ego's rear is ahead of the target's front [s]; nothing when it never is,
  /// when it already is at t = 0 (nothing to overtake) or when there is no target.
  std::optional<double> overtake_time;
  /// "left" or "right": the side the ego was on when it overtook: its lane (Road::lane_of) left
  /// or right of the target's; in the same lane, its lateral position; nothing at the same y.
  std::optional<std::string> overtake_side;
  /// Of the ego over the episode: the time average of its speed samples joined by straight
  /// lines (trapezoids) [m/s].
  double average_speed = 0.0;
  int decisions = 0;                     ///< planner decisions (0 for a scripted ego)
  std::optional<double> latency_median;  ///< [s], planner only
  std::optional<double> latency_max;     ///< [s], planner only
};

/// The metrics of `episode`, on its samples t_s (a collision between two samples is not seen).
/// Footprints: oriented rectangles kVehicleLength x kVehicleWidth centred on the vehicles'
/// positions along their headings, overlapping by the separating axis test (touching counts).
/// The ego is episode.vehicles[0], the target the vehicle of id 1; the rear of the ego is ahead
/// of the target's front when \f$x_e - l > x_t + l\f$ (l = kVehicleLength / 2, along the road).
[[nodiscard]] EpisodeMetrics episode_metrics(const Episode& episode);

}  // namespace lpvbox::highway
