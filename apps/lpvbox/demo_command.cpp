#include "commands.hpp"
#include "plots.hpp"

#include <lpvbox/certificate/theorem1_certificate.hpp>
#include <lpvbox/errors.hpp>
#include <lpvbox/examples.hpp>
#include <lpvbox/highway/episode/containment.hpp>
#include <lpvbox/highway/episode/episode_metrics.hpp>
#include <lpvbox/highway/episode/prediction_callback.hpp>
#include <lpvbox/highway/planning/robust_planner.hpp>
#include <lpvbox/highway/traffic/scenarios.hpp>
#include <lpvbox/highway/output/scene_picture.hpp>
#include <lpvbox/highway/episode/simulation.hpp>
#include <lpvbox/highway/output/trajectories_writer.hpp>
#include <lpvbox/io/atomic_file.hpp>
#include <lpvbox/io/prediction_writer.hpp>
#include <lpvbox/prediction.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace lpvbox::cli {
namespace {

std::string interval_text(const Prediction& p, double time) {
  const Eigen::Index k = p.index_at(time);
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "[%+.6g, %+.6g]", p.lower(k, 0), p.upper(k, 0));
  return buffer;
}

/// The y interval width of the target's box in the first prediction set, at `time` after t0.
double target_lateral_width(const highway::Episode& episode, double time) {
  if (episode.predictions.empty()) return std::nan("");
  const highway::TrafficPrediction& p = episode.predictions.front();
  for (std::size_t v = 0; v < episode.vehicles.size(); ++v) {
    if (episode.vehicles[v].role != highway::VehicleRole::target) continue;
    for (std::size_t i = 0; i < p.ids.size(); ++i) {
      if (p.ids[i] != episode.vehicles[v].id) continue;
      const auto k = static_cast<std::size_t>(std::lround(time / p.dt));
      if (k >= p.boxes[i].size()) return std::nan("");
      return p.boxes[i][k].y[1] - p.boxes[i][k].y[0];
    }
  }
  return std::nan("");
}

/// Writes trajectories.json, scene.svg, scene.png and viewer.html of `episode` to `out`.
void write_highway_run(const std::filesystem::path& out, const highway::Episode& episode,
                       const highway::EpisodeMetrics& metrics, std::vector<std::string>& written) {
  std::error_code error;
  std::filesystem::create_directories(out, error);
  if (error) {
    throw InputError(out.string() + ": cannot create the output directory (" + error.message() + ")");
  }
  const std::string trajectories = highway::trajectories_to_json(episode, metrics);
  io::write_file_atomically(out / "trajectories.json", trajectories);
  highway::write_scene_pictures(out, nlohmann::json::parse(trajectories));
  for (const char* file : {"trajectories.json", "scene.svg", "scene.png", "viewer.html"}) {
    written.push_back((out / file).string());
  }
}

