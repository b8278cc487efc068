#include <lpvbox/errors.hpp>
#include <lpvbox/validation/exact_trajectory.hpp>
#include <lpvbox/validation/validate.hpp>

#include "../numerics/portable_uniform.hpp"

#include <nlohmann/json.hpp>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace lpvbox::validation {
namespace {

using Rng = std::mt19937_64;

// Portable draws (std::uniform_real_distribution differs between standard libraries).
using detail::uniform_unit;                                                     // [0, 1)
std::uint64_t below(Rng& rng, std::uint64_t count) { return rng() % count; }    // [0, count)
bool coin(Rng& rng) { return (rng() >> 63) != 0; }
bool chance(Rng& rng, double p) { return uniform_unit(rng) < p; }

/// Indices i with lower(i) < upper(i): the coordinates where a corner has a choice.
std::vector<Eigen::Index> uncertain_coordinates(const Eigen::VectorXd& lower,
                                                const Eigen::VectorXd& upper) {
  std::vector<Eigen::Index> out;
  for (Eigen::Index i = 0; i < lower.size(); ++i)
    if (lower(i) < upper(i)) out.push_back(i);
  return out;
}

/// 2^bits as a double (exact up to 2^1023; only compared with small counts).
double power_of_two(std::size_t bits) { return std::ldexp(1.0, static_cast<int>(bits)); }

/// The elements of the admissible set the runs use: its extremes (polytope vertices, the corners
/// of an affine parameter box, the corner matrices of an interval form) and interior points.
class AdmissibleSet {
 public:
  explicit AdmissibleSet(const UncertainDynamics& dynamics) : dynamics_(dynamics) {
    if (dynamics.form() == DynamicsForm::interval) {
      const IntervalMatrix& box = dynamics.hull();
      for (Eigen::Index j = 0; j < box.lower.cols(); ++j)
        for (Eigen::Index i = 0; i < box.lower.rows(); ++i)
          if (box.lower(i, j) < box.upper(i, j)) uncertain_entries_.emplace_back(i, j);
    }
  }

  double extreme_count() const {
    return dynamics_.form() == DynamicsForm::interval
               ? power_of_two(uncertain_entries_.size())
               : static_cast<double>(dynamics_.vertices().size());
  }

  /// Extreme number `index` < extreme_count() (enumerated only when the count is small).
  Eigen::MatrixXd extreme(std::uint64_t index) const {
    if (dynamics_.form() != DynamicsForm::interval) {
      // lambda = e_i: A(theta) = A0 + Delta A_i.
      return dynamics_.A0() + dynamics_.vertices().at(static_cast<std::size_t>(index));
    }
    Eigen::MatrixXd A = dynamics_.hull().lower;
    for (std::size_t b = 0; b < uncertain_entries_.size(); ++b) {
      const auto [i, j] = uncertain_entries_[b];
      if ((index >> b) & 1U) A(i, j) = dynamics_.hull().upper(i, j);
    }
    return A;
  }

  /// An extreme maximising \f$\langle A, G\rangle = \sum_{ij} A_{ij} G_{ij}\f$ over the
  /// admissible set (linear in A: attained at an extreme; entrywise for the interval form).
  /// \f$G = c\,y^T\f$ gives the maximiser of \f$c^T A y\f$.
  Eigen::MatrixXd maximizer(const Eigen::MatrixXd& G) const {
    if (dynamics_.form() != DynamicsForm::interval) {
      const auto& vertices = dynamics_.vertices();
      std::size_t best = 0;
      double best_value = -std::numeric_limits<double>::infinity();
      for (std::size_t v = 0; v < vertices.size(); ++v) {
        const double value = vertices[v].cwiseProduct(G).sum();
        if (value > best_value) {
          best_value = value;
          best = v;
        }
      }
      return extreme(best);
    }
    Eigen::MatrixXd A = dynamics_.hull().lower;
    for (const auto& [i, j] : uncertain_entries_)
      if (G(i, j) > 0.0) A(i, j) = dynamics_.hull().upper(i, j);
    return A;
  }

  Eigen::MatrixXd random_extreme(Rng& rng) const {
    if (dynamics_.form() != DynamicsForm::interval) {
      return extreme(below(rng, dynamics_.vertices().size()));
    }
    Eigen::MatrixXd A = dynamics_.hull().lower;
    for (const auto& [i, j] : uncertain_entries_)
      if (coin(rng)) A(i, j) = dynamics_.hull().upper(i, j);
    return A;
  }

