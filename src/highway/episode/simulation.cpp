#include <lpvbox/errors.hpp>
#include <lpvbox/highway/traffic/ego_controller.hpp>
#include <lpvbox/highway/traffic/lane_change.hpp>
#include <lpvbox/highway/traffic/neighbours.hpp>
#include <lpvbox/highway/traffic/road.hpp>
#include <lpvbox/highway/episode/simulation.hpp>
#include <lpvbox/highway/traffic/vehicle_model.hpp>

#include "../../numerics/portable_uniform.hpp"

#include <algorithm>
#include <random>
#include <span>
#include <string>
#include <utility>

namespace lpvbox::highway {

std::string_view to_string(VehicleRole role) {
  switch (role) {
    case VehicleRole::ego:
      return "ego";
    case VehicleRole::target:
      return "target";
    case VehicleRole::other:
      return "other";
  }
  LPVBOX_DEMAND(false);
  return {};
}

namespace {

constexpr double kTrafficGapLow = 0.8;  // factor of the spacing
constexpr double kTrafficGapHigh = 1.2;
constexpr double kTrafficSpeedLow = 20.0;  // desired speeds of random traffic [m/s]
constexpr double kTrafficSpeedHigh = 28.0;

VehicleState on_lane(int lane, double x, double v) {
  return VehicleState{x, Road::lane_center(lane), v, 0.0};
}

/// The traffic between two steps: states, target lanes and the ego's targets.
class World {
 public:
  World(const Scenario& scenario, std::vector<TrafficVehicle> vehicles, int substeps)
      : scenario_(scenario),
        road_{scenario.lanes},
        vehicles_(std::move(vehicles)),
        ego_(scenario.ego.lane, scenario.ego.v, scenario.ego.target_speeds),
        substeps_(substeps) {
    for (const auto& vehicle : vehicles_) {
      states_.push_back(vehicle.initial);
      lanes_.push_back(vehicle.lane);
    }
  }

  [[nodiscard]] const std::vector<VehicleState>& states() const { return states_; }
  [[nodiscard]] const std::vector<int>& lanes() const { return lanes_; }

  [[nodiscard]] const EgoController& ego() const { return ego_; }

  /// The actions the ego takes at the decisions after number `k`, as scripted.
  [[nodiscard]] std::span<const MetaAction> scripted_after(std::size_t k) const {
    const std::span<const MetaAction> script = scenario_.ego.actions;
    return k + 1 < script.size() ? script.subspan(k + 1) : std::span<const MetaAction>{};
  }

  /// A decision (at t = k s): the ego's action, then the lane changes.
  void decide(std::optional<MetaAction> action) {
    if (action) ego_.apply(*action, road_);
    lanes_[0] = ego_.target_lane();
    const AccelerationModel acceleration = [this](std::size_t j, const VehicleState* front) {
      // The ego follows its script; as a follower it is judged as a nominal driver at its
      // target speed (the braking the change would impose on it).
      if (j == 0) return linear_acceleration(kNominalTheta, ego_.target_speed(), states_[0], front);
      return linear_acceleration(*vehicles_[j].theta, vehicles_[j].desired_speed, states_[j],
                                 front);
    };
    std::vector<int> next = lanes_;
    for (std::size_t i = 1; i < vehicles_.size(); ++i) {
      if (!vehicles_[i].lane_changes) continue;
      if (const auto lane = lane_change_decision(states_, lanes_, i, road_, acceleration))
        next[i] = *lane;
    }
    lanes_ = std::move(next);
  }

