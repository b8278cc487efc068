/// @file
/// Measurement for issue 23: how tight the default prediction is on generic systems.
/// The random static families (Metzler centres, real and complex eigenvalues made non-Metzler by
/// a random similarity), every form, constant and time-varying input bounds, n = 2..8, horizon
/// 3 s: per system, the widest ratio over the states at the horizon of (predicted width) /
/// (width of the hull of sampled exact trajectories, validate), for each choice of coordinates;
/// its distribution, and the violations.
/// Prints tables (docs/benchmarks.md); not a Google Benchmark program, not run in CI.
///
/// With `extremal`, validate adds its extremal runs (two per state) to the random ones.
///
/// Usage: measure_generic [SYSTEMS [RUNS [extremal]]]   (defaults 200 and 100)

#include <lpvbox/prediction.hpp>
#include <lpvbox/validation/random_systems.hpp>
#include <lpvbox/validation/validate.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::round(q * static_cast<double>(v.size() - 1)))];
}

const char* form_name(lpvbox::DynamicsForm form) {
  switch (form) {
    case lpvbox::DynamicsForm::polytope: return "polytope";
    case lpvbox::DynamicsForm::affine: return "affine";
    case lpvbox::DynamicsForm::interval: return "interval";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  namespace v = lpvbox::validation;
  const int systems = argc > 1 ? std::atoi(argv[1]) : 200;
  const int runs = argc > 2 ? std::atoi(argv[2]) : 100;
  const bool extremal = argc > 3 && std::string(argv[3]) == "extremal";
  const std::vector<std::pair<std::string, lpvbox::Coordinates>> choices{
      {"single", lpvbox::Coordinates::single}, {"intersect", lpvbox::Coordinates::intersect}};

  struct Row {
    std::string label;
    std::vector<double> worst;  // per system: the largest ratio over the states
    long long violations = 0;
    double seconds = 0.0;
  };
  std::vector<Row> rows;
  for (const auto& choice : choices) rows.push_back({choice.first, {}, 0, 0.0});
  std::printf("| system | n | family | form | method |");
  for (const auto& c : choices) std::printf(" %s |", c.first.c_str());
  std::printf("\n|---|---|---|---|---|");
  for (std::size_t c = 0; c < choices.size(); ++c) std::printf("---|");
  std::printf("\n");
  for (int s = 0; s < systems; ++s) {
    const v::RandomSystemSpec spec = v::generic_spec(static_cast<std::size_t>(s));
    const lpvbox::LpvSystem system = v::generic_system(static_cast<std::size_t>(s));
    std::printf("| %d | %lld | %s | %s |", s, static_cast<long long>(spec.dimension),
                std::string(v::to_string(spec.family)).c_str(),
                form_name(spec.form));
    std::string method;
    std::vector<double> cells;
    for (std::size_t c = 0; c < choices.size(); ++c) {
      lpvbox::PredictionOptions options;
      options.coordinates = choices[c].second;
      v::ValidationOptions o;
      o.runs = runs;
      o.seed = static_cast<std::uint64_t>(s) + 1;
      o.extremal_runs = extremal;
      const auto start = std::chrono::steady_clock::now();
      const lpvbox::Prediction p = lpvbox::predict(system, options);
      rows[c].seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const v::ValidationReport report = v::check_prediction(system, p, o);
      if (c == 0 && p.transform) method = std::string(lpvbox::to_string(p.transform->method));
      double worst = 0.0;
      for (Eigen::Index i = 0; i < report.final_width_ratio.size(); ++i) {
        if (std::isfinite(report.final_width_ratio(i))) worst = std::max(worst, report.final_width_ratio(i));
      }
      rows[c].worst.push_back(worst);
      rows[c].violations += report.violations;
      cells.push_back(worst);
    }
    std::printf(" %s |", method.c_str());
    for (const double cell : cells) std::printf(" %.3g |", cell);
    std::printf("\n");
    std::fflush(stdout);
  }
  std::printf("\n| coordinates | systems | violations | widest ratio at 3 s: median | p90 | max | predict time [s] |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  long long violations = 0;
  for (const Row& r : rows) {
    violations += r.violations;
    std::printf("| %s | %zu | %lld | %.2f | %.2f | %.3g | %.3f |\n", r.label.c_str(), r.worst.size(),
                r.violations, quantile(r.worst, 0.5), quantile(r.worst, 0.9), quantile(r.worst, 1.0),
                r.seconds);
  }
  return violations == 0 ? 0 : 1;
}