  Eigen::MatrixXd random_interior(Rng& rng) const {
    if (dynamics_.form() != DynamicsForm::interval) {
      // lambda in the simplex: normalised exponential draws (uniform on the simplex).
      const auto& vertices = dynamics_.vertices();
      std::vector<double> weight(vertices.size());
      double total = 0.0;
      for (double& w : weight) total += (w = -std::log1p(-uniform_unit(rng)));
      Eigen::MatrixXd A = dynamics_.A0();
      if (total <= 0.0) return A + vertices.front();
      for (std::size_t i = 0; i < vertices.size(); ++i) A += (weight[i] / total) * vertices[i];
      return A;
    }
    Eigen::MatrixXd A = dynamics_.hull().lower;
    for (const auto& [i, j] : uncertain_entries_) {
      const double lo = dynamics_.hull().lower(i, j), hi = dynamics_.hull().upper(i, j);
      A(i, j) = std::clamp(lo + uniform_unit(rng) * (hi - lo), lo, hi);
    }
    return A;
  }

 private:
  const UncertainDynamics& dynamics_;
  std::vector<std::pair<Eigen::Index, Eigen::Index>> uncertain_entries_;
};

/// One run: the scenario and the initial state.
struct Run {
  SwitchingScenario scenario;
  Eigen::VectorXd x0;
};

/// Draws the runs, in a fixed order from one generator: the hold runs first, then the random
/// ones. Depends only on the system, the final time and the options.
class RunSampler {
 public:
  RunSampler(const LpvSystem& system, double final_time, const ValidationOptions& options)
      : system_(system),
        set_(system.dynamics()),
        final_time_(final_time),
        options_(options),
        rng_(options.seed) {
    const InputBounds& input = system.input();
    // An input component is known when its bounds coincide at every sample.
    Eigen::VectorXd spread = Eigen::VectorXd::Zero(system.input_dimension());
    for (std::size_t k = 0; k < input.times().size(); ++k) {
      const auto c = static_cast<Eigen::Index>(k);
      spread = spread.cwiseMax(input.upper_samples().col(c) - input.lower_samples().col(c));
    }
    uncertain_inputs_ = uncertain_coordinates(Eigen::VectorXd::Zero(spread.size()), spread);
    uncertain_states_ = uncertain_coordinates(system.x0().lower, system.x0().upper);
    const double combinations = set_.extreme_count() * power_of_two(uncertain_inputs_.size()) *
                                power_of_two(uncertain_states_.size());
    const double half = std::ceil(0.5 * options.runs);
    hold_runs_ = static_cast<int>(std::min(combinations, half));
    enumerate_ = combinations <= half;
  }

  int hold_runs() const { return hold_runs_; }
  const AdmissibleSet& admissible_set() const { return set_; }

  Run next(int index) {
    Run run;
    if (index < hold_runs_) {
      Mode mode;
      Eigen::VectorXd x0;
      if (enumerate_) {
        // Mixed radix: extreme, then input corner, then initial corner.
        auto rest = static_cast<std::uint64_t>(index);
        const auto extremes = static_cast<std::uint64_t>(set_.extreme_count());
        mode.A = set_.extreme(rest % extremes);
        rest /= extremes;
        mode.input_weight = input_corner(rest);
        rest >>= uncertain_inputs_.size();
        x0 = state_corner(rest);
      } else {
        mode.A = set_.random_extreme(rng_);
        mode.input_weight = input_corner(rng_());
        x0 = state_corner(rng_());
      }
      run.scenario.modes.push_back(std::move(mode));
      run.x0 = std::move(x0);
      return run;
    }
    // Random switching.
    const int switches =
        options_.max_switches > 0
            ? 1 + static_cast<int>(below(rng_, static_cast<std::uint64_t>(options_.max_switches)))
            : 0;
    std::vector<double> times;
    for (int s = 0; s < switches; ++s) times.push_back(uniform_unit(rng_) * final_time_);
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    times.erase(std::remove(times.begin(), times.end(), 0.0), times.end());  // must be > 0
    run.scenario.switch_times = std::move(times);
    Eigen::MatrixXd held;
    if (options_.constant_parameter) held = draw_parameter();
    for (std::size_t j = 0; j <= run.scenario.switch_times.size(); ++j) {
      Mode mode;
      mode.A = options_.constant_parameter ? held : draw_parameter();
      mode.input_weight = draw_input_weight();
      run.scenario.modes.push_back(std::move(mode));
    }
    if (coin(rng_)) {
      run.x0 = state_corner(rng_());
    } else {
      const Box& box = system_.x0();
      run.x0 = box.lower;
      for (const Eigen::Index i : uncertain_states_) {
        run.x0(i) = std::clamp(box.lower(i) + uniform_unit(rng_) * (box.upper(i) - box.lower(i)),
                               box.lower(i), box.upper(i));
      }
    }
    return run;
  }

