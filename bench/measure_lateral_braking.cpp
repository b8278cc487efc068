/// @file
/// Issue 19, item 3: the lateral box of a braking vehicle (docs/highway.md, "Lateral: a braking
/// vehicle"). Not a Google Benchmark program and not run in CI: it prints y widths.
///
/// A vehicle on the centre of lane 1 (no lane change, heading 0) whose speed box is given as in
/// its longitudinal prediction, over a 4 s horizon:
/// - `25->5`: the speed box [max(25 - 6 t, 5), 25] m/s (braking at the clip from 25 to 5 m/s,
///   the upper bound kept: the driver may not brake at all);
/// - `25->0`: [max(25 - 6 t, 0), 25] (the lower bound reaches 0 at 4.2 s; 1 m/s, the lateral
///   model's lateral_min_speed, at 4 s: at the end of the horizon);
/// - `11->0`: [max(11.6 - 6 t, 0), 23.6] (the braking chains of D40, where the lower bound
///   crosses lateral_min_speed = 1 m/s at 1.77 s: the slow branch of docs/highway.md);
/// and, from predict_traffic, a follower at 25 m/s 40 m behind a vehicle at 5 m/s (desired 5):
/// its own speed box.
/// Per case: the y width at 0.5, 1, 2, 3 and 4 s with the spec's lateral form alone (its speed v
/// and theta4 theta5 / v as parameters; `max_acceleration` infinite, which also drops the rate
/// form and its Lyapunov bound), and with the predictor's default (the intersection of the
/// spec's form and the rate form in w = v psi, with the Lyapunov bound).

#include <lpvbox/highway/prediction/lateral_model.hpp>
#include <lpvbox/highway/prediction/vehicle_predictor.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

namespace {

using namespace lpvbox::highway;

constexpr long kSteps = 60;  // 4 s of dt = 1/15 s

/// A track with v in [lower(t), upper] at the grid and on the steps, x in [0, upper t].
LongitudinalTrack track_of(const std::function<double(double)>& lower, double upper, double dt) {
  LongitudinalTrack own;
  for (long k = 0; k <= kSteps; ++k) {
    const double t = static_cast<double>(k) * dt;
    own.v.push_back({lower(t), upper});
    own.x.push_back({0.0, upper * t});
  }
  for (long k = 0; k < kSteps; ++k) {
    // The lower bound decreases: on the step it is the one at its end.
    own.v_tube.push_back({own.v[static_cast<std::size_t>(k + 1)][0], upper});
    own.x_tube.push_back({0.0, own.x[static_cast<std::size_t>(k + 1)][1]});
  }
  return own;
}

ObservedVehicle lane_one_vehicle(double v) {
  ObservedVehicle o;
  o.id = 1;
  o.state = {0.0, 4.0, v, 0.0};
  o.target_lane = 1;
  o.desired_speed = v;
  return o;
}

void print_row(const char* name, const char* form, const std::vector<Bounds>& y,
               const std::vector<Bounds>& v) {
  std::printf("| %s | %s |", name, form);
  for (const long k : {7L, 15L, 30L, 45L, 60L}) {
    const auto i = static_cast<std::size_t>(k);
    std::printf(" %.3g m |", y[i][1] - y[i][0]);
  }
  std::printf(" [%.1f, %.1f] m/s |\n", v.back()[0], v.back()[1]);
}

}  // namespace

int main() {
  HighwayPredictionOptions tight;
  tight.horizon = 4.0;
  HighwayPredictionOptions spec_only = tight;
  spec_only.max_acceleration = INFINITY;
  std::printf(
      "| case | lateral model | y width 0.5 s | 1 s | 2 s | 3 s | 4 s | speed box at 4 s "
      "|\n|---|---|---|---|---|---|---|---|\n");
  const struct {
    const char* name;
    double start, floor, upper;
  } cases[] = {{"25->5", 25.0, 5.0, 25.0}, {"25->0", 25.0, 0.0, 25.0}, {"11->0", 11.6, 0.0, 23.6}};
  for (const auto& c : cases) {
    const LongitudinalTrack own =
        track_of([&](double t) { return std::max(c.start - 6.0 * t, c.floor); }, c.upper, tight.dt);
    const ObservedVehicle vehicle = lane_one_vehicle(c.upper);
    for (const auto& [form, options] :
         {std::pair{"spec form alone", spec_only}, std::pair{"default", tight}}) {
      const LateralTrack lateral = predict_lateral(vehicle, own, 3, 4.0, {}, options);
      print_row(c.name, form, lateral.y, own.v);
    }
  }
  // A follower braking behind a slow vehicle, its speed box from the longitudinal prediction.
  TrafficSnapshot snapshot;
  snapshot.lanes = 3;
  snapshot.vehicles = {lane_one_vehicle(5.0), lane_one_vehicle(25.0)};
  snapshot.vehicles[0].id = 1;
  snapshot.vehicles[0].state.x = 40.0;
  snapshot.vehicles[1].id = 2;
  for (const auto& [form, options] :
       {std::pair{"spec form alone", spec_only}, std::pair{"default", tight}}) {
    const TrafficPrediction p = predict_traffic(snapshot, options);
    std::vector<Bounds> y, v;
    for (const StateBox& b : p.boxes[1]) {
      y.push_back(b.y);
      v.push_back(b.v);
    }
    print_row("follower 25 m/s, 40 m behind 5 m/s", form, y, v);
  }
  return 0;
}
