#include <lpvbox/errors.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/model/input_bounds.hpp>

#include "shared_enclosures.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace lpvbox {
namespace {

/// `where` names the sample in messages (built only for one).
template <typename Lower, typename Upper, typename Where>
void check_sample(const Eigen::MatrixBase<Lower>& lower, const Eigen::MatrixBase<Upper>& upper,
                  Eigen::Index m, const Where& where_of) {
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

/// The checks on the times, in the order of the messages of both overloads.
void check_times(const std::vector<double>& times, std::size_t lower_count,
                 std::size_t upper_count) {
  if (times.empty()) throw InputError("input.t: expected at least one sample, got none");
  if (lower_count != times.size() || upper_count != times.size()) {
    throw InputError("input: expected as many lower and upper samples as times (" +
                     std::to_string(times.size()) + "), got " + std::to_string(lower_count) +
                     " and " + std::to_string(upper_count));
  }
  if (times.front() != 0.0) {
    throw InputError("input.t[0]: expected 0, got " + std::to_string(times.front()));
  }
}

void check_time(const std::vector<double>& times, std::size_t k) {
  if (!std::isfinite(times[k]) || (k > 0 && !(times[k] > times[k - 1]))) {
    throw InputError("input.t[" + std::to_string(k) +
                     "]: expected finite times strictly increasing, got " +
                     std::to_string(times[k]));
  }
}

}  // namespace

InputBounds InputBounds::zero(Eigen::Index m) {
  return constant(Eigen::VectorXd::Zero(m), Eigen::VectorXd::Zero(m));
}

InputBounds InputBounds::constant(Eigen::VectorXd lower, Eigen::VectorXd upper) {
  return piecewise_linear_columns({0.0}, Eigen::MatrixXd(std::move(lower)),
                                  Eigen::MatrixXd(std::move(upper)));
}

InputBounds InputBounds::piecewise_linear(std::vector<double> times,
                                          std::vector<Eigen::VectorXd> lower,
                                          std::vector<Eigen::VectorXd> upper) {
  check_times(times, lower.size(), upper.size());
  const Eigen::Index m = lower.front().size();
  for (std::size_t k = 0; k < times.size(); ++k) {
    check_time(times, k);
    check_sample(lower[k], upper[k], m, [k] { return "input[" + std::to_string(k) + "]"; });
  }
  const auto count = static_cast<Eigen::Index>(times.size());
  Eigen::MatrixXd lower_samples(m, count), upper_samples(m, count);
  for (Eigen::Index k = 0; k < count; ++k) {
    lower_samples.col(k) = lower[static_cast<std::size_t>(k)];
    upper_samples.col(k) = upper[static_cast<std::size_t>(k)];
  }
  InputBounds b;
  b.samples_ = std::make_shared<const Samples>(
      Samples{std::move(times), std::move(lower_samples), std::move(upper_samples)});
  return b;
}

InputBounds InputBounds::piecewise_linear_columns(std::vector<double> times, Eigen::MatrixXd lower,
                                                  Eigen::MatrixXd upper) {
  check_times(times, static_cast<std::size_t>(lower.cols()),
              static_cast<std::size_t>(upper.cols()));
  const Eigen::Index m = lower.rows();
  // Every sample checked at once (the highway's inputs: one per step); one by one, in the
  // times' order, only to name the first bad one.
  const bool samples_ok = upper.rows() == m && lower.allFinite() && upper.allFinite() &&
                          (lower.array() <= upper.array()).all();
  for (std::size_t k = 0; k < times.size(); ++k) {
    check_time(times, k);
    if (samples_ok) continue;
    const auto c = static_cast<Eigen::Index>(k);
    check_sample(lower.col(c), upper.col(c), m, [k] { return "input[" + std::to_string(k) + "]"; });
  }
  InputBounds b;
  b.samples_ = std::make_shared<const Samples>(Samples{std::move(times), std::move(lower), std::move(upper)});
  return b;
}

void InputBounds::evaluate(double t, Eigen::Ref<Eigen::VectorXd> lower,
                           Eigen::Ref<Eigen::VectorXd> upper) const {
  const std::vector<double>& times = samples_->times;
  const Eigen::MatrixXd& lower_samples = samples_->lower;
  const Eigen::MatrixXd& upper_samples = samples_->upper;
  const auto last = static_cast<Eigen::Index>(times.size()) - 1;
  if (times.size() == 1 || t <= times.front()) {
    lower = lower_samples.col(0);
    upper = upper_samples.col(0);
    return;
  }
  if (t >= times.back()) {
    lower = lower_samples.col(last);
    upper = upper_samples.col(last);
    return;
  }
  // First sample strictly after t; t lies in [times[k-1], times[k]).
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const auto k = static_cast<std::size_t>(it - times.begin());
  const double w = (t - times[k - 1]) / (times[k] - times[k - 1]);
  const auto c = static_cast<Eigen::Index>(k);
  lower = (1.0 - w) * lower_samples.col(c - 1) + w * lower_samples.col(c);
  upper = (1.0 - w) * upper_samples.col(c - 1) + w * upper_samples.col(c);
}

void InputBounds::enclose(double t0, double t1, Eigen::Ref<Eigen::VectorXd> lower,
                          Eigen::Ref<Eigen::VectorXd> upper) const {
  LPVBOX_DEMAND(t0 <= t1);
  if (memo_ == nullptr) return enclose_samples(t0, t1, lower, upper);
  detail::EnclosureMemo& memo = *memo_;
  if (!(memo.t0 == t0 && memo.t1 == t1)) {
    enclose_samples(t0, t1, memo.lower, memo.upper);
    memo.t0 = t0;
    memo.t1 = t1;
  }
  lower = memo.lower;
  upper = memo.upper;
}

void InputBounds::enclose_samples(double t0, double t1, Eigen::Ref<Eigen::VectorXd> lower,
                                  Eigen::Ref<Eigen::VectorXd> upper) const {
  const std::vector<double>& times = samples_->times;
  const Eigen::MatrixXd& lower_samples = samples_->lower;
  const Eigen::MatrixXd& upper_samples = samples_->upper;
  if (times.size() == 1) {
    lower = lower_samples.col(0);
    upper = upper_samples.col(0);
    return;
  }
  // The bounds are linear between samples: the extremes over [t0, t1] are at t0, t1 or at a
  // sample inside. An interpolated value is within 8u (|a| + |b|) of the exact one (a, b the
  // samples around it) and never outside [min(a, b), max(a, b)].
  // Where t falls (before the first sample, after the last, or in [t_{k-1}, t_k) with weight w),
  // found once per end for every component.
  const auto count = static_cast<Eigen::Index>(times.size());
  struct Where {
    int side = 0;        // -1 before the first sample, 1 after the last, 0 inside
    Eigen::Index k = 0;  // inside: the first sample after t
    double w = 0.0;
  };
  const auto where = [&times](double t) {
    Where at;
    if (t <= times.front()) {
      at.side = -1;
    } else if (t >= times.back()) {
      at.side = 1;
    } else {
      // std::upper_bound's answer (the first sample after t), tried first where evenly spaced
      // samples would put it (the highway's inputs are sampled on the step grid).
      const std::size_t last = times.size() - 1;
      const double position =
          (t - times.front()) / (times.back() - times.front()) * static_cast<double>(last);
      std::size_t k =
          std::min(last, std::max<std::size_t>(1, static_cast<std::size_t>(position) + 1));
      if (!(times[k - 1] <= t && t < times[k])) {
        k = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) -
                                     times.begin());
      }
      at.k = static_cast<Eigen::Index>(k);
      at.w = (t - times[k - 1]) / (times[k] - times[k - 1]);
    }
    return at;
  };
  const auto value_at = [count](const Where& at, const Eigen::MatrixXd& samples, Eigen::Index i,
                                bool lower_side) {
    if (at.side < 0) return samples(i, 0);
    if (at.side > 0) return samples(i, count - 1);
    const double a = samples(i, at.k - 1), b = samples(i, at.k);
    const double v = (1.0 - at.w) * a + at.w * b;
    const double pad = 8.0 * rounding::unit * (std::abs(a) + std::abs(b)) + rounding::underflow(4);
    return lower_side ? std::max(v - pad, std::min(a, b)) : std::min(v + pad, std::max(a, b));
  };
  const Where at0 = where(t0), at1 = where(t1);
  // The first sample after t0 (std::upper_bound), from where t0 falls.
  const Eigen::Index first_inside = at0.side < 0   ? (t0 < times.front() ? 0 : 1)
                                    : at0.side > 0 ? count
                                                   : at0.k;
  if (lower.size() == 2 && lower_samples.rows() == 2) {
    // The loop below for both components at once (the longitudinal model's input): component i
    // in lane i, each lane the same operations (Eigen's min/max are std::min/std::max).
    using Pair = Eigen::Array2d;
    const auto column = [](const Eigen::MatrixXd& samples, Eigen::Index k) {
      return Eigen::Map<const Pair>(samples.data() + 2 * k);
    };
    const auto pair_at = [&](const Where& at, const Eigen::MatrixXd& samples,
                             bool lower_side) -> Pair {
      if (at.side < 0) return column(samples, 0);
      if (at.side > 0) return column(samples, count - 1);
      const Pair a = column(samples, at.k - 1), b = column(samples, at.k);
      const Pair v = (1.0 - at.w) * a + at.w * b;
      const Pair pad = 8.0 * rounding::unit * (a.abs() + b.abs()) + rounding::underflow(4);
      return lower_side ? Pair((v - pad).max(a.min(b))) : Pair((v + pad).min(a.max(b)));
    };
    Pair lo = pair_at(at0, lower_samples, true).min(pair_at(at1, lower_samples, true));
    Pair hi = pair_at(at0, upper_samples, false).max(pair_at(at1, upper_samples, false));
    for (Eigen::Index k = first_inside; k < count && times[static_cast<std::size_t>(k)] < t1; ++k) {
      lo = lo.min(column(lower_samples, k));
      hi = hi.max(column(upper_samples, k));
    }
    lower(0) = lo(0);
    lower(1) = lo(1);
    upper(0) = hi(0);
    upper(1) = hi(1);
    return;
  }
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    double lo = std::min(value_at(at0, lower_samples, i, true), value_at(at1, lower_samples, i, true));
    double hi = std::max(value_at(at0, upper_samples, i, false), value_at(at1, upper_samples, i, false));
    for (Eigen::Index k = first_inside; k < count && times[static_cast<std::size_t>(k)] < t1; ++k) {
      lo = std::min(lo, lower_samples(i, k));
      hi = std::max(hi, upper_samples(i, k));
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
