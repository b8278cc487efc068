#pragma once
/// @file
/// The kinematic bicycle model of every vehicle (paper, section "Kinematics"; spec/highway.md
/// "Vehicles"):
/// \f[ \dot x = v\cos\psi,\quad \dot y = v\sin\psi,\quad \dot v = a,\quad
///     \dot\psi = \frac{v}{l}\tan\beta, \f]
/// with \f$|a| \le 6\f$ m/s², \f$|\beta| \le \pi/3\f$ and l = 2.5 m (half the length), and the
/// classical Runge-Kutta scheme that integrates it for the true simulation.

#include <lpvbox/highway/traffic/traffic_snapshot.hpp>

#include <functional>
#include <numbers>
#include <span>

namespace lpvbox::highway {

inline constexpr double kVehicleLength = 5.0;             ///< [m]
inline constexpr double kVehicleWidth = 2.0;              ///< [m]
inline constexpr double kHalfLength = 2.5;                ///< l [m]
inline constexpr double kMaxAcceleration = 6.0;           ///< bound on |a| [m/s²]
inline constexpr double kMaxSteering = std::numbers::pi / 3.0;  ///< bound on |beta| [rad]

/// The commands of the bicycle model.
struct Control {
  double acceleration = 0.0;  ///< a [m/s²]
  double steering = 0.0;      ///< beta, slip angle at the centre of gravity [rad]
};

/// The command actually applied: a clipped to [-6, 6], beta to [-pi/3, pi/3]; a vehicle does not
/// reverse, so a braking command at v <= 0 becomes 0 (the controllers divide by v).
[[nodiscard]] Control saturate(const Control& command, double speed);

/// \f$\dot z\f$ of the bicycle model for the command `control`, applied as given (call
/// saturate() first for the physical limits).
[[nodiscard]] VehicleState bicycle_derivative(const VehicleState& state, const Control& control);

/// z + h w, componentwise.
[[nodiscard]] VehicleState add_scaled(const VehicleState& z, double h, const VehicleState& w);

/// The derivative of a set of coupled vehicles: fills `derivative` (same size as `states`).
using TrafficDerivative =
    std::function<void(std::span<const VehicleState> states, std::span<VehicleState> derivative)>;

/// One step of the classical Runge-Kutta scheme (order 4) of length h for the coupled vehicles:
/// the controllers are evaluated at every stage (continuous feedback, not a zero-order hold).
/// Each vehicle's new state is computed from its own stages only, so a vehicle whose derivative
/// depends on its own state alone (the ego) gets bit for bit the same result as when it is
/// integrated by itself.
void runge_kutta_step(std::span<VehicleState> states, const TrafficDerivative& derivative,
                      double h);

/// One vehicle under a constant command for `duration` seconds, in `substeps` Runge-Kutta steps
/// (the closed forms of the tests: a line, a parabola in time, a circle).
[[nodiscard]] VehicleState integrate_constant_control(const VehicleState& start,
                                                      const Control& control, double duration,
                                                      int substeps);

}  // namespace lpvbox::highway