/// Scenarios A (novel and naive, the paper's Fig. 3a/3b) and B (Fig. 3c): one directory each
/// with trajectories.json, scene.svg, scene.png and viewer.html, and A's two scenes side by side;
/// then A (issue 6; about 0.3 s on a 2-core machine) and E (dense traffic, the ego's target
/// speeds 10-30 m/s) with the robust planner.
void run_highway_demo(const std::filesystem::path& directory, std::vector<std::string>& written) {
  struct Run {
    std::string name;
    highway::Scenario scenario;
  };
  highway::Scenario a_novel = highway::scenario_lone_target();
  a_novel.predictor = Method::novel;
  highway::Scenario a_naive = a_novel;
  a_naive.predictor = Method::naive;
  const std::vector<Run> runs{{"highway-A-novel", a_novel},
                              {"highway-A-naive", a_naive},
                              {"highway-B-novel", highway::scenario_cut_in()}};
  std::cout << "\nlpvbox demo: the highway scenarios of spec/highway.md (lpvbox highway), the\n"
               "  target's lateral box predicted at t0 = 0 (width of y) and the truth against\n"
               "  every box of the episode:\n\n";
  std::printf("  %-16s  %12s  %12s  %s\n", "run", "y width 1 s", "y width 2 s", "truth outside boxes");
  long long outside = 0;
  for (const Run& run : runs) {
    const highway::Episode episode =
        highway::simulate(run.scenario, highway::make_prediction_callback(run.scenario));
    const highway::ContainmentReport report = highway::check_containment(episode);
    write_highway_run(directory / run.name, episode, highway::episode_metrics(episode), written);
    std::printf("  %-16s  %10.3g m  %10.3g m  %lld of %lld\n", run.name.c_str(),
                target_lateral_width(episode, 1.0), target_lateral_width(episode, 2.0),
                report.outside, report.checked);
    outside += report.outside;
  }
  // Fig. 3a/3b: the two predictors on the same decision, one above the other.
  io::write_file_atomically(
      directory / "highway-A-comparison.html",
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Scenario A: novel against "
      "naive</title></head>\n<body style=\"font-family: sans-serif\">\n<h1>Scenario A: the "
      "target's predicted boxes, novel (top) against naive (bottom)</h1>\n"
      "<p>Cf. the paper's Fig. 3a/3b. Each picture links to its episode viewer.</p>\n"
      "<a href=\"highway-A-novel/viewer.html\"><img src=\"highway-A-novel/scene.svg\" "
      "alt=\"novel\" style=\"width: 100%\"></a>\n"
      "<a href=\"highway-A-naive/viewer.html\"><img src=\"highway-A-naive/scene.svg\" "
      "alt=\"naive\" style=\"width: 100%\"></a>\n</body></html>\n");
  written.push_back((directory / "highway-A-comparison.html").string());
  std::cout << "\n  The naive lateral box covers the road within about a second; the novel one stays\n"
               "  bounded (docs/highway.md). "
            << (outside == 0 ? "Every box contains the simulated truth.\n"
                             : "Some boxes miss the simulated truth (see lpvbox highway).\n");

  // Scenario A decided by the robust planner on the novel predictor (lpvbox highway --planner
  // robust): the paper's point, an ego that overtakes safely because the boxes stay bounded.
  const highway::RobustPlanner planner(highway::planner_options(a_novel));
  const highway::Episode robust =
      highway::simulate(a_novel, highway::make_prediction_callback(a_novel), {}, &planner);
  const highway::EpisodeMetrics metrics = highway::episode_metrics(robust);
  write_highway_run(directory / "highway-A-robust", robust, metrics, written);
  char overtake[64] = "does not overtake the target";
  if (metrics.overtake_time) {
    std::snprintf(overtake, sizeof overtake, "overtakes the target at t = %.2f s", *metrics.overtake_time);
  }
  std::printf("\n  highway-A-robust (lpvbox highway --planner robust, novel): the ego %s, %d %s\n",
              overtake, metrics.collisions, metrics.collisions == 1 ? "collision" : "collisions");

  // Scenario E (dense traffic, the ego's target speeds 10-30 m/s) decided by the same planner:
  // the ego can follow traffic that brakes below 20 m/s.
  const highway::Scenario e = *highway::builtin_scenario("E");
  const highway::RobustPlanner e_planner(highway::planner_options(e));
  const highway::Episode dense =
      highway::simulate(e, highway::make_prediction_callback(e), {}, &e_planner);
  const highway::EpisodeMetrics e_metrics = highway::episode_metrics(dense);
  write_highway_run(directory / "highway-E-robust", dense, e_metrics, written);
  int safe = 0;
  for (const highway::PlanDecision& plan : dense.plans) safe += plan.safe ? 1 : 0;
  std::printf("  highway-E-robust (dense traffic, target speeds 10-30 m/s): %d %s, %d of %zu\n"
              "    decisions safe against every box, average speed %.2f m/s\n",
              e_metrics.collisions, e_metrics.collisions == 1 ? "collision" : "collisions", safe,
              dense.plans.size(), e_metrics.average_speed);
}

