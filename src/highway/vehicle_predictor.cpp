#include <lpvbox/errors.hpp>
#include <lpvbox/highway/vehicle_predictor.hpp>

#include "run_model.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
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

namespace detail {

TrafficSetup traffic_setup(const TrafficSnapshot& snapshot, const HighwayPredictionOptions& options) {
  validate(options);
  if (snapshot.lanes < 1) throw InputError("lanes: expected >= 1, got " + std::to_string(snapshot.lanes));
  require(std::isfinite(snapshot.lane_width) && snapshot.lane_width > 0.0, "lane_width", "a number > 0",
          snapshot.lane_width);
  TrafficSetup setup;
  setup.steps = step_count(options.horizon, options.dt);
  setup.decisions = decision_steps(snapshot.t0, static_cast<double>(setup.steps), options.dt, options.decision_period);
  const int decision_count = static_cast<int>(setup.decisions.size());
  const std::size_t n = snapshot.vehicles.size();
  // Lanes each vehicle may target during the horizon.
  setup.lanes.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ObservedVehicle& v = snapshot.vehicles[i];
    const VehicleState& e = v.observation_error;
    if (!(e.x >= 0.0 && e.y >= 0.0 && e.v >= 0.0 && e.heading >= 0.0)) {
      throw InputError("vehicles[" + std::to_string(i) + "].observation_error: expected every entry >= 0");
    }
    setup.lanes[i] = reachable_lanes(v, options.lane_model, snapshot.lanes, decision_count);
  }
  // Front to back: a vehicle's front vehicles are ahead, hence predicted before it.
  setup.order.resize(n);
  std::iota(setup.order.begin(), setup.order.end(), std::size_t{0});
  std::stable_sort(setup.order.begin(), setup.order.end(), [&](std::size_t a, std::size_t b) {
    return snapshot.vehicles[a].state.x > snapshot.vehicles[b].state.x;
  });
  return setup;
}

EgoFront ego_front(const TrafficSnapshot& snapshot, const EgoPlan& plan, Eigen::Index steps,
                   const HighwayPredictionOptions& options) {
  EgoFront ego;
  ego.x0 = plan.states.empty() ? 0.0 : plan.states.front().x;
  ego.track = ego_track(plan, steps, options.dt, options.ego_max_acceleration);
  for (Eigen::Index k = 0; k <= steps; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    ego.lanes.push_back(lane_of(plan.states[ku].y, snapshot.lane_width, snapshot.lanes));
    if (ku < plan.target_lanes.size()) ego.lanes.push_back(plan.target_lanes[ku]);
  }
  std::sort(ego.lanes.begin(), ego.lanes.end());
  ego.lanes.erase(std::unique(ego.lanes.begin(), ego.lanes.end()), ego.lanes.end());
  return ego;
}

std::vector<std::size_t> candidate_fronts(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                                          std::size_t rank, const EgoFront* ego) {
  const std::size_t n = snapshot.vehicles.size();
  const std::size_t i = setup.order[rank];
  const double x = snapshot.vehicles[i].state.x;
  // Candidates ahead, nearest first: the processed vehicles and the ego (index n).
  struct Ahead {
    double x;
    std::size_t index;
    const std::vector<int>* lanes;
  };
  std::vector<Ahead> ahead;
  for (std::size_t r = 0; r < rank; ++r) {
    const std::size_t j = setup.order[r];
    if (snapshot.vehicles[j].state.x > x) ahead.push_back({snapshot.vehicles[j].state.x, j, &setup.lanes[j]});
  }
  if (ego != nullptr && ego->x0 > x) ahead.push_back({ego->x0, n, &ego->lanes});
  std::sort(ahead.begin(), ahead.end(), [](const Ahead& a, const Ahead& b) { return a.x < b.x; });
  // Per lane it may follow: every vehicle ahead that may be in that lane, up to and including
  // the first one that surely stays in it (no vehicle behind that one can be the front).
  std::vector<std::size_t> fronts;
  for (const int lane : setup.lanes[i]) {
    for (const Ahead& a : ahead) {
      if (!contains(*a.lanes, lane)) continue;
      if (std::find(fronts.begin(), fronts.end(), a.index) == fronts.end()) fronts.push_back(a.index);
      if (a.lanes->size() == 1) break;
    }
  }
  return fronts;
}

std::vector<StateBox> predict_vehicle(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                                      std::size_t vehicle_index, std::vector<const LongitudinalTrack*> fronts,
                                      const HighwayPredictionOptions& options, HighwayCache& cache,
                                      LongitudinalTrack& track) {
  const ObservedVehicle& vehicle = snapshot.vehicles[vehicle_index];
  std::stable_sort(fronts.begin(), fronts.end(), [](const LongitudinalTrack* a, const LongitudinalTrack* b) {
    return a->x.front()[0] < b->x.front()[0];
  });
  track = predict_longitudinal(vehicle, fronts, setup.steps, options, &cache);
  const LateralTrack lateral =
      predict_lateral(vehicle, track, snapshot.lanes, snapshot.lane_width, setup.decisions, options, &cache);
  std::vector<StateBox> boxes(static_cast<std::size_t>(setup.steps + 1));
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    boxes[k].x = track.x[k];
    boxes[k].v = track.v[k];
    boxes[k].y = lateral.y[k];
    boxes[k].heading = lateral.heading[k];
  }
  return boxes;
}

}  // namespace detail

TrafficPrediction predict_traffic(const TrafficSnapshot& snapshot, const HighwayPredictionOptions& options) {
  const detail::TrafficSetup setup = detail::traffic_setup(snapshot, options);
  const std::size_t n = snapshot.vehicles.size();
  std::optional<detail::EgoFront> ego;
  if (!snapshot.ego.states.empty()) ego = detail::ego_front(snapshot, snapshot.ego, setup.steps, options);
  std::vector<LongitudinalTrack> tracks(n);
  detail::HighwayCache cache;  // this call's: shared by every vehicle's models
  TrafficPrediction out;
  out.t0 = snapshot.t0;
  out.dt = options.dt;
  out.ids.resize(n);
  out.boxes.resize(n);
  for (std::size_t rank = 0; rank < n; ++rank) {
    const std::size_t i = setup.order[rank];
    std::vector<const LongitudinalTrack*> fronts;
    for (const std::size_t j : detail::candidate_fronts(snapshot, setup, rank, ego ? &*ego : nullptr)) {
      fronts.push_back(j == n ? &ego->track : &tracks[j]);
    }
    out.ids[i] = snapshot.vehicles[i].id;
    out.boxes[i] = detail::predict_vehicle(snapshot, setup, i, std::move(fronts), options, cache, tracks[i]);
  }
  return out;
}

}  // namespace lpvbox::highway
