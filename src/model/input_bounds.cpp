#include <lpvbox/errors.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/model/input_bounds.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace lpvbox {
namespace {

/// `where` names the sample in messages (built only for one).
template <typename Where>
void check_sample(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, Eigen::Index m,
                  const Where& where_of) {
  if (lower.size() == m && upper.size() == m && lower.allFinite() && upper.allFinite() &&
      (lower.array() <= upper.array()).all()) {
    return;
  }
  const std::string where = where_of();
  if (lower.size() != m || upper.size() != m) {
    throw InputError(where + ": expected " + std::to_string(m) + " bounds, got " +
                     std::to_string(lower.size()) + " lower and " + std::to_string(upper.size()) +
                     " upper");
  }
  if (!lower.allFinite() || !upper.allFinite()) {
    throw InputError(where + ": expected finite numbers, got NaN or infinity");
  }
  for (Eigen::Index i = 0; i < m; ++i) {
    if (lower(i) > upper(i)) {
      throw InputError(where + "[" + std::to_string(i) + "]: expected lower <= upper, got " +
                       std::to_string(lower(i)) + " > " + std::to_string(upper(i)));
    }
  }
}

}  // namespace

InputBounds InputBounds::zero(Eigen::Index m) {
  return constant(Eigen::VectorXd::Zero(m), Eigen::VectorXd::Zero(m));
}

InputBounds InputBounds::constant(Eigen::VectorXd lower, Eigen::VectorXd upper) {
  return piecewise_linear({0.0}, {std::move(lower)}, {std::move(upper)});
}

InputBounds InputBounds::piecewise_linear(std::vector<double> times,
                                          std::vector<Eigen::VectorXd> lower,
                                          std::vector<Eigen::VectorXd> upper) {
  if (times.empty()) throw InputError("input.t: expected at least one sample, got none");
  if (lower.size() != times.size() || upper.size() != times.size()) {
    throw InputError("input: expected as many lower and upper samples as times (" +
                     std::to_string(times.size()) + "), got " + std::to_string(lower.size()) +
                     " and " + std::to_string(upper.size()));
  }
  if (times.front() != 0.0) {
    throw InputError("input.t[0]: expected 0, got " + std::to_string(times.front()));
  }
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k]) || (k > 0 && !(times[k] > times[k - 1]))) {
      throw InputError("input.t[" + std::to_string(k) +
                       "]: expected finite times strictly increasing, got " +
                       std::to_string(times[k]));
    }
    check_sample(lower[k], upper[k], lower.front().size(), [k] { return "input[" + std::to_string(k) + "]"; });
  }
  InputBounds b;
  b.samples_ = std::make_shared<const Samples>(Samples{std::move(times), std::move(lower), std::move(upper)});
  return b;
}

void InputBounds::evaluate(double t, Eigen::Ref<Eigen::VectorXd> lower,
                           Eigen::Ref<Eigen::VectorXd> upper) const {
  const std::vector<double>& times = samples_->times;
  const std::vector<Eigen::VectorXd>& lower_samples = samples_->lower;
  const std::vector<Eigen::VectorXd>& upper_samples = samples_->upper;
  if (times.size() == 1 || t <= times.front()) {
    lower = lower_samples.front();
    upper = upper_samples.front();
    return;
  }
  if (t >= times.back()) {
    lower = lower_samples.back();
    upper = upper_samples.back();
    return;
  }
  // First sample strictly after t; t lies in [times[k-1], times[k]).
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const auto k = static_cast<std::size_t>(it - times.begin());
  const double w = (t - times[k - 1]) / (times[k] - times[k - 1]);
  lower = (1.0 - w) * lower_samples[k - 1] + w * lower_samples[k];
  upper = (1.0 - w) * upper_samples[k - 1] + w * upper_samples[k];
}

void InputBounds::enclose(double t0, double t1, Eigen::Ref<Eigen::VectorXd> lower,
                          Eigen::Ref<Eigen::VectorXd> upper) const {
  LPVBOX_DEMAND(t0 <= t1);
  const std::vector<double>& times = samples_->times;
  const std::vector<Eigen::VectorXd>& lower_samples = samples_->lower;
  const std::vector<Eigen::VectorXd>& upper_samples = samples_->upper;
  if (times.size() == 1) {
    lower = lower_samples.front();
    upper = upper_samples.front();
    return;
  }
  // The bounds are linear between samples: the extremes over [t0, t1] are at t0, t1 or at a
  // sample inside. An interpolated value is within 8u (|a| + |b|) of the exact one (a, b the
  // samples around it) and never outside [min(a, b), max(a, b)].
  // Where t falls (before the first sample, after the last, or in [t_{k-1}, t_k) with weight w),
  // found once per end for every component.
  struct Where {
    int side = 0;  // -1 before the first sample, 1 after the last, 0 inside
    std::size_t k = 0;
    double w = 0.0;
  };
  const auto where = [&times](double t) {
    Where at;
    if (t <= times.front()) {
      at.side = -1;
    } else if (t >= times.back()) {
      at.side = 1;
    } else {
      const auto it = std::upper_bound(times.begin(), times.end(), t);
      at.k = static_cast<std::size_t>(it - times.begin());
      at.w = (t - times[at.k - 1]) / (times[at.k] - times[at.k - 1]);
    }
    return at;
  };
  const auto value_at = [](const Where& at, const std::vector<Eigen::VectorXd>& samples, Eigen::Index i,
                           bool lower_side) {
    if (at.side < 0) return samples.front()(i);
    if (at.side > 0) return samples.back()(i);
    const double a = samples[at.k - 1](i), b = samples[at.k](i);
    const double v = (1.0 - at.w) * a + at.w * b;
    const double pad = 8.0 * rounding::unit * (std::abs(a) + std::abs(b)) + rounding::underflow(4);
    return lower_side ? std::max(v - pad, std::min(a, b)) : std::min(v + pad, std::max(a, b));
  };
  const Where at0 = where(t0), at1 = where(t1);
  const auto first_inside = std::upper_bound(times.begin(), times.end(), t0);
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    double lo = std::min(value_at(at0, lower_samples, i, true), value_at(at1, lower_samples, i, true));
    double hi = std::max(value_at(at0, upper_samples, i, false), value_at(at1, upper_samples, i, false));
    for (auto it = first_inside; it != times.end() && *it < t1; ++it) {
      const auto k = static_cast<std::size_t>(it - times.begin());
      lo = std::min(lo, lower_samples[k](i));
      hi = std::max(hi, upper_samples[k](i));
    }
    lower(i) = lo;
    upper(i) = hi;
  }
}

Box InputBounds::at(double t) const {
  Box b{Eigen::VectorXd(dimension()), Eigen::VectorXd(dimension())};
  evaluate(t, b.lower, b.upper);
  return b;
}

}  // namespace lpvbox
