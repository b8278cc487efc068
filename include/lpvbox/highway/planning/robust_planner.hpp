#pragma once
/// @file
/// Robust decisions for the ego vehicle (issue 6): a tree search over the five meta-actions
/// whose value is the worst case over the interval predictions of the other vehicles, made for
/// each action sequence along the ego's own motion (the others react to the ego).
///
/// **Search.** Every sequence of `depth` meta-actions, each held for one decision period
/// (D = decision_period / dt steps; search horizon K = depth D steps). Sequences that give the
/// same ego targets at every decision give the same ego motion (FASTER at the top speed is IDLE,
/// LANE_LEFT in lane 0 is IDLE...) and are one *plan*; each plan's ego motion is integrated once
/// (shared prefixes once), by step_ego(), so a plan is the truth bit for bit.
///
/// **Worst case.** For a plan, the others' boxes are TrafficPredictor::predict(plan). The plan
/// is unsafe from the first step k in 1..K at which the ego's footprint may overlap the
/// footprint of another vehicle anywhere in its box (may_overlap()): its crash step is
/// \f$k_c = k\f$ (K + 1 when safe) and its crash level \f$j_c = \lceil k_c / D \rceil\f$
/// (depth + 1 when safe). With `prediction.bicycle_period` > 0 (at most one decision period),
/// the steps up to it are checked against a prediction with the nonlinear bicycle's remainders
/// over that period, made once per first action (its plans share those steps, the ones the ego
/// executes before it decides again), the later ones against the LPV form's per plan.
///
/// **Rewards** (highway-env's, normalised to [0, 1] as its `normalize_reward`): decision step
/// j = 1..depth earns, on the ego's state at its end (t0 + j D dt),
/// \f[ r_j = \frac{r_v\,\mathrm{clip}\left(\frac{v - v_{lo}}{v_{hi} - v_{lo}}, 0, 1\right)
///      + r_L \frac{\mathrm{lane}(y)}{\max(\mathrm{lanes} - 1, 1)}}{r_v + r_L}, \f]
/// (lane(y) = Road::lane_of(y)); the crash step earns `collision_reward` and ends the sequence:
/// \f$ V = \sum_{j < j_c} \gamma^{j-1} r_j + [j_c \le \mathrm{depth}]\,\gamma^{j_c - 1} r_c\f$.
/// Unlike highway-env's normalisation we keep the crash at `collision_reward` (< 0) rather than
/// mapping it to 0, and we **order sequences by (k_c, n_c, onsets, V)**, lexicographically: a
/// sequence that may crash later is always preferred, whatever the rewards before the crash (with
/// rewards alone a crash at step 3 after two fast steps would beat a slow safe sequence, 1 + 0.8 -
/// 0.64 > 0). The crash *step*, not its level, ranks them: when no sequence is safe, the decision
/// delays the first possible contact as long as it can (braking rather than holding a high speed
/// towards a box within the same decision period). At the same crash step the fewer steps of
/// contact \f$n_c\f$ among \f$k_c .. k_c + D - 1\f$ win (the vehicles whose rows are made; a plan
/// that brakes away from a box it cannot avoid touching rather than one that holds its speed into
/// it). Then the *onsets*: the steps \f$k \ge k_c\f$ at which some vehicle's box starts to overlap
/// the plan, ascending, compared lexicographically (a later onset, or none where the other has one,
/// wins; a vehicle whose lateral rows were not needed counts at its x box in any lane): when every
/// plan may touch one box early, the plan that adds no later contact wins (it brakes behind the
/// slower vehicle ahead rather than holding its speed beside the box into it).
///
/// **Choice.** A first action's value is its best continuation's (in that order); the decision
/// takes the best first action. Ties: the earliest in the preference order IDLE, LANE_LEFT,
/// LANE_RIGHT, FASTER, SLOWER, lexicographically along the sequence.
///
/// **Pruning (exact).** V of a safe plan depends on the ego's motion alone. For each first
/// action the plans are predicted in decreasing safe value; the first safe one is that action's
/// best, and the others are not predicted; nor is a plan that the vehicles independent of it
/// already make worse than the best so far (an earlier crash step, more contact steps, earlier
/// onsets, or as many and a lower value; the plan's onsets include theirs). `exhaustive`
/// predicts every plan: the same decision.

#include <lpvbox/highway/traffic/ego_controller.hpp>
#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/highway/traffic/road.hpp>
#include <lpvbox/highway/traffic/scenario.hpp>
#include <lpvbox/highway/traffic/traffic_snapshot.hpp>

#include <array>
#include <vector>

