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
        const StateBox& box = boxes[k];
        const std::array<std::pair<std::string_view, std::pair<double, const std::array<double, 2>*>>,
                         4>
            components{{{"x", {z.x, &box.x}},
                        {"y", {z.y, &box.y}},
                        {"v", {z.v, &box.v}},
                        {"heading", {z.heading, &box.heading}}}};
        ++report.checked;
        bool outside = false;
        for (const auto& [name, pair] : components) {
          const auto& [value, bounds] = pair;
          const double lower = (*bounds)[0];
          const double upper = (*bounds)[1];
          // NaN bounds contain nothing: counted, with an infinite excess.
          double excess = std::max(lower - value, value - upper);
          if (std::isnan(lower) || std::isnan(upper)) excess = std::numeric_limits<double>::infinity();
          if (!(excess > tolerance)) continue;
          outside = true;
          if (!report.worst || excess > report.worst->excess) {
            report.worst = ContainmentMiss{prediction.t0, episode.t[static_cast<std::size_t>(s)],
                                           prediction.ids[v], name, value, lower, upper, excess};
          }
        }
        if (outside) ++report.outside;
      }
    }
  }
  return report;
}

}  // namespace lpvbox::highway
