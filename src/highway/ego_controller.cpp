#include <lpvbox/errors.hpp>
#include <lpvbox/highway/driver.hpp>
#include <lpvbox/highway/ego_controller.hpp>

#include <cmath>
#include <cstddef>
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

constexpr int kSpeedCount = static_cast<int>(kEgoTargetSpeeds.size());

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

EgoController::EgoController(int lane, double speed) : target_lane_(lane), speed_index_(0) {
  for (int i = 1; i < kSpeedCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const auto best = static_cast<std::size_t>(speed_index_);
    if (std::abs(kEgoTargetSpeeds[k] - speed) < std::abs(kEgoTargetSpeeds[best] - speed))
      speed_index_ = i;
  }
}

double EgoController::target_speed() const {
  return kEgoTargetSpeeds[static_cast<std::size_t>(speed_index_)];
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
      if (speed_index_ + 1 < kSpeedCount) ++speed_index_;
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

}  // namespace lpvbox::highway