int run_demo(const std::filesystem::path& directory) {
  namespace fs = std::filesystem;
  const LpvSystem system = examples::motivating_example();
  PredictionOptions options;  // the defaults: guaranteed integrator, dt = 0.01 s
  options.method = Method::novel;
  const Prediction novel = predict(system, options);
  options.method = Method::naive;
  const Prediction naive = predict(system, options);

  std::error_code error;
  fs::create_directories(directory, error);
  if (error) {
    throw InputError(directory.string() + ": cannot create the output directory (" +
                     error.message() + ")");
  }
  std::vector<std::string> written;
  const auto write = [&](const std::string& name, const std::string& content) {
    io::write_file_atomically(directory / name, content);
    written.push_back((directory / name).string());
  };
  const auto plot = [&](const std::string& name, const std::string& title,
                        std::vector<io::BoundSeries> series,
                        std::optional<std::pair<double, double>> range) {
    io::PlotSpec spec;
    spec.title = title;
    spec.state_names = system.state_names;
    spec.series = std::move(series);
    spec.y_range = range;
    write_plot(directory / name, spec);
    written.push_back((directory / name).string());
  };
  write("motivating-novel.csv", io::prediction_to_csv(novel));
  write("motivating-naive.csv", io::prediction_to_csv(naive));
  plot("motivating-novel.svg",
       "Motivating example: the novel predictor (eq. IP_main) stays bounded (cf. paper Fig. 2)",
       {plot_series(novel)}, std::nullopt);
  plot("motivating-naive.svg",
       "Motivating example: the naive predictor (eq. IP_direct) diverges (cf. paper Fig. 1)",
       {plot_series(naive)}, std::nullopt);
  plot("motivating-comparison.svg", "Motivating example: naive against novel (guaranteed, dt = 0.01 s)",
       {plot_series(naive), plot_series(novel)}, std::make_pair(-3.0, 3.0));

  std::cout << "lpvbox demo: the paper's motivating example, dx/dt = -theta(t) x + d(t),\n"
               "  theta in [0.5, 1.5], d in [-0.1, 0.1], x(0) in [1.0, 1.1]; guaranteed integrator,\n"
               "  dt = 0.01 s (sound for the continuous-time system, rounding included)\n\n";
  std::printf("  %6s  %-30s  %-30s\n", "t [s]", "novel (eq. IP_main)", "naive (eq. IP_direct)");
  for (const double t : {1.0, 2.0, 5.0, 10.0}) {
    std::printf("  %6.1f  %-30s  %-30s\n", t, interval_text(novel, t).c_str(),
                interval_text(naive, t).c_str());
  }
  const CertificationResult certificate = certify(system);
  if (certificate.feasible) {
    std::printf("\n  Theorem 1 certificate (lpvbox certify): found, margin %.4g (%s); re-checked:\n"
                "  max eig(Upsilon) = %.3g <= 0, smallest strict condition = %.3g > 0, so the\n"
                "  novel predictor is input-to-state stable.\n",
                certificate.margin.value_or(0.0), certificate.solver.c_str(),
                certificate.check->max_eig_upsilon, certificate.check->min_positivity);
  } else {
    std::printf("\n  Theorem 1 certificate (lpvbox certify): none (%s): %s\n",
                certificate.solver.c_str(), certificate.diagnosis.c_str());
  }
  std::cout << "\n  The naive predictor diverges although every admissible system is stable; the\n"
               "  novel one stays bounded (its steady state is near [-0.2, 0.2]). Both contain\n"
               "  x(1) = 0.2 + 0.9 e^-0.5 = 0.745878 (theta = 0.5, d = 0.1 held), which the\n"
               "  paper's Euler discretisation misses (0.745193; lpvbox validate --integrator euler).\n";
  run_highway_demo(directory, written);
  std::cout << "\nWrote:\n";
  for (const auto& path : written) std::cout << "  " << path << "\n";
  return 0;
}

}  // namespace

Command add_demo_command(CLI::App& app) {
  auto directory = std::make_shared<std::string>("lpvbox-demo");
  CLI::App* sub = app.add_subcommand(
      "demo", "Run the built-in examples (the paper's motivating example with both predictors; "
              "highway scenarios A, with both and with the robust planner, B, and E with the robust "
              "planner) and write their plots, CSV files and scenes");
  sub->add_option("--output", *directory, "output directory")->capture_default_str();
  return [directory] { return run_demo(*directory); };
}

}  // namespace lpvbox::cli
