#include <lpvbox/errors.hpp>
#include <lpvbox/highway/prediction/lane_frames.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace lpvbox::highway {

LaneSet followed_lane_set(int target_lane, LaneModel model, int lanes) {
  if (target_lane < 0 || target_lane >= lanes) {
    throw InputError("target_lane: expected a lane in [0, " + std::to_string(lanes - 1) +
                     "], got " + std::to_string(target_lane));
  }
  LaneSet out;
  const auto push = [&](int lane) {
    if (lane >= 0 && lane < lanes) out.lanes[out.count++] = lane;
  };
  if (model == LaneModel::all) push(target_lane - 1);
  push(target_lane);
  if (model == LaneModel::right || model == LaneModel::all) push(target_lane + 1);
  return out;
}

std::vector<int> followed_lanes(int target_lane, LaneModel model, int lanes) {
  const LaneSet set = followed_lane_set(target_lane, model, lanes);
  return {set.begin(), set.end()};
}

std::vector<double> decision_steps(double t0, double horizon_steps, double dt, double period) {
  std::vector<double> out;
  double m = std::ceil(t0 / period - 1e-9);
  for (;; m += 1.0) {
    double tau = (m * period - t0) / dt;
    const double nearest = std::round(tau);
    if (std::abs(tau - nearest) < 1e-6) tau = nearest;
    if (tau < 0.0) continue;
    if (tau >= horizon_steps) break;
    out.push_back(tau);
  }
  return out;
}

std::vector<int> reachable_lanes(const ObservedVehicle& vehicle, LaneModel model, int lanes,
                                 int decisions) {
  std::vector<int> out = followed_lanes(vehicle.target_lane, model, lanes);
  if (!vehicle.lane_changes) return out;
  for (int d = 0; d < decisions; ++d) {
    const std::vector<int> now = out;
    for (const int lane : now) {
      for (const int next : {lane - 1, lane + 1}) {
        if (next >= 0 && next < lanes && std::find(out.begin(), out.end(), next) == out.end()) {
          out.push_back(next);
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

int lane_of(double y, double lane_width, int lanes) {
  const double lane = std::round(y / lane_width);
  return static_cast<int>(std::clamp(lane, 0.0, static_cast<double>(lanes - 1)));
}

}  // namespace lpvbox::highway
