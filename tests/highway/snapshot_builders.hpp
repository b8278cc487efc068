#pragma once
// Builders of observed vehicles for the highway tests (the predictor, the traffic predictor, the
// planner, the lateral model): a vehicle on a lane's centre, heading along the road.

#include <lpvbox/highway/traffic/traffic_snapshot.hpp>

namespace lpvbox::highway::testing {

/// Vehicle `id` on the centre of `lane` (lanes 4 m wide, lane 0 at y = 0), at x with speed v,
/// heading 0, targeting that lane, with desired speed v0 (v by default), no lane changes.
inline ObservedVehicle on_lane(int id, int lane, double x, double v, double v0 = -1.0) {
  ObservedVehicle o;
  o.id = id;
  o.state = {x, 4.0 * lane, v, 0.0};
  o.target_lane = lane;
  o.desired_speed = v0 < 0.0 ? v : v0;
  return o;
}

}  // namespace lpvbox::highway::testing