 private:
  Eigen::MatrixXd draw_parameter() {
    return chance(rng_, 0.8) ? set_.random_extreme(rng_) : set_.random_interior(rng_);
  }

  Eigen::VectorXd draw_input_weight() {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(system_.input_dimension());
    for (const Eigen::Index i : uncertain_inputs_) {
      w(i) = chance(rng_, 0.8) ? (coin(rng_) ? 1.0 : 0.0) : uniform_unit(rng_);
    }
    return w;
  }

  /// Bit b of `bits` puts uncertain input b at its upper bound.
  Eigen::VectorXd input_corner(std::uint64_t bits) const {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(system_.input_dimension());
    for (std::size_t b = 0; b < uncertain_inputs_.size() && b < 64; ++b)
      if ((bits >> b) & 1U) w(uncertain_inputs_[b]) = 1.0;
    return w;
  }

  Eigen::VectorXd state_corner(std::uint64_t bits) const {
    Eigen::VectorXd x = system_.x0().lower;
    for (std::size_t b = 0; b < uncertain_states_.size() && b < 64; ++b) {
      const Eigen::Index i = uncertain_states_[b];
      if ((bits >> b) & 1U) x(i) = system_.x0().upper(i);
    }
    return x;
  }

  const LpvSystem& system_;
  AdmissibleSet set_;
  double final_time_;
  const ValidationOptions& options_;
  Rng rng_;
  std::vector<Eigen::Index> uncertain_inputs_, uncertain_states_;
  int hold_runs_ = 0;
  bool enumerate_ = false;
};

/// An extremal run (ValidationOptions::extremal_runs): a piecewise-constant scenario on `pieces`
/// equal pieces of [0, T] that pushes sign * x_state(T) as far as it can, found by the forward-
/// backward sweep of Pontryagin's principle. With the costate \f$c(T) = \pm e_i\f$,
/// \f$\dot c = -A^T c\f$, each piece takes the extreme maximising \f$c^T A (x - x_c)\f$ and
/// the input bound maximising \f$c^T B d\f$ (both at the piece's midpoint), and x(0) the corner
/// maximising \f$c(0)^T x(0)\f$; a few sweeps from the centre's costate. For a held parameter
/// (one extreme throughout) the input and corner choices are optimal up to the pieces; with a
/// switching parameter it is a local search. With `constant_parameter` one extreme holds on every
/// piece. Whatever it finds is an admissible trajectory.
Run extremal_run(const LpvSystem& system, const AdmissibleSet& set, double final_time,
                 Eigen::Index state, double sign, int pieces, int sweeps, bool constant_parameter) {
  const Eigen::Index n = system.state_dimension();
  const double h = final_time / static_cast<double>(pieces);
  const auto count = static_cast<std::size_t>(pieces);
  std::vector<Eigen::MatrixXd> A(count, system.dynamics().A0());
  std::vector<double> midpoints(count);
  for (std::size_t j = 0; j < count; ++j) midpoints[j] = (static_cast<double>(j) + 0.5) * h;
  std::vector<Eigen::VectorXd> c_mid(count);
  Run run;
  for (int sweep = 0; sweep <= sweeps; ++sweep) {
    // Backward: the costate at each piece's midpoint and at 0.
    Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
    c(state) = sign;
    for (std::size_t j = count; j-- > 0;) {
      const Eigen::MatrixXd At = A[j].transpose();
      c_mid[j] = (At * (0.5 * h)).exp() * c;
      c = (At * h).exp() * c;
    }
    const Box& box = system.x0();
    run.x0.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) run.x0(i) = c(i) > 0.0 ? box.upper(i) : box.lower(i);
    const Eigen::MatrixXd Bt = system.B().transpose();
    run.scenario = {};
    for (std::size_t j = 0; j < count; ++j) {
      Mode mode;
      mode.A = A[j];
      const Eigen::VectorXd g = Bt * c_mid[j];
      mode.input_weight = (g.array() > 0.0).cast<double>().matrix();
      run.scenario.modes.push_back(std::move(mode));
      if (j + 1 < count) run.scenario.switch_times.push_back(static_cast<double>(j + 1) * h);
    }
    // Forward: x at the midpoints under the current modes (sweep 0: A0, a guess only), then
    // the maximising extremes, which the run keeps.
    // With a constant parameter (the subdivision method's assumption) one extreme holds
    // throughout: the one maximising the sum over the pieces.
    const TimeSeries x = exact_trajectory(system, run.scenario, run.x0, midpoints);
    Eigen::MatrixXd total = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t j = 0; j < count; ++j) {
      const Eigen::MatrixXd G =
          c_mid[j] * (x.row(static_cast<Eigen::Index>(j)).transpose() - system.center()).transpose();
      if (constant_parameter) {
        total += G;
      } else {
        A[j] = set.maximizer(G);
      }
    }
    if (constant_parameter) std::fill(A.begin(), A.end(), set.maximizer(total));
    for (std::size_t j = 0; j < count; ++j) run.scenario.modes[j].A = A[j];
  }
  return run;
}

