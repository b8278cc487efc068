#pragma once
/// @file
/// The ego vehicle's low-level controller driven by meta-actions (spec/highway.md "Ego
/// vehicle"): a target speed from an ascending list (the scenario's `ego.target_speeds`, default
/// {20, 25, 30} m/s, as highway-env's DiscreteMetaAction) tracked by a proportional controller of
/// gain 1/0.6, and a target lane tracked by the cascade lateral controller of the drivers with
/// \f$\theta_4 = 1/0.6\f$, \f$\theta_5 = 5\f$. It reacts to nobody, so its motion over a horizon
/// follows from its state and its script alone.

#include <lpvbox/highway/traffic/road.hpp>
#include <lpvbox/highway/traffic/traffic_snapshot.hpp>
#include <lpvbox/highway/traffic/vehicle_model.hpp>

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace lpvbox::highway {

/// The ego's decisions, taken at decision times (every 1 s).
enum class MetaAction {
  lane_left,   ///< LANE_LEFT: target lane - 1 (kept when there is none)
  idle,        ///< IDLE: keep the targets
  lane_right,  ///< LANE_RIGHT: target lane + 1 (kept when there is none)
  faster,      ///< FASTER: next target speed of the list (kept at the highest)
  slower,      ///< SLOWER: previous target speed of the list (kept at the lowest)
};

/// "LANE_LEFT", "IDLE", "LANE_RIGHT", "FASTER", "SLOWER".
[[nodiscard]] std::string_view to_string(MetaAction action);

/// The action named `name` (the spellings of to_string()), or nothing.
[[nodiscard]] std::optional<MetaAction> meta_action_from_string(std::string_view name);

/// The ego's default target speeds [m/s] (spec/highway.md; a scenario may give its own list).
inline constexpr std::array<double, 3> kEgoTargetSpeeds{20.0, 25.0, 30.0};
/// At most this many target speeds (the controller keeps them in place, without allocating).
inline constexpr std::size_t kMaxEgoTargetSpeeds = 16;
inline constexpr double kEgoSpeedGain = 1.0 / 0.6;  ///< [1/s]
inline constexpr double kEgoTheta4 = 1.0 / 0.6;     ///< lateral position gain [1/s]
inline constexpr double kEgoTheta5 = 5.0;           ///< heading gain [1/s]

/// The ego's targets and its control law.
class EgoController {
 public:
  /// Targets the lane `lane` and the entry of `target_speeds` nearest to `speed` (the lower one
  /// on a tie); FASTER and SLOWER then move one entry along the list.
  /// @throws InputError unless `target_speeds` has 1 to kMaxEgoTargetSpeeds entries, each finite
  ///   and > 0, strictly ascending (the scenario reader checks them with located messages).
  EgoController(int lane, double speed, std::span<const double> target_speeds = kEgoTargetSpeeds);

  /// Applies one meta-action on `road`.
  void apply(MetaAction action, const Road& road);

  [[nodiscard]] int target_lane() const { return target_lane_; }
  [[nodiscard]] double target_speed() const;
  /// The list FASTER and SLOWER move along.
  [[nodiscard]] std::span<const double> target_speeds() const {
    return std::span<const double>(speeds_).first(static_cast<std::size_t>(speed_count_));
  }

  /// The saturated command: \f$a = (v_t - v)/0.6\f$ and the lateral cascade on the target lane.
  [[nodiscard]] Control control(const VehicleState& state) const;

  /// Same targets (then the same control law, hence the same motion from the same state).
  bool operator==(const EgoController&) const = default;

 private:
  int target_lane_;
  int speed_index_;
  int speed_count_;
  std::array<double, kMaxEgoTargetSpeeds> speeds_{};  ///< the list, then zeros
};

/// One simulation step of length dt of the ego alone: `substeps` classical Runge-Kutta steps
/// (runge_kutta_step) of \f$\dot z = f(z, \mathrm{control}(z))\f$. The ego reacts to nobody and
/// runge_kutta_step computes each vehicle from its own stages only, so this is bit for bit the
/// ego's state in the coupled simulation (simulation.hpp) and in every plan built from it.
void step_ego(const EgoController& ego, VehicleState& state, double dt, int substeps);

/// The ego's motion over `steps` steps of dt from `start` with the targets of `ego`, applying
/// `later[m - 1]` at step \f$m \cdot\f$ `decision_steps` (m = 1, 2, ...; IDLE once `later` is
/// exhausted): states and target lanes for k = 0..steps (the target lane at k is the one in
/// force on [t_k, t_{k+1}), after a decision at k). The plan of TrafficSnapshot::ego, of the
/// simulation's snapshots and of the planner's sequences alike.
[[nodiscard]] EgoPlan follow_actions(int id, EgoController ego, const VehicleState& start,
                                     std::span<const MetaAction> later, long long steps,
                                     long long decision_steps, double dt, int substeps,
                                     const Road& road);

}  // namespace lpvbox::highway
