#include <lpvbox/errors.hpp>
#include <lpvbox/validation/exact_trajectory.hpp>

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cstddef>

namespace lpvbox::validation {
namespace {

/// The value at `t` and the slope of the input on the sample segment `segment` of the bounds,
/// for the weights w: d(t + s) = value + slope s while t + s stays on the segment.
void input_on_segment(const InputBounds& bounds, std::size_t segment, double t,
                      const Eigen::VectorXd& weight, Eigen::VectorXd& value,
                      Eigen::VectorXd& slope) {
  const auto& times = bounds.times();
  const auto& lower = bounds.lower_samples();
  const auto& upper = bounds.upper_samples();
  const Eigen::ArrayXd w = weight.array();
  if (segment + 1 >= times.size()) {  // held constant after the last sample
    value =
        ((1.0 - w) * lower.col(lower.cols() - 1).array() + w * upper.col(upper.cols() - 1).array())
            .matrix();
    slope.setZero(value.size());
    return;
  }
  const double length = times[segment + 1] - times[segment];
  const auto s = static_cast<Eigen::Index>(segment);
  const Eigen::ArrayXd lower_slope = (lower.col(s + 1) - lower.col(s)).array() / length;
  const Eigen::ArrayXd upper_slope = (upper.col(s + 1) - upper.col(s)).array() / length;
  const double offset = t - times[segment];
  value = ((1.0 - w) * (lower.col(s).array() + lower_slope * offset) +
           w * (upper.col(s).array() + upper_slope * offset))
              .matrix();
  slope = ((1.0 - w) * lower_slope + w * upper_slope).matrix();
}

}  // namespace

namespace {

/// The step of exact_affine_input_step on an augmented matrix of type `Augmented`: a matrix
/// with a compile-time maximum size keeps the exponential off the heap for small n, which is
/// most of the cost of a validation (one exponential per piece).
template <typename Augmented>
void affine_input_step_in_place(const Eigen::MatrixXd& A, const Eigen::VectorXd& Bd0,
                                const Eigen::VectorXd& Bd1, double h, Eigen::VectorXd& y) {
  const Eigen::Index n = A.rows();
  // z = (y, 1, t - a): the constant and the ramp of the input become states, so one
  // exponential solves the affine-input problem exactly.
  Augmented augmented = Augmented::Zero(n + 2, n + 2);
  augmented.topLeftCorner(n, n) = A * h;
  augmented.col(n).head(n) = Bd0 * h;
  augmented.col(n + 1).head(n) = Bd1 * h;
  augmented(n + 1, n) = h;
  const Augmented E = augmented.exp();
  // z(a) = (y, 1, 0): the third block of columns does not contribute.
  y = E.topLeftCorner(n, n) * y + E.col(n).head(n);
}

constexpr int max_fixed_augmented = 12;  // n <= 10 stays off the heap
using SmallAugmented = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                     max_fixed_augmented, max_fixed_augmented>;

void affine_input_step_in_place(const Eigen::MatrixXd& A, const Eigen::VectorXd& Bd0,
                                const Eigen::VectorXd& Bd1, double h, Eigen::VectorXd& y) {
  if (h == 0.0) return;
  if (A.rows() + 2 <= max_fixed_augmented) {
    affine_input_step_in_place<SmallAugmented>(A, Bd0, Bd1, h, y);
  } else {
    affine_input_step_in_place<Eigen::MatrixXd>(A, Bd0, Bd1, h, y);
  }
}

}  // namespace

Eigen::VectorXd exact_affine_input_step(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                        const Eigen::VectorXd& y_a, const Eigen::VectorXd& d0,
                                        const Eigen::VectorXd& d1, double h) {
  const Eigen::Index n = A.rows();
  LPVBOX_DEMAND(A.cols() == n && B.rows() == n && y_a.size() == n);
  LPVBOX_DEMAND(d0.size() == B.cols() && d1.size() == B.cols());
  LPVBOX_DEMAND(h >= 0.0);
  Eigen::VectorXd y = y_a;
  affine_input_step_in_place(A, B * d0, B * d1, h, y);
  return y;
}

TimeSeries exact_trajectory(const LpvSystem& system, const SwitchingScenario& scenario,
                            const Eigen::VectorXd& x0, const std::vector<double>& times) {
  const Eigen::Index n = system.state_dimension();
  const Eigen::Index m = system.input_dimension();
  LPVBOX_DEMAND(x0.size() == n);
  LPVBOX_DEMAND(scenario.modes.size() == scenario.switch_times.size() + 1);
  for (const Mode& mode : scenario.modes) {
    LPVBOX_DEMAND(mode.A.rows() == n && mode.A.cols() == n && mode.input_weight.size() == m);
  }
  for (std::size_t j = 0; j < scenario.switch_times.size(); ++j) {
    LPVBOX_DEMAND(scenario.switch_times[j] > (j == 0 ? 0.0 : scenario.switch_times[j - 1]));
  }
  LPVBOX_DEMAND(std::is_sorted(times.begin(), times.end()));
  LPVBOX_DEMAND(times.empty() || times.front() >= 0.0);

  const InputBounds& bounds = system.input();
  const auto& samples = bounds.times();
  const Eigen::VectorXd& center = system.center();

  TimeSeries out(static_cast<Eigen::Index>(times.size()), n);
  Eigen::VectorXd y = x0 - center;  // the system is linear in x - x_c
  Eigen::VectorXd d0(m), d1(m), Bd0(n), Bd1(n);
  double t = 0.0;
  std::size_t switches_passed = 0;  // the mode in force is modes[switches_passed]
  std::size_t segment = 0;          // samples[segment] <= t < samples[segment + 1]
  for (std::size_t r = 0; r < times.size(); ++r) {
    const double query = times[r];
    while (t < query) {
      // The next time where A or the slope of d may change, or the query itself.
      double end = query;
      if (switches_passed < scenario.switch_times.size()) {
        end = std::min(end, scenario.switch_times[switches_passed]);
      }
      if (segment + 1 < samples.size()) end = std::min(end, samples[segment + 1]);
      const Mode& mode = scenario.modes[switches_passed];
      input_on_segment(bounds, segment, t, mode.input_weight, d0, d1);
      Bd0.noalias() = system.B() * d0;
      Bd1.noalias() = system.B() * d1;
      affine_input_step_in_place(mode.A, Bd0, Bd1, end - t, y);
      t = end;
      while (switches_passed < scenario.switch_times.size() &&
             scenario.switch_times[switches_passed] <= t) {
        ++switches_passed;
      }
      while (segment + 1 < samples.size() && samples[segment + 1] <= t) ++segment;
    }
    out.row(static_cast<Eigen::Index>(r)) = (y + center).transpose();
  }
  return out;
}

}  // namespace lpvbox::validation