void check_options(const ValidationOptions& options) {
  if (options.runs < 1) {
    throw InputError("ValidationOptions::runs: expected an integer >= 1, got " +
                     std::to_string(options.runs));
  }
  if (options.extremal_pieces < 1) {
    throw InputError("ValidationOptions::extremal_pieces: expected an integer >= 1, got " +
                     std::to_string(options.extremal_pieces));
  }
  if (options.interior_points < 0) {
    throw InputError("ValidationOptions::interior_points: expected an integer >= 0, got " +
                     std::to_string(options.interior_points));
  }
  if (options.max_switches < 0) {
    throw InputError("ValidationOptions::max_switches: expected an integer >= 0, got " +
                     std::to_string(options.max_switches));
  }
  if (!(options.tolerance >= 0.0) || !std::isfinite(options.tolerance)) {
    throw InputError("ValidationOptions::tolerance: expected a finite number >= 0, got " +
                     std::to_string(options.tolerance));
  }
}

void check_sizes(const LpvSystem& system, const Prediction& p, std::size_t index) {
  const std::string where = "predictions[" + std::to_string(index) + "]";
  const Eigen::Index n = system.state_dimension();
  const Eigen::Index rows = p.t.size();
  if (rows < 1 || p.t(0) != 0.0) {
    throw InputError(where + ".t: expected a grid starting at t = 0, got " +
                     (rows < 1 ? std::string("no times") : std::to_string(p.t(0))));
  }
  for (Eigen::Index k = 1; k < rows; ++k) {
    if (!(p.t(k) > p.t(k - 1))) {
      throw InputError(where + ".t[" + std::to_string(k) + "]: expected increasing times, got " +
                       std::to_string(p.t(k)) + " after " + std::to_string(p.t(k - 1)));
    }
  }
  const auto shape = [](const TimeSeries& M) {
    return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
  };
  const std::string expected = std::to_string(rows) + "x" + std::to_string(n);
  if (p.lower.rows() != rows || p.lower.cols() != n || p.upper.rows() != rows ||
      p.upper.cols() != n) {
    throw InputError(where + ".lower/upper: expected " + expected + " (times x states), got " +
                     shape(p.lower) + " and " + shape(p.upper));
  }
  if (p.tube_lower.has_value() != p.tube_upper.has_value()) {
    throw InputError(where + ".tube: expected both tube_lower and tube_upper, got one");
  }
  if (p.tube_lower && (p.tube_lower->rows() != rows - 1 || p.tube_lower->cols() != n ||
                       p.tube_upper->rows() != rows - 1 || p.tube_upper->cols() != n)) {
    throw InputError(where + ".tube: expected " + std::to_string(rows - 1) + "x" +
                     std::to_string(n) + " (steps x states), got " + shape(*p.tube_lower) +
                     " and " + shape(*p.tube_upper));
  }
}

/// The running tallies for one prediction.
struct Tally {
  ValidationReport report;
  bool run_violated = false;

