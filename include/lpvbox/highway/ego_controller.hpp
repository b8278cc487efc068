#pragma once
/// @file
/// The ego vehicle's low-level controller driven by meta-actions (spec/highway.md "Ego
/// vehicle"): a target speed in {20, 25, 30} m/s tracked by a proportional controller of gain
/// 1/0.6, and a target lane tracked by the cascade lateral controller of the drivers with
/// \f$\theta_4 = 1/0.6\f$, \f$\theta_5 = 5\f$. It reacts to nobody, so its motion over a horizon
/// follows from its state and its script alone.

#include <lpvbox/highway/road.hpp>
#include <lpvbox/highway/traffic_snapshot.hpp>
#include <lpvbox/highway/vehicle_model.hpp>

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace lpvbox::highway {

/// The ego's decisions, taken at decision times (every 1 s).
enum class MetaAction {
  lane_left,   ///< LANE_LEFT: target lane - 1 (kept when there is none)
  idle,        ///< IDLE: keep the targets
  lane_right,  ///< LANE_RIGHT: target lane + 1 (kept when there is none)
  faster,      ///< FASTER: next target speed (kept at the highest)
  slower,      ///< SLOWER: previous target speed (kept at the lowest)
};

/// "LANE_LEFT", "IDLE", "LANE_RIGHT", "FASTER", "SLOWER".
[[nodiscard]] std::string_view to_string(MetaAction action);

/// The action named `name` (the spellings of to_string()), or nothing.
[[nodiscard]] std::optional<MetaAction> meta_action_from_string(std::string_view name);

/// The ego's target speeds [m/s].
inline constexpr std::array<double, 3> kEgoTargetSpeeds{20.0, 25.0, 30.0};
inline constexpr double kEgoSpeedGain = 1.0 / 0.6;  ///< [1/s]
inline constexpr double kEgoTheta4 = 1.0 / 0.6;     ///< lateral position gain [1/s]
inline constexpr double kEgoTheta5 = 5.0;           ///< heading gain [1/s]

/// The ego's targets and its control law.
class EgoController {
 public:
  /// Targets the lane `lane` and the target speed nearest to `speed` (the lower one on a tie).
  EgoController(int lane, double speed);

  /// Applies one meta-action on `road`.
  void apply(MetaAction action, const Road& road);

  [[nodiscard]] int target_lane() const { return target_lane_; }
  [[nodiscard]] double target_speed() const;

  /// The saturated command: \f$a = (v_t - v)/0.6\f$ and the lateral cascade on the target lane.
  [[nodiscard]] Control control(const VehicleState& state) const;

 private:
  int target_lane_;
  int speed_index_;
};

}  // namespace lpvbox::highway