namespace lpvbox::highway {

/// How the planner searches and scores (rewards: highway-env's, normalised).
struct PlannerOptions {
  int depth = 3;          ///< decisions per sequence (each held for `prediction.decision_period`)
  double discount = 0.8;  ///< \f$\gamma\f$
  double collision_reward = -1.0;  ///< reward of a step on which the ego may collide (terminal)
  double high_speed_reward =
      0.4;  ///< times \f$\mathrm{clip}((v - v_{lo})/(v_{hi} - v_{lo}), 0, 1)\f$
  double right_lane_reward = 0.1;                        ///< times lane / (lanes - 1)
  std::array<double, 2> reward_speed_range{20.0, 30.0};  ///< [m/s]
  double margin = 0.0;  ///< extra clearance added to the footprints [m]
  int substeps = 10;    ///< Runge-Kutta steps per dt of the ego's motion (as the simulation)
  /// Threads that integrate the ego's plans (one subtree per first action each; the main thread
  /// is one of them). The decision is the same for any count; 1 runs none.
  int threads = 2;
  /// Predict every distinct plan (same decision as the default pruned search, more work).
  bool exhaustive = false;
  /// The predictor of the other vehicles (method, dt, lane model...); its horizon is replaced
  /// by depth * decision_period.
  HighwayPredictionOptions prediction;
};

/// A predicted box that made an action sequence unsafe: the first one (in time) that the ego's
/// footprint may overlap along it.
struct ConstrainingBox {
  std::vector<MetaAction> sequence;
  int vehicle_id = 0;
  long long step = 0;  ///< k: the box at t0 + k dt
  StateBox box;
};

/// One decision of the planner.
struct PlanDecision {
  double t0 = 0.0;
  MetaAction action = MetaAction::idle;  ///< taken now: sequence.front()
  std::vector<MetaAction> sequence;      ///< the best sequence (worst-case value)
  double value = 0.0;                    ///< its worst-case discounted return
  bool safe = false;  ///< no predicted box overlaps the ego along `sequence` over the search
  /// Best worst-case value per first action, indexed by MetaAction's order.
  std::array<double, 5> action_values{};
  /// For each first action whose best sequence is unsafe, the box that made it so, in
  /// MetaAction's order (an action that leaves the targets as an earlier one of the preference
  /// order shares its sequence, with its own first action).
  std::vector<ConstrainingBox> constraints;
  EgoPlan plan;                  ///< the ego along `sequence`, k = 0..K of the search horizon
  /// The others' boxes along `sequence`; a vehicle that is never within reach of the ego along
  /// x has y [-inf, inf] (TrafficPredictor::predict's lateral_reach).
  TrafficPrediction prediction;
  long long sequences = 0;       ///< distinct plans whose prediction was computed
  long long distinct_plans = 0;  ///< distinct ego plans among the 5^depth sequences
  double latency = 0.0;          ///< wall-clock time of the decision [s] (a measurement only)
};

/// Half extents of an axis-aligned box around a footprint [m].
struct HalfExtents {
  double x = 0.0;
  double y = 0.0;
};

/// The axis-aligned hull of a vehicle's footprint (an oriented rectangle of length
/// kVehicleLength and width kVehicleWidth centred on its position) for any heading in
/// [heading[0], heading[1]]:
/// \f$ h_x = \max_\psi \tfrac{l}{2}|\cos\psi| + \tfrac{w}{2}|\sin\psi|,\;
///     h_y = \max_\psi \tfrac{l}{2}|\sin\psi| + \tfrac{w}{2}|\cos\psi| \f$,
/// the maximum over the interval: its end points, and
/// \f$\sqrt{(l/2)^2 + (w/2)^2}\f$ when it contains a maximiser
/// \f$\pm\mathrm{atan2}(\cdot,\cdot) + m\pi\f$ (the whole range for an interval of width
/// \f$\ge \pi\f$ or not a number). Rounded up by 1e-9 m (a sound enclosure).
[[nodiscard]] HalfExtents footprint_half_extents(const Bounds& heading);

/// Whether the ego at `ego` (its footprint's axis-aligned hull, grown by `margin`) may overlap
/// the footprint of a vehicle whose state lies anywhere in `other`: the two boxes intersect
/// (closed; a box with a bound that is not a number may overlap).
[[nodiscard]] bool may_overlap(const VehicleState& ego, const StateBox& other, double margin);

/// The normalised reward r_j of the ego's state `state` on a road of `lanes` lanes (see above).
[[nodiscard]] double step_reward(const VehicleState& state, int lanes,
                                 const PlannerOptions& options);

/// Depth-limited search over action sequences with worst-case values.
class RobustPlanner {
 public:
  explicit RobustPlanner(PlannerOptions options);

  /// Decides at `snapshot.t0`: `snapshot.vehicles` are the others as observed (its ego plan is
  /// ignored), `ego` the ego's current targets and `ego_state` its state.
  /// Deterministic: the result (latency aside) depends on the inputs only.
  /// @throws InputError for bad options (depth < 1, a discount outside [0, 1], substeps < 1,
  ///   a decision period that is not a whole number of steps) or as TrafficPredictor.
  [[nodiscard]] PlanDecision decide(const TrafficSnapshot& snapshot, const EgoController& ego,
                                    const VehicleState& ego_state) const;

  [[nodiscard]] const PlannerOptions& options() const { return options_; }

 private:
  PlannerOptions options_;
};

/// The planner options of `scenario`: its predictor (method), dt, lane model and
/// theta_constant, as prediction_options(scenario) (scenario_prediction_options.hpp), with the
/// planner's defaults otherwise.
[[nodiscard]] PlannerOptions planner_options(const Scenario& scenario);

}  // namespace lpvbox::highway
