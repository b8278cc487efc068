#include "commands.hpp"
#include "plots.hpp"

#include <lpvbox/certificate/theorem1_certificate.hpp>
#include <lpvbox/errors.hpp>
#include <lpvbox/examples.hpp>
#include <lpvbox/io/atomic_file.hpp>
#include <lpvbox/io/prediction_writer.hpp>
#include <lpvbox/prediction.hpp>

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
               "  paper's Euler discretisation misses (0.745193; lpvbox validate --integrator euler).\n\nWrote:\n";
  for (const auto& path : written) std::cout << "  " << path << "\n";
  return 0;
}

}  // namespace

Command add_demo_command(CLI::App& app) {
  auto directory = std::make_shared<std::string>("lpvbox-demo");
  CLI::App* sub = app.add_subcommand(
      "demo", "Run the built-in examples (the paper's motivating example with both predictors) "
              "and write their plots and CSV files");
  sub->add_option("--output", *directory, "output directory")->capture_default_str();
  return [directory] { return run_demo(*directory); };
}

}  // namespace lpvbox::cli
