/// @file
/// Issue 19: the robust planner over many seeds of the four traffic families of the issue
/// (docs/planner.md, "Traffic families"). Not a Google Benchmark program and not run in CI: it
/// prints one table row per family.
///
///   measure_planner_families [--seeds N] [--first-seed S] [--family NAME|all] [--threads T]
///                            [--right-lane-reward R]  (PlannerOptions::right_lane_reward, 0.1)
///                            [--remainders on|first-period|off]  (Scenario::remainders)
///                            [--uncertainty-scale S]  (see below; 1: the spec's Pi and omega)
///
/// Families (20 s episodes, the ego in lane 1 at x = 0 and 25 m/s, random traffic ahead with
/// lane changes, `traffic` spacing as spec/highway.md, the novel predictor, lane model `model`):
/// - D80: 3 lanes, 10 vehicles, 80 m per lane (highway-env density 1), target speeds 20-30;
/// - D40: 3 lanes, 10 vehicles, 40 m (density 2), target speeds 10-30;
/// - L85: 4 lanes, 50 vehicles, 85 m (density 1), target speeds 20-30;
/// - L42: 4 lanes, 50 vehicles, 42 m (density 2), target speeds 10-30.
/// Columns: episodes with a collision (and collisions), safe decisions (plans[].safe), the ego's
/// mean speed, the decisions' latency (wall clock: median and maximum over every decision of
/// the family), the share of per-mode boxes (the modes of a vehicle with several, else its box)
/// whose y is wider than a lane, and the boxes of the first decision period (k <= 15, the steps
/// the ego follows the plan the prediction assumed) that miss the truth.
///
/// Two reference columns from the truth (not the boxes; they depend on the planner only through
/// where the ego is), for the density-1 speed target (docs/planner.md "What limits the ego's
/// speed at density 1"):
/// - traffic near the ego: the mean speed of the others within 50 m behind to 150 m ahead of the
///   ego, averaged over the steps;
/// - best lane's flow: per step, the fastest lane's slowest vehicle within 150 m ahead of the ego
///   (by target lane; a lane with none counts as the ego's top target speed), averaged over the
///   steps: what an ego that always sat in the best lane behind its slowest vehicle would drive.
/// `--uncertainty-scale S` scales the half-widths of the planner's Pi (theta1..theta3, about their
/// centres) and omega_x, omega_y by S: S < 1 is *unsound* (the drivers' true theta are drawn in
/// the spec's Pi), a reference for what narrower uncertainty would buy, not a mode of the planner.

#include <lpvbox/highway/episode/containment.hpp>
#include <lpvbox/highway/episode/episode_metrics.hpp>
#include <lpvbox/highway/episode/prediction_callback.hpp>
#include <lpvbox/highway/episode/simulation.hpp>
#include <lpvbox/highway/planning/robust_planner.hpp>
#include <lpvbox/highway/prediction/vehicle_predictor.hpp>
#include <lpvbox/highway/traffic/scenario.hpp>
#include <lpvbox/highway/traffic/traffic_families.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace {

using namespace lpvbox::highway;

struct Row {
  int episodes = 0, collided = 0, collisions = 0;
  long long decisions = 0, safe = 0;
  double speed_sum = 0.0;
  std::vector<double> latencies;
  long long mode_boxes = 0, wide_mode_boxes = 0;
  long long checked = 0, outside = 0;
  double traffic_speed_sum = 0.0, best_lane_flow_sum = 0.0;
};

