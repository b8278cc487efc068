#include <lpvbox/errors.hpp>
#include <lpvbox/highway/episode/containment.hpp>

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <cstddef>
#include <unordered_map>
#include <utility>

namespace lpvbox::highway {
namespace {

/// The component of `z` farthest outside `box` (its excess may be <= 0: inside); NaN bounds
/// contain nothing (an infinite excess).
std::optional<ContainmentMiss> farthest_miss(const VehicleState& z, const StateBox& box, double t0,
                                             double t, int id) {
  const std::array<std::pair<std::string_view, std::pair<double, const std::array<double, 2>*>>, 4>
      components{{{"x", {z.x, &box.x}},
                  {"y", {z.y, &box.y}},
                  {"v", {z.v, &box.v}},
                  {"heading", {z.heading, &box.heading}}}};
  std::optional<ContainmentMiss> worst;
  for (const auto& [name, pair] : components) {
    const auto& [value, bounds] = pair;
    const double lower = (*bounds)[0];
    const double upper = (*bounds)[1];
    double excess = std::max(lower - value, value - upper);
    if (std::isnan(lower) || std::isnan(upper)) excess = std::numeric_limits<double>::infinity();
    if (!worst || excess > worst->excess) worst = ContainmentMiss{t0, t, id, name, value, lower, upper, excess};
  }
  return worst;
}

}  // namespace

ContainmentReport check_containment(const Episode& episode, double tolerance) {
  ContainmentReport report;
  std::unordered_map<int, std::size_t> index_of;
  for (std::size_t i = 0; i < episode.vehicles.size(); ++i) index_of[episode.vehicles[i].id] = i;
  LPVBOX_DEMAND(episode.predictions.empty() ||
                episode.predictions.size() == episode.decision_indices.size());
  const auto last = static_cast<long long>(episode.states.size()) - 1;
  // With a planner a prediction assumes the planned sequence, which the ego follows only until
  // the next decision: later boxes are conditional on actions it may not take.
  const long long reach = episode.plans.empty() ? std::numeric_limits<long long>::max()
                                                : episode.decision_steps;
  for (std::size_t p = 0; p < episode.predictions.size(); ++p) {
    const TrafficPrediction& prediction = episode.predictions[p];
    const long long s0 = episode.decision_indices[p];
    LPVBOX_DEMAND(prediction.ids.size() == prediction.boxes.size());
    for (std::size_t v = 0; v < prediction.ids.size(); ++v) {
      const auto found = index_of.find(prediction.ids[v]);
      LPVBOX_DEMAND(found != index_of.end());
      const auto& boxes = prediction.boxes[v];
      for (std::size_t k = 0; k < boxes.size(); ++k) {
        const long long s = s0 + static_cast<long long>(k);
        if (s > last || static_cast<long long>(k) > reach) break;
        const VehicleState& z = episode.states[static_cast<std::size_t>(s)][found->second];
        const double t = episode.t[static_cast<std::size_t>(s)];
        ++report.checked;
        const std::optional<ContainmentMiss> miss = farthest_miss(z, boxes[k], prediction.t0, t, prediction.ids[v]);
        std::optional<ContainmentMiss> mode_miss;  // the mode the truth is nearest to, if in none
        if (!modes_of(prediction, v).empty()) {
          for (const PredictedMode& mode : modes_of(prediction, v)) {
            const std::optional<ContainmentMiss> m = farthest_miss(z, mode.boxes[k], prediction.t0, t, prediction.ids[v]);
            if (!m || !(m->excess > tolerance)) {
              mode_miss.reset();
              break;
            }
            if (!mode_miss || m->excess < mode_miss->excess) mode_miss = m;
          }
        }
        const std::optional<ContainmentMiss> counted = miss && miss->excess > tolerance ? miss : mode_miss;
        if (!counted) continue;
        ++report.outside;
        if (!(miss && miss->excess > tolerance)) ++report.outside_modes;
        if (!report.worst || counted->excess > report.worst->excess) report.worst = counted;
      }
    }
  }
  return report;
}

}  // namespace lpvbox::highway
