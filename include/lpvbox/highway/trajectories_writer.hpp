#pragma once
/// @file
/// DIR/trajectories.json of `lpvbox highway` (spec/highway.md "Output"):
/// `{"scenario", "dt", "horizon", "predictor", "lanes", "vehicles": [{"id", "role", "theta"}],
/// "truth": {"t": [...], "states": {id: [[x, y, v, psi], ...]}}, "predictions": [{"t0",
/// "boxes": {id: [{"x": [lo, hi], "y": [lo, hi], "v": [lo, hi], "heading": [lo, hi]}, ...]}}]}`.
/// Ids are written as strings (JSON keys); the ego's theta is null; a bound that is not finite
/// (a diverging predictor) is written as null.

#include <lpvbox/highway/simulation.hpp>

#include <filesystem>
#include <string>

namespace lpvbox::highway {

/// The JSON text of trajectories.json for `episode`.
[[nodiscard]] std::string trajectories_to_json(const Episode& episode);

/// Writes DIR/trajectories.json atomically (io::write_file_atomically); DIR must exist.
/// @throws InputError naming the file when it cannot be written.
void write_trajectories(const std::filesystem::path& directory, const Episode& episode);

}  // namespace lpvbox::highway