/// The two reference speeds of the header, for one episode: {traffic near the ego, best lane's
/// flow}.
std::array<double, 2> reference_speeds(const Episode& episode, double top_speed) {
  constexpr double behind = 50.0, ahead = 150.0;
  double near_sum = 0.0, flow_sum = 0.0;
  long long near_steps = 0;
  std::vector<double> slowest(static_cast<std::size_t>(episode.lanes));
  for (std::size_t s = 0; s + 1 < episode.states.size(); ++s) {
    const std::vector<VehicleState>& z = episode.states[s];
    const double ego_x = z[0].x;  // the ego is vehicle 0
    double sum = 0.0;
    int count = 0;
    std::fill(slowest.begin(), slowest.end(), top_speed);
    for (std::size_t v = 1; v < z.size(); ++v) {
      const double dx = z[v].x - ego_x;
      if (dx > -behind && dx < ahead) {
        sum += z[v].v;
        ++count;
      }
      const int lane = episode.target_lanes[s][v];
      if (dx > 0.0 && dx < ahead && lane >= 0 && lane < episode.lanes)
        slowest[static_cast<std::size_t>(lane)] =
            std::min(slowest[static_cast<std::size_t>(lane)], z[v].v);
    }
    if (count > 0) {
      near_sum += sum / count;
      ++near_steps;
    }
    flow_sum += *std::max_element(slowest.begin(), slowest.end());
  }
  const auto steps = static_cast<double>(std::max<std::size_t>(episode.states.size(), 2) - 1);
  return {near_steps > 0 ? near_sum / static_cast<double>(near_steps) : top_speed,
          flow_sum / steps};
}

void add_episode(const Episode& episode, std::uint64_t seed, double top_speed, Row& row) {
  const EpisodeMetrics metrics = episode_metrics(episode);
  const std::array<double, 2> reference = reference_speeds(episode, top_speed);
  row.traffic_speed_sum += reference[0];
  row.best_lane_flow_sum += reference[1];
  ++row.episodes;
  row.collided += metrics.collisions > 0 ? 1 : 0;
  row.collisions += metrics.collisions;
  row.speed_sum += metrics.average_speed;
  for (const PlanDecision& plan : episode.plans) {
    ++row.decisions;
    row.safe += plan.safe ? 1 : 0;
    row.latencies.push_back(plan.latency);
  }
  const auto wide = [](const StateBox& box) { return !(box.y[1] - box.y[0] <= 4.0); };  // NaN: wide
  for (const TrafficPrediction& prediction : episode.predictions) {
    for (std::size_t v = 0; v < prediction.boxes.size(); ++v) {
      if (!modes_of(prediction, v).empty()) {
        for (const PredictedMode& mode : modes_of(prediction, v)) {
          for (const StateBox& box : mode.boxes) {
            ++row.mode_boxes;
            row.wide_mode_boxes += wide(box) ? 1 : 0;
          }
        }
      } else {
        for (const StateBox& box : prediction.boxes[v]) {
          ++row.mode_boxes;
          row.wide_mode_boxes += wide(box) ? 1 : 0;
        }
      }
    }
  }
  const ContainmentReport report = check_containment(episode);  // k <= one decision period
  row.checked += report.checked;
  row.outside += report.outside;
  if (report.worst) {
    const ContainmentMiss& m = *report.worst;
    std::fprintf(stderr,
                 "  %s seed %llu: %lld boxes miss (%lld only the modes), worst vehicle %d, t0 %.2f "
                 "s, t %.3f s, %s %.4f not in [%.4f, %.4f]\n",
                 episode.scenario.c_str(), static_cast<unsigned long long>(seed), report.outside,
                 report.outside_modes, m.id, m.t0, m.t, std::string(m.component).c_str(), m.value,
                 m.lower, m.upper);
  }
}

