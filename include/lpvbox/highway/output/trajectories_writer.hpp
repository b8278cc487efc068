#pragma once
/// @file
/// DIR/trajectories.json of `lpvbox highway` (spec/highway.md "Output"):
/// `{"scenario", "dt", "horizon", "predictor", "lanes", "vehicles": [{"id", "role", "theta"}],
/// "truth": {"t": [...], "states": {id: [[x, y, v, psi], ...]}}, "predictions": [{"t0",
/// "boxes": {id: [{"x": [lo, hi], "y": [lo, hi], "v": [lo, hi], "heading": [lo, hi]}, ...]}}]}`.
/// Ids are written as strings (JSON keys); the ego's theta is null; a bound that is not finite
/// (a diverging predictor) is written as null.
///
/// A scripted episode gets exactly the spec's keys. With the robust planner (issue 6,
/// docs/planner.md), three more:
/// - `"planner"`: `"robust"`, after `"predictor"`;
/// - `"metrics"`: every field of EpisodeMetrics (collisions, first_collision_time,
///   overtake_time, overtake_side, average_speed, decisions, latency_median, latency_max;
///   times in s, speed in m/s), null where there is nothing;
/// - `"plans"`: one per decision, in the order of "predictions",
///   `{"t0", "action", "sequence": [...], "value", "safe", "action_values": {"LANE_LEFT": v,
///   ...}, "constraints": [{"sequence": [...], "id", "t", "box": {"x", "y", "v", "heading"}}],
///   "sequences", "distinct_plans", "latency", "plan": [[x, y, v, psi], ...]}` (PlanDecision's
///   fields) with actions named as to_string(MetaAction); "t" of a constraint is t0 + k dt of
///   its box, "plan" the ego's states along "sequence" at t0 + k dt, k = 0..K of the search
///   horizon.
/// Non-finite numbers (a value of -infinity, a diverging box) are written as null.

#include <lpvbox/highway/episode/episode_metrics.hpp>
#include <lpvbox/highway/episode/simulation.hpp>

#include <filesystem>
#include <string>

namespace lpvbox::highway {

/// The JSON text of trajectories.json for `episode`, with `metrics` as its "metrics".
[[nodiscard]] std::string trajectories_to_json(const Episode& episode,
                                               const EpisodeMetrics& metrics);

/// The same with episode_metrics(episode).
[[nodiscard]] std::string trajectories_to_json(const Episode& episode);

/// Writes DIR/trajectories.json atomically (io::write_file_atomically); DIR must exist.
/// @throws InputError naming the file when it cannot be written.
void write_trajectories(const std::filesystem::path& directory, const Episode& episode);

/// The same with `metrics` (computed once by the caller, e.g. for its console report).
void write_trajectories(const std::filesystem::path& directory, const Episode& episode,
                        const EpisodeMetrics& metrics);

}  // namespace lpvbox::highway
