#include <lpvbox/highway/traffic/driver.hpp>

#include "../../numerics/portable_uniform.hpp"

#include <algorithm>
#include <cmath>

namespace lpvbox::highway {

namespace {

bool within(double value, double low, double high) { return low <= value && value <= high; }

}  // namespace

bool ParameterBox::contains(const DriverParameters& theta) {
  for (std::size_t i = 0; i < 3; ++i)
    if (!within(theta[i], kLow[i], kHigh[i])) return false;
  if (!within(theta[4], kTheta5Low, kTheta5High)) return false;
  // theta4 = p / theta5 is drawn, so theta4 theta5 may differ from p by an ulp or so.
  constexpr double slack = 1e-12;
  const double product = theta[3] * theta[4];
  return within(product, kProductLow * (1.0 - slack), kProductHigh * (1.0 + slack));
}

DriverParameters ParameterBox::draw(std::mt19937_64& rng) {
  DriverParameters theta{};
  for (std::size_t i = 0; i < 3; ++i) {
    const double u = lpvbox::detail::uniform_unit(rng);
    theta[i] = kLow[i] + (kHigh[i] - kLow[i]) * u;
  }
  theta[4] = kTheta5Low + (kTheta5High - kTheta5Low) * lpvbox::detail::uniform_unit(rng);
  const double product =
      kProductLow + (kProductHigh - kProductLow) * lpvbox::detail::uniform_unit(rng);
  theta[3] = product / theta[4];
  return theta;
}

double linear_acceleration(const DriverParameters& theta, double desired_speed,
                           const VehicleState& self, const VehicleState* front) {
  double a = theta[0] * (desired_speed - self.v);
  if (front != nullptr) {
    a += theta[1] * std::min(front->v - self.v, 0.0);
    a += theta[2] * std::min(front->x - self.x - (kJamDistance + self.v * kTimeGap), 0.0);
  }
  return a;
}

double lateral_heading_rate(double theta4, double theta5, const VehicleState& self,
                            double lane_y) {
  const double lateral_speed = theta4 * (lane_y - self.y);  // v~_y
  double ratio = 0.0;
  if (self.v > 0.0) {
    ratio = std::clamp(lateral_speed / self.v, -1.0, 1.0);
  } else if (lateral_speed != 0.0) {
    ratio = lateral_speed > 0.0 ? 1.0 : -1.0;
  }
  constexpr double lane_heading = 0.0;  // psi_L: the road is straight along x
  return theta5 * (lane_heading + std::asin(ratio) - self.heading);
}

double steering_for_heading_rate(double heading_rate, double speed) {
  // atan2 is atan(l psi' / v) for v > 0 and stays defined at v = 0.
  return std::atan2(kHalfLength * heading_rate, std::max(speed, 0.0));
}

Control driver_control(const DriverParameters& theta, double desired_speed,
                       const VehicleState& self, const VehicleState* front, double lane_y) {
  const double heading_rate = lateral_heading_rate(theta[3], theta[4], self, lane_y);
  return saturate(Control{linear_acceleration(theta, desired_speed, self, front),
                          steering_for_heading_rate(heading_rate, self.v)},
                  self.v);
}

}  // namespace lpvbox::highway