/// Pi's theta1..theta3 and omega_x, omega_y with their half-widths scaled by `scale` about
/// their centres (the header's --uncertainty-scale).
void narrow(HighwayPredictionOptions& prediction, double scale) {
  for (Bounds* b : {&prediction.theta.theta1, &prediction.theta.theta2, &prediction.theta.theta3}) {
    const double centre = 0.5 * ((*b)[0] + (*b)[1]), half = 0.5 * ((*b)[1] - (*b)[0]) * scale;
    *b = {centre - half, centre + half};
  }
  prediction.omega_x *= scale;
  prediction.omega_y *= scale;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

int run(int argc, char** argv) {
  int seeds = 50, threads = 2;
  double right_lane_reward = PlannerOptions{}.right_lane_reward;
  std::uint64_t first = 0;
  std::string family_name = "all";
  BicycleRemainders remainders = BicycleRemainders::off;
  double uncertainty_scale = 1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(std::string(arg) + ": expected a value");
      return argv[++i];
    };
    if (arg == "--seeds") seeds = std::stoi(value());
    else if (arg == "--first-seed") first = std::stoull(value());
    else if (arg == "--family") family_name = value();
    else if (arg == "--threads") threads = std::stoi(value());
    else if (arg == "--right-lane-reward") right_lane_reward = std::stod(value());
    else if (arg == "--uncertainty-scale") {
      uncertainty_scale = std::stod(value());
      if (!(uncertainty_scale > 0.0 && uncertainty_scale <= 1.0))
        throw std::runtime_error("--uncertainty-scale: expected a number in (0, 1], got " +
                                 std::to_string(uncertainty_scale));
    } else if (arg == "--remainders") {
      const std::string name = value();
      const std::optional<BicycleRemainders> named = bicycle_remainders_from_string(name);
      if (!named)
        throw std::runtime_error("--remainders: expected on, first-period or off, got " + name);
      remainders = *named;
    } else
      throw std::runtime_error("unknown option " + std::string(arg) +
                               " (expected --seeds, --first-seed, --family, --threads, "
                               "--right-lane-reward, --remainders, "
                               "--uncertainty-scale)");
  }
  std::printf(
      "| family | episodes with a collision | safe decisions | ego mean speed | latency median / "
      "max "
      "| per-mode boxes wider than a lane | first-period boxes missing the truth "
      "| traffic near the ego | best lane's flow |\n"
      "|---|---|---|---|---|---|---|---|---|\n");
  bool found = false;
  for (const TrafficFamily family : kTrafficFamilies) {
    if (family_name != "all" && family_name != to_string(family)) continue;
    found = true;
    Row row;
    for (int s = 0; s < seeds; ++s) {
      Scenario scenario = traffic_family_scenario(family, first + static_cast<std::uint64_t>(s));
      scenario.remainders = remainders;
      PlannerOptions options = planner_options(scenario);
      options.threads = threads;
      options.right_lane_reward = right_lane_reward;
      if (uncertainty_scale != 1.0) narrow(options.prediction, uncertainty_scale);
      const RobustPlanner planner(options);
      const PredictionCallback callback = make_prediction_callback(scenario);
      add_episode(simulate(scenario, callback, {}, &planner), scenario.seed,
                  scenario.ego.target_speeds.back(), row);
    }
    const double max_latency =
        row.latencies.empty() ? 0.0 : *std::max_element(row.latencies.begin(), row.latencies.end());
    std::printf(
        "| %s (seeds %llu-%llu) | %d/%d (%d collisions) | %lld/%lld (%.1f %%) | %.2f m/s | %.1f / "
        "%.1f ms "
        "| %.1f %% | %lld of %lld | %.2f m/s | %.2f m/s |\n",
        std::string(to_string(family)).c_str(), static_cast<unsigned long long>(first),
        static_cast<unsigned long long>(first + static_cast<std::uint64_t>(seeds) - 1),
        row.collided, row.episodes, row.collisions, row.safe, row.decisions,
        100.0 * static_cast<double>(row.safe) / static_cast<double>(std::max(row.decisions, 1LL)),
        row.speed_sum / std::max(row.episodes, 1), 1e3 * median(row.latencies), 1e3 * max_latency,
        100.0 * static_cast<double>(row.wide_mode_boxes) /
            static_cast<double>(std::max(row.mode_boxes, 1LL)),
        row.outside, row.checked, row.traffic_speed_sum / std::max(row.episodes, 1),
        row.best_lane_flow_sum / std::max(row.episodes, 1));
    std::fflush(stdout);
  }
  if (!found) throw std::runtime_error("--family: " + family_name + " not in {D80, D40, L85, L42, all}");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "measure_planner_families: %s\n", e.what());
    return 2;
  }
}
