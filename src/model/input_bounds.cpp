#include <lpvbox/errors.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/model/input_bounds.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace lpvbox {
namespace {

void check_sample(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, Eigen::Index m,
                  const std::string& where) {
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
    check_sample(lower[k], upper[k], lower.front().size(), "input[" + std::to_string(k) + "]");
  }
  InputBounds b;
  b.times_ = std::move(times);
  b.lower_ = std::move(lower);
  b.upper_ = std::move(upper);
  return b;
}

void InputBounds::evaluate(double t, Eigen::Ref<Eigen::VectorXd> lower,
                           Eigen::Ref<Eigen::VectorXd> upper) const {
  if (times_.size() == 1 || t <= times_.front()) {
    lower = lower_.front();
    upper = upper_.front();
    return;
  }
  if (t >= times_.back()) {
    lower = lower_.back();
    upper = upper_.back();
    return;
  }
  // First sample strictly after t; t lies in [times_[k-1], times_[k]).
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const auto k = static_cast<std::size_t>(it - times_.begin());
  const double w = (t - times_[k - 1]) / (times_[k] - times_[k - 1]);
  lower = (1.0 - w) * lower_[k - 1] + w * lower_[k];
  upper = (1.0 - w) * upper_[k - 1] + w * upper_[k];
}

void InputBounds::enclose(double t0, double t1, Eigen::Ref<Eigen::VectorXd> lower,
                          Eigen::Ref<Eigen::VectorXd> upper) const {
  LPVBOX_DEMAND(t0 <= t1);
  if (times_.size() == 1) {
    lower = lower_.front();
    upper = upper_.front();
    return;
  }
  // The bounds are linear between samples: the extremes over [t0, t1] are at t0, t1 or at a
  // sample inside. An interpolated value is within 8u (|a| + |b|) of the exact one (a, b the
  // samples around it) and never outside [min(a, b), max(a, b)].
  const auto value_at = [this](double t, Eigen::Index i, bool lower_side) {
    const auto& samples = lower_side ? lower_ : upper_;
    if (t <= times_.front()) return samples.front()(i);
    if (t >= times_.back()) return samples.back()(i);
    const auto it = std::upper_bound(times_.begin(), times_.end(), t);
    const auto k = static_cast<std::size_t>(it - times_.begin());
    const double a = samples[k - 1](i), b = samples[k](i);
    const double w = (t - times_[k - 1]) / (times_[k] - times_[k - 1]);
    const double v = (1.0 - w) * a + w * b;
    const double pad = 8.0 * rounding::unit * (std::abs(a) + std::abs(b)) + rounding::underflow(4);
    return lower_side ? std::max(v - pad, std::min(a, b)) : std::min(v + pad, std::max(a, b));
  };
  const auto first_inside = std::upper_bound(times_.begin(), times_.end(), t0);
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    double lo = std::min(value_at(t0, i, true), value_at(t1, i, true));
    double hi = std::max(value_at(t0, i, false), value_at(t1, i, false));
    for (auto it = first_inside; it != times_.end() && *it < t1; ++it) {
      const auto k = static_cast<std::size_t>(it - times_.begin());
      lo = std::min(lo, lower_[k](i));
      hi = std::max(hi, upper_[k](i));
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
