#include <lpvbox/errors.hpp>
#include <lpvbox/highway/episode/episode_metrics.hpp>
#include <lpvbox/highway/traffic/road.hpp>
#include <lpvbox/highway/traffic/vehicle_model.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace lpvbox::highway {

namespace {

/// Whether the footprints (oriented rectangles kVehicleLength x kVehicleWidth centred on the
/// positions, along the headings) of two vehicles overlap: the separating axis test over the
/// four edge normals; touching (a gap of exactly 0) counts as overlapping.
bool footprints_overlap(const VehicleState& a, const VehicleState& b) {
  const double half_length = kVehicleLength / 2.0;
  const double half_width = kVehicleWidth / 2.0;
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  const std::array<double, 2> headings{a.heading, b.heading};
  for (const double axis_heading : headings) {
    const double c = std::cos(axis_heading);
    const double s = std::sin(axis_heading);
    // The rectangle's two edge normals: along (c, s) and along (-s, c).
    for (const auto& normal : {std::array<double, 2>{c, s}, std::array<double, 2>{-s, c}}) {
      // Not a structured binding: clang 14 (the fuzz build) cannot capture one in a lambda.
      const double nx = normal[0];
      const double ny = normal[1];
      const auto radius = [&](const VehicleState& z) {
        const double cz = std::cos(z.heading);
        const double sz = std::sin(z.heading);
        return half_length * std::abs(cz * nx + sz * ny) +
               half_width * std::abs(-sz * nx + cz * ny);
      };
      if (std::abs(dx * nx + dy * ny) > radius(a) + radius(b)) return false;
    }
  }
  return true;
}

double median(std::vector<double> values) {
  LPVBOX_DEMAND(!values.empty());
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

EpisodeMetrics episode_metrics(const Episode& episode) {
  EpisodeMetrics metrics;
  const std::size_t samples = episode.states.size();
  LPVBOX_DEMAND(samples == episode.t.size());
  if (samples == 0) return metrics;
  const std::size_t ego = 0;  // simulate() puts the ego first
  const std::size_t count = episode.vehicles.size();
  LPVBOX_DEMAND(count >= 1 && episode.vehicles[ego].role == VehicleRole::ego);

  for (std::size_t i = 1; i < count; ++i) {
    for (std::size_t s = 0; s < samples; ++s) {
      if (!footprints_overlap(episode.states[s][ego], episode.states[s][i])) continue;
      ++metrics.collisions;
      if (!metrics.first_collision_time || episode.t[s] < *metrics.first_collision_time)
        metrics.first_collision_time = episode.t[s];
      break;
    }
  }

  const auto target = std::find_if(episode.vehicles.begin(), episode.vehicles.end(),
                                   [](const TrafficVehicle& v) { return v.id == 1; });
  if (target != episode.vehicles.end()) {
    const auto j = static_cast<std::size_t>(target - episode.vehicles.begin());
    const Road road{episode.lanes};
    // An ego that starts ahead (scenario B) has nothing to overtake.
    const auto ahead = [&](std::size_t s) {
      return episode.states[s][ego].x - kVehicleLength / 2.0 >
             episode.states[s][j].x + kVehicleLength / 2.0;
    };
    for (std::size_t s = 0; s < samples && !ahead(0); ++s) {
      const VehicleState& e = episode.states[s][ego];
      const VehicleState& o = episode.states[s][j];
      if (!ahead(s)) continue;
      metrics.overtake_time = episode.t[s];
      // Lane 0 is the leftmost; in one lane, the lateral positions decide (y grows rightwards).
      const int ego_lane = road.lane_of(e.y);
      const int target_lane = road.lane_of(o.y);
      if (ego_lane < target_lane || (ego_lane == target_lane && e.y < o.y)) {
        metrics.overtake_side = "left";
      } else if (ego_lane > target_lane || e.y > o.y) {
        metrics.overtake_side = "right";
      }
      break;
    }
  }

  // Time average of the speed, its samples joined by straight lines (trapezoids).
  if (samples == 1) {
    metrics.average_speed = episode.states[0][ego].v;
  } else {
    double area = 0.0;
    for (std::size_t s = 0; s + 1 < samples; ++s)
      area += 0.5 * (episode.states[s][ego].v + episode.states[s + 1][ego].v) *
              (episode.t[s + 1] - episode.t[s]);
    metrics.average_speed = area / (episode.t.back() - episode.t.front());
  }

  metrics.decisions = static_cast<int>(episode.plans.size());
  if (!episode.plans.empty()) {
    std::vector<double> latencies;
    latencies.reserve(episode.plans.size());
    for (const PlanDecision& plan : episode.plans) latencies.push_back(plan.latency);
    metrics.latency_max = *std::max_element(latencies.begin(), latencies.end());
    metrics.latency_median = median(std::move(latencies));
  }
  return metrics;
}

}  // namespace lpvbox::highway
