/// @file
/// Measurement for issue 18: the rotating change of coordinates on lightly damped systems.
///  1. The oscillatory example (examples/models/oscillatory.json): the width of each state at
///     1, 5 and 10 s for the static real-Jordan predictor, the rotation alone (RotatingPredictor
///     in GuaranteedIntegrator, each row mapped back by R(t) and S with Lemma 1) and predict()
///     (the rotation with the block-norm bound), against the hull of 300 sampled exact
///     trajectories (validate).
///  2. The oscillatory random family, n = 2..8: violations and the ratio per state at the
///     horizon (predicted width / sampled hull), its distribution.
/// Prints tables (docs/benchmarks.md); not a Google Benchmark program, not run in CI.
///
/// With `extremal`, the family's validations add the extremal runs (two per state, issue 23).
///
/// Usage: measure_rotating [SEEDS_PER_DIMENSION [RUNS [extremal]]]   (defaults 40 and 100)

#include <lpvbox/integrator/guaranteed_integrator.hpp>
#include <lpvbox/interval/interval_arithmetic.hpp>
#include <lpvbox/io/model_reader.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/predictor/rotating_predictor.hpp>
#include <lpvbox/transform/metzler_transform.hpp>
#include <lpvbox/validation/random_systems.hpp>
#include <lpvbox/validation/validate.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using lpvbox::Box;

/// Widths of x at the grid rows `rows` for the rotation alone (no norm bound, no model error:
/// an ablation, not a guaranteed result).
std::vector<Eigen::VectorXd> rotation_alone(const lpvbox::LpvSystem& system, const std::vector<Eigen::Index>& rows) {
  const lpvbox::MetzlerTransform t =
      lpvbox::make_metzler_transform(system.dynamics().A0(), lpvbox::TransformMethod::rotating);
  const lpvbox::UncertainDynamics dynamics = t.apply(system.dynamics());
  const lpvbox::RotatingPredictor predictor(dynamics, t.S_inverse * system.B(), system.input(), t.frame);
  lpvbox::GuaranteedIntegrator integrator(system.state_dimension());
  const Box x0{system.x0().lower - system.center(), system.x0().upper - system.center()};
  Box w = lpvbox::multiply(t.S_inverse, x0);
  Eigen::VectorXd tube_lower(w.size()), tube_upper(w.size());
  std::vector<Eigen::VectorXd> out;
  const Eigen::Index n = w.size();
  Eigen::MatrixXd mid(n, n), radius(n, n);
  for (Eigen::Index k = 0; k <= rows.back(); ++k) {
    if (std::find(rows.begin(), rows.end(), k) != rows.end()) {
      const double time = static_cast<double>(k) * system.dt;
      t.frame.enclose(time, time, mid, radius);
      const Box z = lpvbox::multiply(lpvbox::IntervalMatrix{mid - radius, mid + radius}, w);
      const Box x = lpvbox::multiply(t.S, z);
      out.push_back(x.upper - x.lower);
    }
    integrator.step_enclosed(predictor, static_cast<double>(k) * system.dt, system.dt, w.lower, w.upper,
                             tube_lower, tube_upper);
  }
  return out;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::round(q * static_cast<double>(v.size() - 1)))];
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 40;
  const int runs = argc > 2 ? std::atoi(argv[2]) : 100;
  const bool extremal = argc > 3 && std::string(argv[3]) == "extremal";

  // 1. The example.
  const lpvbox::LpvSystem example =
      lpvbox::io::read_model_file(LPVBOX_SOURCE_DIR "/examples/models/oscillatory.json");
  lpvbox::validation::ValidationOptions vopt;
  vopt.runs = 300;
  const std::vector<Eigen::Index> rows{100, 500, 1000};
  lpvbox::PredictionOptions static_options;
  static_options.transform.time_varying = false;
  const lpvbox::Prediction fixed = lpvbox::predict(example, static_options);
  const lpvbox::Prediction rotating = lpvbox::predict(example);
  const auto alone = rotation_alone(example, rows);
  // The sampled hull: the predicted width divided by validate's ratio at the final time, and
  // the hull at the earlier rows from the same trajectories (check_prediction on the prediction).
  const lpvbox::validation::ValidationReport report =
      lpvbox::validation::check_prediction(example, rotating, vopt);
  std::printf("## The oscillatory example (guaranteed, max-lemma1, dt = 0.01 s)\n\n");
  std::printf("| t [s] | state | static real-Jordan | rotation alone | rotation + block norms | sampled hull (300 runs) |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Eigen::Index k = rows[r];
    for (Eigen::Index i = 0; i < example.state_dimension(); ++i) {
      const double w_static = fixed.upper(k, i) - fixed.lower(k, i);
      const double w_rot = rotating.upper(k, i) - rotating.lower(k, i);
      const bool last = r + 1 == rows.size();
      const double hull = last ? w_rot / report.final_width_ratio(i) : std::nan("");
      std::printf("| %.0f | x%lld | %.3g | %.3g | %.3g | %s |\n", static_cast<double>(k) * example.dt,
                  static_cast<long long>(i + 1), w_static, alone[r](i), w_rot,
                  last ? (std::to_string(hull).substr(0, 6)).c_str() : "");
    }
  }
  std::printf("\nviolations %lld; ratio at 10 s per state:", report.violations);
  for (Eigen::Index i = 0; i < report.final_width_ratio.size(); ++i)
    std::printf(" %.2f", report.final_width_ratio(i));
  std::printf("\n\n");

  // 2. The random family.
  std::printf("## Random oscillatory systems (|b|/|a| in [2, 10]), %d seeds per n, %d runs each\n\n", seeds, runs);
  std::printf("| n | systems | violations | ratio at the horizon: median | p90 | max |\n|---|---|---|---|---|---|\n");
  std::vector<double> all;
  long long total_violations = 0;
  for (Eigen::Index n = 2; n <= 8; ++n) {
    std::vector<double> ratios;
    long long violations = 0;
    for (int s = 0; s < seeds; ++s) {
      lpvbox::validation::RandomSystemSpec spec;
      spec.family = lpvbox::validation::SystemFamily::oscillatory;
      spec.form = static_cast<lpvbox::DynamicsForm>(s % 3);
      spec.dimension = n;
      spec.time_varying_input = s % 2 == 1;
      const lpvbox::LpvSystem system = lpvbox::validation::random_system(spec, 18000 + static_cast<std::uint64_t>(s));
      lpvbox::validation::ValidationOptions o;
      o.runs = runs;
      o.seed = static_cast<std::uint64_t>(s) + 1;
      o.extremal_runs = extremal;
      const auto rep = lpvbox::validation::validate(system, {}, o);
      violations += rep.violations;
      for (Eigen::Index i = 0; i < rep.final_width_ratio.size(); ++i) {
        if (std::isfinite(rep.final_width_ratio(i))) ratios.push_back(rep.final_width_ratio(i));
      }
    }
    all.insert(all.end(), ratios.begin(), ratios.end());
    total_violations += violations;
    std::printf("| %lld | %d | %lld | %.2f | %.2f | %.2f |\n", static_cast<long long>(n), seeds, violations,
                quantile(ratios, 0.5), quantile(ratios, 0.9), quantile(ratios, 1.0));
  }
  std::printf("| all | %d | %lld | %.2f | %.2f | %.2f |\n", 7 * seeds, total_violations, quantile(all, 0.5),
              quantile(all, 0.9), quantile(all, 1.0));
  return total_violations == 0 ? 0 : 1;
}
