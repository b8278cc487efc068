#pragma once
// Internal to the highway predictor: the longitudinal and lateral predictions on the internal
// cache, for predict_traffic and TrafficPredictor (which own a HighwayCache, not a workspace).
// The public predict_longitudinal() and predict_lateral() (their PredictionWorkspace's cache, or
// none) call these; each is defined beside its public function, in longitudinal_model.cpp and
// lateral_model.cpp. Not installed.

#include <lpvbox/highway/prediction/lateral_model.hpp>
#include <lpvbox/highway/prediction/longitudinal_model.hpp>

#include "bicycle_remainder.hpp"
#include "highway_cache.hpp"

#include <vector>

namespace lpvbox::highway::detail {

/// predict_longitudinal() with `cache` (nullptr: none; the same result), for a truth whose
/// position rate is v + omega_x - r with r in [0, lag_rate[k]] on step k (the cos remainder of
/// the bicycle, bicycle_remainder.hpp; empty: none, the LPV form).
LongitudinalTrack predict_longitudinal_on(
    const ObservedVehicle& vehicle, const std::vector<const LongitudinalTrack*>& fronts,
    Eigen::Index steps, const HighwayPredictionOptions& options, HighwayCache* cache,
    const std::vector<std::vector<char>>& present, const std::vector<double>& lag_rate = {});

/// Sets `lateral.y` and `lateral.heading` to the hull of its modes' rows, step by step.
void hull_of_modes(LateralTrack& lateral);

/// predict_lateral() with `cache` (nullptr: a fresh one; the same result), the input box widened
/// by `remainder` (the bicycle's linearisation remainders, bicycle_remainder.hpp; zero: the LPV
/// form as predict_lateral()).
LateralTrack predict_lateral_on(const ObservedVehicle& vehicle, const LongitudinalTrack& own,
                                int lanes, double lane_width, const std::vector<double>& decisions,
                                const HighwayPredictionOptions& options, HighwayCache* cache,
                                const LateralRemainder& remainder = {});

}  // namespace lpvbox::highway::detail