  /// One step of dt: front vehicles fixed at its start, `substeps_` Runge-Kutta steps.
  void step(double dt) {
    std::vector<std::optional<std::size_t>> fronts(states_.size());
    for (std::size_t i = 1; i < states_.size(); ++i)
      fronts[i] = front_vehicle(states_, lanes_, i, lanes_[i]);
    const TrafficDerivative f = [this, &fronts](std::span<const VehicleState> z,
                                                std::span<VehicleState> dz) {
      dz[0] = bicycle_derivative(z[0], ego_.control(z[0]));
      for (std::size_t i = 1; i < z.size(); ++i) {
        const VehicleState* front = fronts[i] ? &z[*fronts[i]] : nullptr;
        const Control control = driver_control(*vehicles_[i].theta, vehicles_[i].desired_speed,
                                               z[i], front, Road::lane_center(lanes_[i]));
        dz[i] = bicycle_derivative(z[i], control);
      }
    };
    const double h = dt / substeps_;
    for (int k = 0; k < substeps_; ++k) runge_kutta_step(states_, f, h);
  }

  /// What the ego knows at time t0, with its plan over K steps: its current targets, then
  /// `later` at the next decisions (follow_actions).
  [[nodiscard]] TrafficSnapshot snapshot(double t0, std::span<const MetaAction> later,
                                         long long horizon_steps, long long decision_steps,
                                         double dt) const {
    TrafficSnapshot snap;
    snap.t0 = t0;
    snap.lanes = scenario_.lanes;
    snap.lane_width = kLaneWidth;
    for (std::size_t i = 1; i < vehicles_.size(); ++i) {
      ObservedVehicle observed;
      observed.id = vehicles_[i].id;
      observed.state = states_[i];
      observed.target_lane = lanes_[i];
      observed.desired_speed = vehicles_[i].desired_speed;
      observed.lane_changes = vehicles_[i].lane_changes;
      snap.vehicles.push_back(observed);
    }
    snap.ego = follow_actions(vehicles_[0].id, ego_, states_[0], later, horizon_steps,
                              decision_steps, dt, substeps_, road_);
    return snap;
  }

