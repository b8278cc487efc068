#pragma once
// Internal to lpvbox_highway: the boxes of a first period with the bicycle's remainders, the
// later ones the LPV form's (HighwayPredictionOptions::bicycle_period). Not installed.

#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/highway/traffic/traffic_snapshot.hpp>

#include <utility>

namespace lpvbox::highway::detail {

/// The two predictions that make one with `options.bicycle_period` > 0: the LPV form over the
/// horizon (bicycle_period 0), and the remainders over the period (its horizon, whole steps).
std::pair<HighwayPredictionOptions, HighwayPredictionOptions> split_bicycle_period(
    const HighwayPredictionOptions& options);

/// Replaces the rows k = 0..K1 of `out` (every vehicle's boxes, and each mode's rows, by the
/// vehicle's box of `period`, whose rows are those of a prediction over K1 steps) with those of
/// `period`. A vehicle without rows in either is left as it is. The same vehicles in the same
/// order: both predictions are of one snapshot.
///
/// Why a mode takes the vehicle's box: `period`'s modes (when it has any) are the lane
/// hypotheses of its own horizon, not those of `out`; each of `out`'s modes follows trajectories
/// of the vehicle, which lie in `period`'s box over those steps.
void overlay_period(TrafficPrediction& out, const TrafficPrediction& period);

}  // namespace lpvbox::highway::detail
