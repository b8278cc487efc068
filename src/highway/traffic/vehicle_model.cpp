#include <lpvbox/errors.hpp>
#include <lpvbox/highway/traffic/vehicle_model.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace lpvbox::highway {

Control saturate(const Control& command, double speed) {
  Control applied{std::clamp(command.acceleration, -kMaxAcceleration, kMaxAcceleration),
                  std::clamp(command.steering, -kMaxSteering, kMaxSteering)};
  // No reversing: the spec's controllers are written for v > 0.
  if (speed <= 0.0 && applied.acceleration < 0.0) applied.acceleration = 0.0;
  return applied;
}

VehicleState bicycle_derivative(const VehicleState& state, const Control& control) {
  return VehicleState{state.v * std::cos(state.heading), state.v * std::sin(state.heading),
                      control.acceleration, state.v / kHalfLength * std::tan(control.steering)};
}

VehicleState add_scaled(const VehicleState& z, double h, const VehicleState& w) {
  return VehicleState{z.x + h * w.x, z.y + h * w.y, z.v + h * w.v, z.heading + h * w.heading};
}

void runge_kutta_step(std::span<VehicleState> states, const TrafficDerivative& derivative,
                      double h) {
  const std::size_t n = states.size();
  std::vector<VehicleState> k1(n), k2(n), k3(n), k4(n), stage(n);
  derivative(states, k1);
  for (std::size_t i = 0; i < n; ++i) stage[i] = add_scaled(states[i], 0.5 * h, k1[i]);
  derivative(stage, k2);
  for (std::size_t i = 0; i < n; ++i) stage[i] = add_scaled(states[i], 0.5 * h, k2[i]);
  derivative(stage, k3);
  for (std::size_t i = 0; i < n; ++i) stage[i] = add_scaled(states[i], h, k3[i]);
  derivative(stage, k4);
  const double w = h / 6.0;
  for (std::size_t i = 0; i < n; ++i) {
    VehicleState& z = states[i];
    z.x += w * (k1[i].x + 2.0 * k2[i].x + 2.0 * k3[i].x + k4[i].x);
    z.y += w * (k1[i].y + 2.0 * k2[i].y + 2.0 * k3[i].y + k4[i].y);
    z.v += w * (k1[i].v + 2.0 * k2[i].v + 2.0 * k3[i].v + k4[i].v);
    z.heading += w * (k1[i].heading + 2.0 * k2[i].heading + 2.0 * k3[i].heading + k4[i].heading);
  }
}

VehicleState integrate_constant_control(const VehicleState& start, const Control& control,
                                        double duration, int substeps) {
  LPVBOX_DEMAND(substeps >= 1 && duration >= 0.0);
  std::vector<VehicleState> state{start};
  const TrafficDerivative f = [&control](std::span<const VehicleState> z,
                                         std::span<VehicleState> dz) {
    dz[0] = bicycle_derivative(z[0], control);
  };
  const double h = duration / substeps;
  for (int s = 0; s < substeps; ++s) runge_kutta_step(state, f, h);
  return state[0];
}

}  // namespace lpvbox::highway
