// The subdivision method (the paper's reference Leurent 2018, after Adrot 2003): the naive
// predictor, eq. (IP_direct), on every cell of the parameter set x every sub-box of the initial
// box, and the hull of the runs. The cells are src/predictor/subdivision.cpp.

#include <lpvbox/errors.hpp>
#include <lpvbox/predictor/naive_predictor.hpp>
#include <lpvbox/predictor/subdivision.hpp>

#include "prediction_detail.hpp"
#include "predictor/count_text.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace lpvbox::detail {

void predict_subdivision(const LpvSystem& system, const PredictionOptions& options,
                         Eigen::Index steps, Prediction& p) {
  const int split = options.split;
  if (split < 1) {
    throw InputError("PredictionOptions::split: expected an integer >= 1, got " +
                     std::to_string(split));
  }
  const Eigen::Index n = system.state_dimension();
  const Eigen::VectorXd& centre = system.center();
  // As predict() does for naive: the predictor runs on x - x_c (rounded outward, guaranteed).
  const bool outward = options.integrator == IntegratorKind::guaranteed;
  const Box shifted = detail::shifted_initial_box(system, outward);
  const Eigen::VectorXd& lo = shifted.lower;
  const Eigen::VectorXd& hi = shifted.upper;

  // Guard the cost before building anything: runs = cells x split^(uncertain states).
  const double cells = ParameterSubdivision::cell_count(system.dynamics(), split);
  std::vector<Eigen::Index> states;  // the uncertain initial states (lower < upper)
  for (Eigen::Index i = 0; i < n; ++i)
    if (lo(i) < hi(i)) states.push_back(i);
  const double runs = cells * std::pow(static_cast<double>(split), static_cast<double>(states.size()));
  if (runs > max_subdivision_runs) {
    const Eigen::Index params = ParameterSubdivision::cell_dimension(system.dynamics());
    throw InputError(
        "PredictionOptions::split: expected at most " + count_text(max_subdivision_runs) +
        " naive-predictor runs (cells of the parameter set x split^(uncertain initial states)), "
        "got " +
        count_text(runs) + " = " + count_text(cells) + " x " + std::to_string(split) + "^" +
        std::to_string(states.size()) + " for split " + std::to_string(split) + " with " +
        std::to_string(params) + " uncertain parameter coordinates and " +
        std::to_string(states.size()) +
        " uncertain initial states; lower PredictionOptions::split (the cost grows like "
        "split^(parameters + states)) or use PredictionOptions::method novel");
  }

  std::vector<std::vector<double>> state_breaks;
  state_breaks.reserve(states.size());
  for (const Eigen::Index i : states) state_breaks.push_back(subdivision_breakpoints(lo(i), hi(i), split));

  ParameterSubdivision subdivision(system.dynamics(), split);
  ParameterCell cell;
  Box box(lo, hi);  // the current sub-box; the certain states keep their value
  std::vector<int> digits(states.size());
  bool first_run = true;
  while (subdivision.next(cell)) {
    const NaivePredictor predictor(cell.hull, system.B(), system.input());
    std::fill(digits.begin(), digits.end(), 0);
    for (bool more = true; more;) {
      for (std::size_t j = 0; j < states.size(); ++j) {
        const auto k = static_cast<std::size_t>(digits[j]);
        box.lower(states[j]) = state_breaks[j][k];
        box.upper(states[j]) = state_breaks[j][k + 1];
      }
      // A fresh integrator per run (a few vectors of size n; the steps allocate nothing). An
      // integrator keeps state from one step to the next: GuaranteedIntegrator binds to the
      // predictor's address (a predictor rebuilt in the same storage would look known) and
      // seeds each step's tube with how far the previous step's tube reached, so a run after a
      // diverged one would start from a huge guess and give looser bounds. Fresh, every run is
      // the run predict() makes for that cell (split = 1 is the naive method bit for bit).
      const auto integrator = make_integrator(options.integrator, n);
      Trajectory run = integrate(predictor, *integrator, box, p.dt, steps);
      if (first_run) {
        p.lower = std::move(run.lower);
        p.upper = std::move(run.upper);
        p.tube_lower = std::move(run.tube_lower);
        p.tube_upper = std::move(run.tube_upper);
        first_run = false;
      } else {
        // The hull of the runs (coefficient-wise, in place).
        p.lower = p.lower.cwiseMin(run.lower);
        p.upper = p.upper.cwiseMax(run.upper);
        LPVBOX_DEMAND(p.tube_lower.has_value() == run.tube_lower.has_value());
        if (run.tube_lower) {
          *p.tube_lower = p.tube_lower->cwiseMin(*run.tube_lower);
          *p.tube_upper = p.tube_upper->cwiseMax(*run.tube_upper);
        }
      }
      // Next sub-box of the initial box: odometer in base split.
      more = false;
      for (auto& digit : digits) {
        if (++digit < split) {
          more = true;
          break;
        }
        digit = 0;
      }
    }
  }
  LPVBOX_DEMAND(!first_run);

  detail::add_centre(p.lower, p.upper, centre, outward);
  if (p.tube_lower) detail::add_centre(*p.tube_lower, *p.tube_upper, centre, outward);
  if (!p.lower.allFinite() || !p.upper.allFinite()) {
    throw NumericalError(
        "the bounds overflowed to infinity (the subdivision method runs the naive predictor, "
        "which diverges); shorten PredictionOptions::horizon or use PredictionOptions::method "
        "novel");
  }
}

}  // namespace lpvbox::detail
