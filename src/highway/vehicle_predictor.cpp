#include <lpvbox/errors.hpp>
#include <lpvbox/highway/vehicle_predictor.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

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

bool contains(const std::vector<int>& lanes, int lane) {
  return std::find(lanes.begin(), lanes.end(), lane) != lanes.end();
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
  require(std::isfinite(o.lateral_min_speed) && o.lateral_min_speed > 0.0, "lateral_min_speed", "a number > 0",
          o.lateral_min_speed);
  if (o.method == Method::subdivision && !o.theta_constant) {
    throw InputError("predictor: subdivision is only sound when each driver's theta is constant in "
                     "time; set theta_constant: true or use novel");
  }
}

TrafficPrediction predict_traffic(const TrafficSnapshot& snapshot, const HighwayPredictionOptions& options) {
  validate(options);
  if (snapshot.lanes < 1) throw InputError("lanes: expected >= 1, got " + std::to_string(snapshot.lanes));
  require(std::isfinite(snapshot.lane_width) && snapshot.lane_width > 0.0, "lane_width", "a number > 0",
          snapshot.lane_width);
  const Eigen::Index steps = step_count(options.horizon, options.dt);
  const std::vector<double> decisions =
      decision_steps(snapshot.t0, static_cast<double>(steps), options.dt, options.decision_period);
  const int decision_count = static_cast<int>(decisions.size());
  const std::size_t n = snapshot.vehicles.size();

  // Lanes each vehicle may target during the horizon; the ego's from its plan.
  std::vector<std::vector<int>> lanes(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ObservedVehicle& v = snapshot.vehicles[i];
    const VehicleState& e = v.observation_error;
    if (!(e.x >= 0.0 && e.y >= 0.0 && e.v >= 0.0 && e.heading >= 0.0)) {
      throw InputError("vehicles[" + std::to_string(i) + "].observation_error: expected every entry >= 0");
    }
    lanes[i] = reachable_lanes(v, options.lane_model, snapshot.lanes, decision_count);
  }
  const bool has_ego = !snapshot.ego.states.empty();
  LongitudinalTrack ego;
  std::vector<int> ego_lanes;
  if (has_ego) {
    ego = ego_track(snapshot.ego, steps, options.dt, options.ego_max_acceleration);
    for (Eigen::Index k = 0; k <= steps; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      ego_lanes.push_back(lane_of(snapshot.ego.states[ku].y, snapshot.lane_width, snapshot.lanes));
      if (ku < snapshot.ego.target_lanes.size()) ego_lanes.push_back(snapshot.ego.target_lanes[ku]);
    }
    std::sort(ego_lanes.begin(), ego_lanes.end());
    ego_lanes.erase(std::unique(ego_lanes.begin(), ego_lanes.end()), ego_lanes.end());
  }

  // Front to back: a vehicle's front vehicles are ahead, hence predicted before it.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return snapshot.vehicles[a].state.x > snapshot.vehicles[b].state.x;
  });
  std::vector<LongitudinalTrack> tracks(n);
  TrafficPrediction out;
  out.t0 = snapshot.t0;
  out.dt = options.dt;
  out.ids.resize(n);
  out.boxes.resize(n);
  for (std::size_t rank = 0; rank < n; ++rank) {
    const std::size_t i = order[rank];
    const ObservedVehicle& vehicle = snapshot.vehicles[i];
    // Candidates ahead, nearest first: the processed vehicles and the ego.
    struct Ahead {
      double x;
      const LongitudinalTrack* track;
      const std::vector<int>* lanes;
    };
    std::vector<Ahead> ahead;
    for (std::size_t r = 0; r < rank; ++r) {
      const std::size_t j = order[r];
      if (snapshot.vehicles[j].state.x > vehicle.state.x) ahead.push_back({snapshot.vehicles[j].state.x, &tracks[j], &lanes[j]});
    }
    if (has_ego && snapshot.ego.states.front().x > vehicle.state.x) {
      ahead.push_back({snapshot.ego.states.front().x, &ego, &ego_lanes});
    }
    std::sort(ahead.begin(), ahead.end(), [](const Ahead& a, const Ahead& b) { return a.x < b.x; });
    // Per lane it may follow: every vehicle ahead that may be in that lane, up to and including
    // the first one that surely stays in it (no vehicle behind that one can be the front).
    std::vector<const LongitudinalTrack*> fronts;
    for (const int lane : lanes[i]) {
      for (const Ahead& a : ahead) {
        if (!contains(*a.lanes, lane)) continue;
        if (std::find(fronts.begin(), fronts.end(), a.track) == fronts.end()) fronts.push_back(a.track);
        if (a.lanes->size() == 1) break;
      }
    }
    std::stable_sort(fronts.begin(), fronts.end(), [](const LongitudinalTrack* a, const LongitudinalTrack* b) {
      return a->x.front()[0] < b->x.front()[0];
    });
    tracks[i] = predict_longitudinal(vehicle, fronts, steps, options);
    const LateralTrack lateral =
        predict_lateral(vehicle, tracks[i], snapshot.lanes, snapshot.lane_width, decisions, options);
    out.ids[i] = vehicle.id;
    auto& boxes = out.boxes[i];
    boxes.resize(static_cast<std::size_t>(steps + 1));
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      boxes[k].x = tracks[i].x[k];
      boxes[k].v = tracks[i].v[k];
      boxes[k].y = lateral.y[k];
      boxes[k].heading = lateral.heading[k];
    }
  }
  return out;
}

}  // namespace lpvbox::highway