  void check(int run, double time, Eigen::Index state, double value, double lower, double upper,
             double tolerance, bool in_tube) {
    (in_tube ? report.checked_tube_points : report.checked_points) += 1;
    const double amount = std::max(value - upper, lower - value);
    // `!(amount <= tolerance)` also counts a NaN bound or value as a violation.
    if (!(amount <= tolerance)) {
      ++(in_tube ? report.tube_violations : report.grid_violations);
      run_violated = true;
      if (!(amount <= report.max_violation) || !report.worst) {
        report.max_violation = amount;
        report.worst = Violation{run, time, state, value, lower, upper, in_tube, amount};
      }
    }
  }
};

nlohmann::ordered_json number(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

}  // namespace

std::vector<ValidationReport> check_predictions(const LpvSystem& system,
                                                std::span<const Prediction> predictions,
                                                const ValidationOptions& options) {
  check_options(options);
  if (predictions.empty()) return {};
  for (std::size_t i = 0; i < predictions.size(); ++i) {
    check_sizes(system, predictions[i], i);
    if (predictions[i].t.size() != predictions[0].t.size() ||
        predictions[i].t != predictions[0].t) {
      throw InputError("predictions[" + std::to_string(i) +
                       "].t: expected the time grid of predictions[0], got another one");
    }
  }
  const Eigen::VectorXd& grid = predictions[0].t;
  const Eigen::Index steps = grid.size() - 1;
  const Eigen::Index n = system.state_dimension();
  const bool any_tube = std::any_of(predictions.begin(), predictions.end(),
                                    [](const Prediction& p) { return p.tube_lower.has_value(); });

  // The query times: every grid time and, when a tube is checked, the interior points; grid
  // time k is row k * stride.
  const Eigen::Index inner = any_tube ? options.interior_points : 0;
  const Eigen::Index stride = inner + 1;
  std::vector<double> times;
  times.reserve(static_cast<std::size_t>(steps * stride + 1));
  for (Eigen::Index k = 0; k < steps; ++k) {
    times.push_back(grid(k));
    const double step = grid(k + 1) - grid(k);
    for (Eigen::Index j = 1; j <= inner; ++j) {
      times.push_back(grid(k) + static_cast<double>(j) * step / static_cast<double>(stride));
    }
  }
  times.push_back(grid(steps));

  std::vector<Tally> tallies(predictions.size());
  TimeSeries hull_lower =
      TimeSeries::Constant(steps + 1, n, std::numeric_limits<double>::infinity());
  TimeSeries hull_upper = -hull_lower;

  RunSampler sampler(system, grid(steps), options);
  // The extremal runs follow the random ones: two per state (each bound at the final time).
  const int extremal = options.extremal_runs ? static_cast<int>(2 * n) : 0;
  const int total_runs = options.runs + extremal;
  for (int run = 0; run < total_runs; ++run) {
    const Run drawn =
        run < options.runs
            ? sampler.next(run)
            : extremal_run(system, sampler.admissible_set(), grid(steps), (run - options.runs) / 2,
                           (run - options.runs) % 2 == 0 ? 1.0 : -1.0, options.extremal_pieces, 3,
                           options.constant_parameter);
    const TimeSeries x = exact_trajectory(system, drawn.scenario, drawn.x0, times);
    const double tolerance = options.tolerance * (1.0 + x.cwiseAbs().maxCoeff());
    for (Eigen::Index k = 0; k <= steps; ++k) {
      hull_lower.row(k) = hull_lower.row(k).cwiseMin(x.row(k * stride));
      hull_upper.row(k) = hull_upper.row(k).cwiseMax(x.row(k * stride));
    }
    for (std::size_t p = 0; p < predictions.size(); ++p) {
      const Prediction& prediction = predictions[p];
      Tally& tally = tallies[p];
      tally.run_violated = false;
      for (Eigen::Index k = 0; k <= steps; ++k) {
        for (Eigen::Index i = 0; i < n; ++i) {
          tally.check(run, grid(k), i, x(k * stride, i), prediction.lower(k, i),
                      prediction.upper(k, i), tolerance, false);
        }
      }
      if (prediction.tube_lower) {
        // Tube row k holds on the closed step [t_k, t_{k+1}]: both ends and the interior.
        for (Eigen::Index k = 0; k < steps; ++k) {
          for (Eigen::Index r = k * stride; r <= (k + 1) * stride; ++r) {
            for (Eigen::Index i = 0; i < n; ++i) {
              tally.check(run, times[static_cast<std::size_t>(r)], i, x(r, i),
                          (*prediction.tube_lower)(k, i), (*prediction.tube_upper)(k, i), tolerance,
                          true);
            }
          }
        }
      }
      if (tally.run_violated) ++tally.report.violating_runs;
    }
    if (options.progress) options.progress(run + 1, total_runs);
  }

  std::vector<ValidationReport> reports;
  for (std::size_t p = 0; p < predictions.size(); ++p) {
    const Prediction& prediction = predictions[p];
    ValidationReport report = std::move(tallies[p].report);
    report.runs = total_runs;
    report.extremal_runs = extremal;
    report.hold_runs = sampler.hold_runs();
    report.violations = report.grid_violations + report.tube_violations;
    report.tolerance = options.tolerance;
    report.constant_parameter = options.constant_parameter;
    report.method = prediction.method;
    report.integrator = prediction.integrator;
    report.aggregation = prediction.aggregation;
    report.seed = options.seed;
    double sum = 0.0;
    long long count = 0;
    for (Eigen::Index k = 0; k <= steps; ++k) {
      for (Eigen::Index i = 0; i < n; ++i) {
        const double lo = hull_lower(k, i), hi = hull_upper(k, i);
        const double scale = 1.0 + std::max(std::abs(lo), std::abs(hi));
        if (hi - lo > 1e3 * options.tolerance * scale) {
          sum += (prediction.upper(k, i) - prediction.lower(k, i)) / (hi - lo);
          ++count;
        }
      }
    }
    report.width_ratio =
        count > 0 ? sum / static_cast<double>(count) : std::numeric_limits<double>::quiet_NaN();
    report.final_width_ratio.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double lo = hull_lower(steps, i), hi = hull_upper(steps, i);
      const double scale = 1.0 + std::max(std::abs(lo), std::abs(hi));
      report.final_width_ratio(i) =
          hi - lo > 1e3 * options.tolerance * scale
              ? (prediction.upper(steps, i) - prediction.lower(steps, i)) / (hi - lo)
              : std::numeric_limits<double>::quiet_NaN();
    }
    reports.push_back(std::move(report));
  }
  return reports;
}

