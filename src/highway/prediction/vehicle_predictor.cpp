#include <lpvbox/errors.hpp>
#include <lpvbox/highway/prediction/vehicle_predictor.hpp>

#include "bicycle_period.hpp"
#include "highway_cache.hpp"
#include "traffic_setup.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>

namespace lpvbox::highway {
namespace {

void require(bool ok, const std::string& field, const std::string& expected, double got) {
  if (!ok) throw InputError(field + ": expected " + expected + ", got " + std::to_string(got));
}

void require_range(const Bounds& b, const std::string& field, bool positive) {
  require(std::isfinite(b[0]) && std::isfinite(b[1]) && b[0] <= b[1], field + "[0]",
          "finite lower <= upper", b[0]);
  require(positive ? b[0] > 0.0 : b[0] >= 0.0, field + "[0]", positive ? "> 0" : ">= 0", b[0]);
}

}  // namespace

void validate(const HighwayPredictionOptions& o) {
  require(std::isfinite(o.dt) && o.dt > 0.0, "dt", "a number > 0", o.dt);
  require(std::isfinite(o.horizon) && o.horizon > 0.0, "horizon", "a number > 0", o.horizon);
  require(std::isfinite(o.omega_x) && o.omega_x >= 0.0, "omega_x", "a number >= 0", o.omega_x);
  require(std::isfinite(o.omega_y) && o.omega_y >= 0.0, "omega_y", "a number >= 0", o.omega_y);
  require_range(o.theta.theta1, "theta.theta1", false);
  require_range(o.theta.theta2, "theta.theta2", false);
  require_range(o.theta.theta3, "theta.theta3", false);
  require_range(o.theta.theta5, "theta.theta5", true);
  require_range(o.theta.theta4_theta5, "theta.theta4_theta5", true);
  require(o.split >= 1, "split", "an integer >= 1", o.split);
  require(std::isfinite(o.jam_distance) && o.jam_distance >= 0.0, "jam_distance", "a number >= 0", o.jam_distance);
  require(std::isfinite(o.time_gap) && o.time_gap >= 0.0, "time_gap", "a number >= 0", o.time_gap);
  require(std::isfinite(o.decision_period) && o.decision_period > 0.0, "decision_period", "a number > 0",
          o.decision_period);
  require(o.lateral_refresh_steps >= 1, "lateral_refresh_steps", "an integer >= 1", o.lateral_refresh_steps);
  require(std::isfinite(o.ego_max_acceleration) && o.ego_max_acceleration >= 0.0, "ego_max_acceleration",
          "a number >= 0", o.ego_max_acceleration);
  require(o.max_acceleration > 0.0, "max_acceleration", "a number > 0 (infinity: no saturation)",
          o.max_acceleration);
  require(std::isfinite(o.lateral_min_speed) && o.lateral_min_speed > 0.0, "lateral_min_speed", "a number > 0",
          o.lateral_min_speed);
  require(
      std::isfinite(o.bicycle_period) && o.bicycle_period >= 0.0 && o.bicycle_period <= o.horizon,
      "bicycle_period", "a number in [0, horizon]", o.bicycle_period);
  if (o.method == Method::subdivision && !o.theta_constant) {
    throw InputError("predictor: subdivision is only sound when each driver's theta is constant in "
                     "time; set theta_constant: true or use novel");
  }
}

TrafficPrediction predict_traffic(const TrafficSnapshot& snapshot, const HighwayPredictionOptions& options) {
  if (options.bicycle_period > 0.0 && !options.bicycle_remainders) {
    validate(options);
    const auto [lpv, period] = detail::split_bicycle_period(options);
    TrafficPrediction out = predict_traffic(snapshot, lpv);
    detail::overlay_period(out, predict_traffic(snapshot, period));
    return out;
  }
  const detail::TrafficSetup setup = detail::traffic_setup(snapshot, options);
  const std::size_t n = snapshot.vehicles.size();
  std::optional<detail::EgoFront> ego;
  if (!snapshot.ego.states.empty()) ego = detail::ego_front(snapshot, snapshot.ego, setup.steps, options);
  std::vector<LongitudinalTrack> tracks(n);
  detail::HighwayCache cache;  // this call's: shared by every vehicle's models (pieces not kept)
  TrafficPrediction out;
  out.t0 = snapshot.t0;
  out.dt = options.dt;
  out.ids.resize(n);
  out.boxes.resize(n);
  out.modes.resize(n);
  for (std::size_t rank = 0; rank < n; ++rank) {
    const std::size_t i = setup.order[rank];
    std::vector<const LongitudinalTrack*> fronts;
    for (const std::size_t j : detail::candidate_fronts(snapshot, setup, rank, ego ? &*ego : nullptr)) {
      fronts.push_back(j == n ? &ego->track : &tracks[j]);
    }
    out.ids[i] = snapshot.vehicles[i].id;
    const detail::EgoFront* overtaking =
        ego && detail::ego_may_overtake(snapshot, setup, i, *ego) ? &*ego : nullptr;
    tracks[i] = detail::vehicle_track(snapshot, setup, i, fronts, overtaking, options, cache);
    detail::VehicleBoxes boxes =
        detail::bicycle_vehicle(snapshot, setup, i, fronts, overtaking, tracks[i], options, cache);
    out.boxes[i] = std::move(boxes.boxes);
    out.modes[i] = std::move(boxes.modes);
  }
  return out;
}

}  // namespace lpvbox::highway
