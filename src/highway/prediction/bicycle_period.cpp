#include "bicycle_period.hpp"

#include <lpvbox/errors.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace lpvbox::highway::detail {

std::pair<HighwayPredictionOptions, HighwayPredictionOptions> split_bicycle_period(
    const HighwayPredictionOptions& options) {
  HighwayPredictionOptions lpv = options, period = options;
  lpv.bicycle_period = 0.0;
  period.bicycle_period = 0.0;
  period.bicycle_remainders = true;
  // Whole steps of dt, at least one: the rows it replaces are those of the grid.
  const double steps = std::max(1.0, std::round(options.bicycle_period / options.dt));
  period.horizon = std::min(options.horizon, steps * options.dt);
  return {lpv, period};
}

void overlay_period(TrafficPrediction& out, const TrafficPrediction& period) {
  LPVBOX_DEMAND(out.ids == period.ids && out.boxes.size() == period.boxes.size());
  for (std::size_t i = 0; i < out.boxes.size(); ++i) {
    std::vector<StateBox>& rows = out.boxes[i];
    const std::vector<StateBox>& first = period.boxes[i];
    if (rows.empty() || first.empty()) continue;
    const std::size_t count = std::min(rows.size(), first.size());
    std::copy(first.begin(), first.begin() + static_cast<std::ptrdiff_t>(count), rows.begin());
    if (i < out.modes.size() && out.modes[i]) {
      auto modes = std::make_shared<std::vector<PredictedMode>>(*out.modes[i]);
      for (PredictedMode& mode : *modes)
        std::copy(first.begin(), first.begin() + static_cast<std::ptrdiff_t>(count),
                  mode.boxes.begin());
      out.modes[i] = std::move(modes);
    }
  }
}

}  // namespace lpvbox::highway::detail