ValidationReport check_prediction(const LpvSystem& system, const Prediction& prediction,
                                  const ValidationOptions& options) {
  return check_predictions(system, std::span<const Prediction>(&prediction, 1), options).front();
}

ValidationReport validate(const LpvSystem& system, const PredictionOptions& prediction_options,
                          const ValidationOptions& options) {
  check_options(options);  // before the prediction, which may take a while
  const Prediction prediction = predict(system, prediction_options);
  ValidationOptions effective = options;
  // Subdivision bounds hold only for a parameter constant in time.
  if (prediction_options.method == Method::subdivision) effective.constant_parameter = true;
  return check_prediction(system, prediction, effective);
}

std::string validation_to_json(const ValidationReport& report) {
  nlohmann::ordered_json out;
  out["runs"] = report.runs;
  out["violations"] = report.violations;
  out["max_violation"] = number(report.max_violation);
  out["width_ratio"] = number(report.width_ratio);
  out["final_width_ratio"] = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < report.final_width_ratio.size(); ++i)
    out["final_width_ratio"].push_back(number(report.final_width_ratio(i)));
  out["grid_violations"] = report.grid_violations;
  out["tube_violations"] = report.tube_violations;
  out["violating_runs"] = report.violating_runs;
  out["hold_runs"] = report.hold_runs;
  out["extremal_runs"] = report.extremal_runs;
  out["checked_points"] = report.checked_points;
  out["checked_tube_points"] = report.checked_tube_points;
  out["tolerance"] = report.tolerance;
  out["method"] = std::string(to_string(report.method));
  out["integrator"] = std::string(to_string(report.integrator));
  if (report.method == Method::novel)
    out["aggregation"] = std::string(to_string(report.aggregation));
  out["constant_parameter"] = report.constant_parameter;
  out["seed"] = report.seed;
  if (report.worst) {
    const Violation& v = *report.worst;
    out["worst"] = {{"run", v.run},         {"time", v.time},
                    {"state", v.state},     {"value", v.value},
                    {"lower", v.lower},     {"upper", v.upper},
                    {"in_tube", v.in_tube}, {"amount", number(v.amount)}};
  } else {
    out["worst"] = nullptr;
  }
  return out.dump() + "\n";
}

}  // namespace lpvbox::validation
