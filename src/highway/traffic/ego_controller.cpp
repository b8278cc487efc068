#include <lpvbox/errors.hpp>
#include <lpvbox/highway/traffic/driver.hpp>
#include <lpvbox/highway/traffic/ego_controller.hpp>

#include "../../io/json_messages.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <utility>

namespace lpvbox::highway {

namespace {

constexpr std::array<std::pair<MetaAction, std::string_view>, 5> kNames{{
    {MetaAction::lane_left, "LANE_LEFT"},
    {MetaAction::idle, "IDLE"},
    {MetaAction::lane_right, "LANE_RIGHT"},
    {MetaAction::faster, "FASTER"},
    {MetaAction::slower, "SLOWER"},
}};

}  // namespace

std::string_view to_string(MetaAction action) {
  for (const auto& [value, name] : kNames)
    if (value == action) return name;
  LPVBOX_DEMAND(false);
  return {};
}

std::optional<MetaAction> meta_action_from_string(std::string_view name) {
  for (const auto& [value, text] : kNames)
    if (text == name) return value;
  return std::nullopt;
}

EgoController::EgoController(int lane, double speed, std::span<const double> target_speeds)
    : target_lane_(lane), speed_index_(0), speed_count_(static_cast<int>(target_speeds.size())) {
  if (target_speeds.empty() || target_speeds.size() > kMaxEgoTargetSpeeds)
    throw InputError("ego target speeds: expected 1 to " + std::to_string(kMaxEgoTargetSpeeds) +
                     " speeds, got " + std::to_string(target_speeds.size()));
  for (std::size_t k = 0; k < target_speeds.size(); ++k) {
    const double v = target_speeds[k];
    if (!std::isfinite(v) || !(v > 0.0))
      throw InputError("ego target speeds[" + std::to_string(k) +
                       "]: expected a finite speed > 0, got " + io::detail::format_number(v));
    if (k > 0 && !(v > target_speeds[k - 1]))
      throw InputError("ego target speeds[" + std::to_string(k) + "]: expected a speed above " +
                       io::detail::format_number(target_speeds[k - 1]) +
                       " (strictly ascending), got " + io::detail::format_number(v));
    speeds_[k] = v;
  }
  for (int i = 1; i < speed_count_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto best = static_cast<std::size_t>(speed_index_);
    if (std::abs(speeds_[k] - speed) < std::abs(speeds_[best] - speed)) speed_index_ = i;
  }
}

double EgoController::target_speed() const {
  return speeds_[static_cast<std::size_t>(speed_index_)];
}

void EgoController::apply(MetaAction action, const Road& road) {
  switch (action) {
    case MetaAction::lane_left:
      if (road.has_lane(target_lane_ - 1)) --target_lane_;
      break;
    case MetaAction::lane_right:
      if (road.has_lane(target_lane_ + 1)) ++target_lane_;
      break;
    case MetaAction::faster:
      if (speed_index_ + 1 < speed_count_) ++speed_index_;
      break;
    case MetaAction::slower:
      if (speed_index_ > 0) --speed_index_;
      break;
    case MetaAction::idle:
      break;
  }
}

Control EgoController::control(const VehicleState& state) const {
  const double heading_rate =
      lateral_heading_rate(kEgoTheta4, kEgoTheta5, state, Road::lane_center(target_lane_));
  return saturate(Control{kEgoSpeedGain * (target_speed() - state.v),
                          steering_for_heading_rate(heading_rate, state.v)},
                  state.v);
}

void step_ego(const EgoController& ego, VehicleState& state, double dt, int substeps) {
  LPVBOX_DEMAND(substeps >= 1);
  // runge_kutta_step() for one vehicle, written out without its allocations and indirect calls
  // (the planner integrates about a hundred plan segments per decision): the same operations
  // in the same order, so the same bits (tests/highway/episode/test_simulation.cpp checks it against
  // the coupled simulation, which uses runge_kutta_step).
  const auto f = [&ego](const VehicleState& z) { return bicycle_derivative(z, ego.control(z)); };
  const double h = dt / substeps;
  const double w = h / 6.0;
  VehicleState& z = state;
  for (int k = 0; k < substeps; ++k) {
    const VehicleState k1 = f(z);
    const VehicleState k2 = f(add_scaled(z, 0.5 * h, k1));
    const VehicleState k3 = f(add_scaled(z, 0.5 * h, k2));
    const VehicleState k4 = f(add_scaled(z, h, k3));
    z.x += w * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x);
    z.y += w * (k1.y + 2.0 * k2.y + 2.0 * k3.y + k4.y);
    z.v += w * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
    z.heading += w * (k1.heading + 2.0 * k2.heading + 2.0 * k3.heading + k4.heading);
  }
}

EgoPlan follow_actions(int id, EgoController ego, const VehicleState& start,
                       std::span<const MetaAction> later, long long steps, long long decision_steps,
                       double dt, int substeps, const Road& road) {
  LPVBOX_DEMAND(steps >= 0 && decision_steps >= 1);
  EgoPlan plan;
  plan.id = id;
  plan.states.reserve(static_cast<std::size_t>(steps + 1));
  plan.target_lanes.reserve(static_cast<std::size_t>(steps + 1));
  VehicleState z = start;
  plan.states.push_back(z);
  plan.target_lanes.push_back(ego.target_lane());
  for (long long step = 1; step <= steps; ++step) {
    step_ego(ego, z, dt, substeps);
    if (step % decision_steps == 0) {
      const auto m = static_cast<std::size_t>(step / decision_steps);
      if (m <= later.size()) ego.apply(later[m - 1], road);
    }
    plan.states.push_back(z);
    plan.target_lanes.push_back(ego.target_lane());
  }
  return plan;
}

}  // namespace lpvbox::highway
