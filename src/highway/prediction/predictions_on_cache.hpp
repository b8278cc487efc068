#pragma once
// Internal to the highway predictor: the longitudinal and lateral predictions on the internal
// cache, for predict_traffic and TrafficPredictor (which own a HighwayCache, not a workspace).
// The public predict_longitudinal() and predict_lateral() (their PredictionWorkspace's cache, or
// none) call these; each is defined beside its public function, in longitudinal_model.cpp and
// lateral_model.cpp. Not installed.

#include <lpvbox/highway/prediction/lateral_model.hpp>
#include <lpvbox/highway/prediction/longitudinal_model.hpp>

#include "highway_cache.hpp"

#include <vector>

namespace lpvbox::highway::detail {

/// predict_longitudinal() with `cache` (nullptr: none; the same result).
LongitudinalTrack predict_longitudinal_on(const ObservedVehicle& vehicle,
                                          const std::vector<const LongitudinalTrack*>& fronts,
                                          Eigen::Index steps,
                                          const HighwayPredictionOptions& options,
                                          HighwayCache* cache,
                                          const std::vector<std::vector<char>>& present);

/// predict_lateral() with `cache` (nullptr: a fresh one; the same result).
LateralTrack predict_lateral_on(const ObservedVehicle& vehicle, const LongitudinalTrack& own,
                                int lanes, double lane_width, const std::vector<double>& decisions,
                                const HighwayPredictionOptions& options, HighwayCache* cache);

}  // namespace lpvbox::highway::detail