 private:
  const Scenario& scenario_;
  Road road_;
  std::vector<TrafficVehicle> vehicles_;
  EgoController ego_;
  int substeps_;
  std::vector<VehicleState> states_;
  std::vector<int> lanes_;
};

}  // namespace

std::vector<TrafficVehicle> build_traffic(const Scenario& scenario) {
  std::mt19937_64 rng(scenario.seed);
  std::vector<TrafficVehicle> vehicles;
  TrafficVehicle ego;
  ego.id = 0;
  ego.role = VehicleRole::ego;
  ego.initial = on_lane(scenario.ego.lane, scenario.ego.x, scenario.ego.v);
  ego.lane = scenario.ego.lane;
  ego.desired_speed =
      EgoController(scenario.ego.lane, scenario.ego.v, scenario.ego.target_speeds).target_speed();
  vehicles.push_back(ego);

  // The farthest x per lane so far: where the random traffic of that lane starts.
  std::vector<double> cursor(static_cast<std::size_t>(scenario.lanes), scenario.ego.x);
  for (const VehicleSpec& spec : scenario.vehicles) {
    TrafficVehicle vehicle;
    vehicle.id = static_cast<int>(vehicles.size());
    vehicle.role = vehicles.size() == 1 ? VehicleRole::target : VehicleRole::other;
    vehicle.initial = on_lane(spec.lane, spec.x, spec.v);
    vehicle.lane = spec.lane;
    vehicle.desired_speed = spec.v0;
    vehicle.theta = spec.theta ? *spec.theta : ParameterBox::draw(rng);
    vehicle.lane_changes = spec.lane_changes;
    auto& far = cursor[static_cast<std::size_t>(spec.lane)];
    far = std::max(far, spec.x);
    vehicles.push_back(vehicle);
  }
  if (scenario.traffic) {
    for (int n = 0; n < scenario.traffic->count; ++n) {
      TrafficVehicle vehicle;
      vehicle.id = static_cast<int>(vehicles.size());
      vehicle.role = vehicles.size() == 1 ? VehicleRole::target : VehicleRole::other;
      const auto lane = static_cast<int>(rng() % static_cast<std::uint64_t>(scenario.lanes));
      auto& far = cursor[static_cast<std::size_t>(lane)];
      far += scenario.traffic->spacing * (kTrafficGapLow + (kTrafficGapHigh - kTrafficGapLow) *
                                                               lpvbox::detail::uniform_unit(rng));
      const double v0 = kTrafficSpeedLow +
                        (kTrafficSpeedHigh - kTrafficSpeedLow) * lpvbox::detail::uniform_unit(rng);
      vehicle.initial = on_lane(lane, far, v0);
      vehicle.lane = lane;
      vehicle.desired_speed = v0;
      vehicle.theta = ParameterBox::draw(rng);
      vehicle.lane_changes = true;
      vehicles.push_back(vehicle);
    }
  }
  return vehicles;
}

Episode simulate(const Scenario& scenario, const PredictionCallback& predict,
                 const SimulationOptions& options, const RobustPlanner* planner) {
  LPVBOX_DEMAND(options.substeps >= 1);
  const auto total = whole_steps(scenario.duration, scenario.dt);
  const auto horizon = whole_steps(scenario.horizon, scenario.dt);
  const auto per_decision = whole_steps(1.0, scenario.dt);
  // parse_scenario() refuses these; a scenario built in code must respect them too.
  LPVBOX_DEMAND(total && horizon && per_decision);
  if (planner) {
    // Its plans are the truth only with the simulation's own integration of the ego.
    const PlannerOptions& p = planner->options();
    if (p.substeps != options.substeps)
      throw InputError("planner.substeps: expected the simulation's " +
                       std::to_string(options.substeps) + ", got " + std::to_string(p.substeps));
    if (p.prediction.dt != scenario.dt)
      throw InputError("planner.prediction.dt: expected the scenario's dt " +
                       std::to_string(scenario.dt) + ", got " + std::to_string(p.prediction.dt));
    if (p.prediction.decision_period != 1.0)
      throw InputError("planner.prediction.decision_period: expected the simulation's 1 s, got " +
                       std::to_string(p.prediction.decision_period));
  }

  Episode episode;
  episode.scenario = scenario.name;
  episode.dt = scenario.dt;
  episode.horizon = scenario.horizon;
  episode.horizon_steps = *horizon;
  episode.decision_steps = *per_decision;
  episode.lanes = scenario.lanes;
  episode.predictor = scenario.predictor;
  episode.lane_model = scenario.lane_model;
  episode.vehicles = build_traffic(scenario);

  World world(scenario, episode.vehicles, options.substeps);
  for (long long s = 0;; ++s) {
    const double t = static_cast<double>(s) * scenario.dt;
    if (s < *total && s % *per_decision == 0) {
      const auto k = static_cast<std::size_t>(s / *per_decision);
      std::span<const MetaAction> later;
      if (planner) {
        // The planner sees the others before their lane changes of this instant (they depend
        // on the ego's new target lane); the predictor lets them switch lanes at t0.
        PlanDecision decision = planner->decide(
            world.snapshot(t, {}, 0, *per_decision, scenario.dt), world.ego(), world.states()[0]);
        world.decide(decision.action);
        episode.plans.push_back(std::move(decision));
        later = std::span<const MetaAction>(episode.plans.back().sequence).subspan(1);
      } else {
        world.decide(k < scenario.ego.actions.size()
                         ? std::optional<MetaAction>(scenario.ego.actions[k])
                         : std::nullopt);
        later = world.scripted_after(k);
      }
      episode.decision_indices.push_back(s);
      episode.snapshots.push_back(world.snapshot(t, later, *horizon, *per_decision, scenario.dt));
      episode.snapshots.back().lanes_decided = true;  // after world.decide(): the lanes of t
      if (predict) episode.predictions.push_back(predict(episode.snapshots.back()));
    }
    episode.t.push_back(t);
    episode.states.push_back(world.states());
    episode.target_lanes.push_back(world.lanes());
    if (s == *total) break;
    world.step(scenario.dt);
    if (options.progress) options.progress(s + 1, *total);
  }
  return episode;
}

}  // namespace lpvbox::highway
