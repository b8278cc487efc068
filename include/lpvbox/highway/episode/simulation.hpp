#pragma once
/// @file
/// The true traffic simulation of an episode (spec/highway.md "Vehicles"): every vehicle a
/// kinematic bicycle (vehicle_model.hpp), the others driven by the paper's linear controller with
/// their true theta (driver.hpp) and optional MOBIL-like lane changes (lane_change.hpp), the ego
/// by its script of meta-actions (ego_controller.hpp).
///
/// **Time.** Steps of dt (1/15 s), each integrated by `substeps` classical Runge-Kutta steps of
/// the coupled closed loop (controllers evaluated at every stage); the front vehicles are fixed
/// at the start of a step. A decision time is every 1 s (t = 0, 1, 2, ... before the end); there,
/// in this order: the ego takes its scripted action (with a planner: the planner decides on the
/// others as they are before this instant's lane changes, which depend on the ego's new target
/// lane — the predictor lets every vehicle with lane changes switch at t0 — and the ego takes
/// its decision's action), every vehicle with lane changes on decides on the states at that
/// time (all at once, so the order of the vehicles does not matter), then the ego builds a
/// TrafficSnapshot and calls the prediction callback.
///
/// **The ego's plan.** The ego reacts to nobody, so its states over the horizon follow from its
/// state and its script alone: the snapshot's EgoPlan is the ego integrated by itself with the
/// same scheme (follow_actions(), ego_controller.hpp), which equals the truth bit for bit; with
/// a planner it follows the decision's sequence, then IDLE. Nor does it brake for anyone: a script
/// that drives it into a slower vehicle makes the two overlap (there is no collision handling; the
/// planner of issue 6 chooses actions that avoid it).

#include <lpvbox/highway/traffic/driver.hpp>
#include <lpvbox/highway/planning/robust_planner.hpp>
#include <lpvbox/highway/traffic/scenario.hpp>
#include <lpvbox/highway/traffic/traffic_snapshot.hpp>

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lpvbox::highway {

/// The role of a vehicle in the output (spec/highway.md "Output").
enum class VehicleRole {
  ego,     ///< the vehicle that predicts
  target,  ///< the first other vehicle (drawn blue in the pictures)
  other,   ///< every other vehicle
};

/// "ego", "target", "other".
[[nodiscard]] std::string_view to_string(VehicleRole role);

/// A vehicle of an episode with every random draw made.
struct TrafficVehicle {
  int id = 0;
  VehicleRole role = VehicleRole::other;
  VehicleState initial;                   ///< on its lane's centre, heading 0
  int lane = 0;                           ///< initial target lane
  double desired_speed = 0.0;             ///< v0 (the ego: its initial target speed)
  std::optional<DriverParameters> theta;  ///< true theta; nothing for the ego
  bool lane_changes = false;
};

/// The vehicles of `scenario`: index 0 the ego (id 0), then the listed vehicles (ids 1, 2, ...;
/// the first is the target), then the random traffic.
///
/// Random draws, from one std::mt19937_64 seeded with `scenario.seed`, in this order: theta of
/// each listed vehicle that has none (ParameterBox::draw), then for each traffic vehicle its lane
/// (uniform), its gap behind the previous vehicle of that lane, spacing times a factor uniform in
/// [0.8, 1.2] (the first of a lane: behind the farthest listed vehicle of the lane, or the ego's
/// x), its desired speed uniform in [20, 28] m/s (it starts at it) and its theta. Traffic
/// vehicles have lane changes on.
[[nodiscard]] std::vector<TrafficVehicle> build_traffic(const Scenario& scenario);

/// The prediction the ego makes at a decision time (highway::predict_traffic in the command).
using PredictionCallback = std::function<TrafficPrediction(const TrafficSnapshot&)>;

/// Options that do not change the truth's definition.
struct SimulationOptions {
  /// Runge-Kutta steps per simulation step (10: local errors of order (dt/10)^5).
  int substeps = 10;
  /// Called after each step with (steps done, steps in all); for a progress display only.
  std::function<void(long long, long long)> progress;
};

/// A whole episode: the truth at every step, and at every decision the snapshot and the
/// prediction.
struct Episode {
  std::string scenario;
  double dt = 0.0;
  double horizon = 0.0;
  long long horizon_steps = 0;   ///< K = horizon / dt
  long long decision_steps = 0;  ///< steps between two decisions (1 s / dt)
  int lanes = 0;
  Method predictor = Method::novel;
  LaneModel lane_model = LaneModel::model;
  std::vector<TrafficVehicle> vehicles;
  std::vector<double> t;                          ///< t_s = s dt, s = 0..N
  std::vector<std::vector<VehicleState>> states;  ///< states[s][vehicle index]
  std::vector<std::vector<int>> target_lanes;     ///< target lanes in force on [t_s, t_{s+1})
  std::vector<long long> decision_indices;        ///< the step s of each decision
  std::vector<TrafficSnapshot> snapshots;         ///< one per decision
  std::vector<TrafficPrediction> predictions;     ///< one per decision (none without callback)
  std::vector<PlanDecision> plans;  ///< one per decision with a planner (none with a script)
};

/// Runs `scenario`; `predict` (may be empty: no prediction) is called at every decision.
/// With a `planner`, the ego's action at every decision is the planner's (the scenario's script
/// is ignored), and the snapshot's ego plan follows the planned sequence, then IDLE.
/// @throws InputError when the planner does not integrate the ego as the simulation (its
///   substeps, prediction.dt or decision_period differ from the simulation's), and whatever
///   `predict` or the planner throws.
[[nodiscard]] Episode simulate(const Scenario& scenario, const PredictionCallback& predict,
                               const SimulationOptions& options = {},
                               const RobustPlanner* planner = nullptr);

}  // namespace lpvbox::highway
