#pragma once
/// @file
/// The drivers of the other vehicles: the paper's linear controller (section "Control";
/// spec/highway.md "Vehicles") with true parameters \f$\theta = [\theta_1 \dots \theta_5]\f$,
/// and the admissible set \f$\Pi\f$ they are drawn from.
///
/// Longitudinal, with f the front vehicle:
/// \f[ a = \theta_1 (v_0 - v) + \theta_2 \min(v_f - v, 0)
///        + \theta_3 \min\bigl(x_f - x - (d_0 + v T), 0\bigr), \f]
/// the last two terms off when there is no front vehicle. Lateral, tracking lane L:
/// \f[ \dot\psi = \theta_5\bigl(\psi_L + \arcsin(\mathrm{clip}(\tilde v_y / v, -1, 1)) - \psi\bigr),
///     \quad \tilde v_y = \theta_4 (y_L - y),\quad \beta = \arctan\bigl(\tfrac{l}{v}\dot\psi\bigr). \f]
///
/// **Which lane.** The front vehicle of i is the nearest vehicle ahead (larger x) whose *target
/// lane* (the lane its lateral controller tracks) is i's target lane; the ego counts with its
/// target lane too. This is what the predictor sees: ObservedVehicle::target_lane at the decision
/// time and EgoPlan::target_lanes over the horizon; the relation changes only when a target lane
/// changes (at decision times) or one vehicle passes another.

#include <lpvbox/highway/traffic/traffic_snapshot.hpp>
#include <lpvbox/highway/traffic/vehicle_model.hpp>

#include <array>
#include <cstdint>
#include <random>

namespace lpvbox::highway {

inline constexpr double kJamDistance = 10.0;  ///< d0 [m]
inline constexpr double kTimeGap = 2.5;       ///< T [s]

/// \f$\theta = [\theta_1, \theta_2, \theta_3, \theta_4, \theta_5]\f$ of one driver.
using DriverParameters = std::array<double, 5>;

/// The nominal \f$\theta = [0.3, 0.3, 2.0, 1/0.6, 5.0]\f$ of spec/highway.md.
inline constexpr DriverParameters kNominalTheta{0.3, 0.3, 2.0, 1.0 / 0.6, 5.0};

/// The admissible set \f$\Pi\f$ of spec/highway.md: \f$\theta_1..\theta_3\f$ in [0.5, 1.5] times
/// their nominal values, \f$\theta_5 \in [4.93, 5.07]\f$ and \f$\theta_4\theta_5 \in [6.83,
/// 9.83]\f$ (the lateral model's entry \f$-\theta_4\theta_5/v\f$ is what is uncertain).
struct ParameterBox {
  /// Bounds of theta1, theta2, theta3: 0.5 and 1.5 times [0.3, 0.3, 2.0], written out.
  static constexpr std::array<double, 3> kLow{0.15, 0.15, 1.0};
  static constexpr std::array<double, 3> kHigh{0.45, 0.45, 3.0};
  static constexpr double kTheta5Low = 4.93;
  static constexpr double kTheta5High = 5.07;
  static constexpr double kProductLow = 6.83;   ///< lower bound of theta4 theta5
  static constexpr double kProductHigh = 9.83;  ///< upper bound of theta4 theta5

  /// Whether theta lies in Pi (with a relative slack of 1e-12 for the product's rounding).
  [[nodiscard]] static bool contains(const DriverParameters& theta);

  /// A draw uniform in Pi: \f$\theta_1, \theta_2, \theta_3, \theta_5\f$ and the product
  /// \f$p = \theta_4\theta_5\f$ uniform in their ranges, \f$\theta_4 = p / \theta_5\f$, five
  /// draws of std::mt19937_64 in that order (portable: no std distribution).
  [[nodiscard]] static DriverParameters draw(std::mt19937_64& rng);
};

/// The longitudinal command a of the linear controller before saturation, for a vehicle with
/// parameters theta and desired speed v0 behind `front` (nullptr: no front vehicle, so the
/// theta2 and theta3 terms are off).
[[nodiscard]] double linear_acceleration(const DriverParameters& theta, double desired_speed,
                                         const VehicleState& self, const VehicleState* front);

/// The closed-loop heading rate \f$\dot\psi\f$ that the cascade lateral controller with gains
/// \f$\theta_4\f$ (position) and \f$\theta_5\f$ (heading) demands to track the lane centred at
/// `lane_y` (road straight along x, so \f$\psi_L = 0\f$). At v <= 0 the ratio
/// \f$\tilde v_y / v\f$ is taken as its limit, \f$\pm 1\f$ (0 when \f$\tilde v_y = 0\f$).
[[nodiscard]] double lateral_heading_rate(double theta4, double theta5, const VehicleState& self,
                                          double lane_y);

/// The steering \f$\beta = \arctan(l \dot\psi / v)\f$ that achieves the heading rate
/// \f$\dot\psi\f$ in the bicycle model (before saturation; 0 at v = 0 and \f$\dot\psi = 0\f$).
[[nodiscard]] double steering_for_heading_rate(double heading_rate, double speed);

/// The saturated command of a driver: linear_acceleration() and the lateral controller with
/// its own \f$\theta_4, \theta_5\f$ on the lane centred at `lane_y`.
[[nodiscard]] Control driver_control(const DriverParameters& theta, double desired_speed,
                                     const VehicleState& self, const VehicleState* front,
                                     double lane_y);

}  // namespace lpvbox::highway
