#pragma once
/// @file
/// Lanes, lane frames and the lanes a vehicle may follow over the horizon
/// (spec/highway.md "Road", "Followed lanes and lane changes").

#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/highway/traffic/traffic_snapshot.hpp>

#include <vector>

namespace lpvbox::highway {

/// Lateral position of the centre of lane L: \f$y_L = L w\f$ (lane 0 leftmost, at y = 0).
inline double lane_center(int lane, double lane_width) { return static_cast<double>(lane) * lane_width; }

/// The lanes the vehicle's controller may track at t0: the target lane (`model`), that lane and
/// the one on its right (`right`), or that lane and both neighbours (`all`), clipped to the road.
/// @throws InputError when the target lane is not a lane of the road.
std::vector<int> followed_lanes(int target_lane, LaneModel model, int lanes);

/// At most three lanes, in order (followed_lane_set()).
struct LaneSet {
  int lanes[3] = {0, 0, 0};
  int count = 0;
  const int* begin() const { return lanes; }
  const int* end() const { return lanes + count; }
};
/// followed_lanes() in place, without an allocation (the per-vehicle predictors ask for every
/// vehicle).
/// @throws InputError when the target lane is not a lane of the road.
LaneSet followed_lane_set(int target_lane, LaneModel model, int lanes);

/// The lane-change decision instants inside the horizon, in units of steps from t0 (not
/// necessarily integers): \f$\tau = (m P - t_0)/dt \in [0, K)\f$ for the integers m, with P the
/// decision period. Values within 1e-6 of an integer are snapped to it.
std::vector<double> decision_steps(double t0, double horizon_steps, double dt, double period);

/// The lanes a vehicle may occupy (target) at some time of the horizon: its followed lanes and,
/// when it may change lanes, every lane reachable by one neighbour move per decision instant.
std::vector<int> reachable_lanes(const ObservedVehicle& vehicle, LaneModel model, int lanes,
                                 int decisions);

/// The lane whose band contains y (clamped to the road).
int lane_of(double y, double lane_width, int lanes);

}  // namespace lpvbox::highway
