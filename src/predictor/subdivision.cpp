// Cells of the parameter set for the subdivision method: the hulls of A over the sub-simplices,
// sub-boxes of the affine parameters or sub-boxes of the interval entries, and the breakpoints
// that cut a range into pieces. include/lpvbox/predictor/subdivision.hpp has the cells' math;
// the method itself (the naive predictor run on every cell) is src/prediction_subdivision.cpp.

#include <lpvbox/errors.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/predictor/subdivision.hpp>

#include "count_text.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace lpvbox {
namespace {

void require_split(int split) {
  if (split < 1) throw InputError("split: expected an integer >= 1, got " + std::to_string(split));
}

}  // namespace

std::vector<double> subdivision_breakpoints(double lo, double hi, int split) {
  require_split(split);
  LPVBOX_DEMAND(lo <= hi);
  std::vector<double> beta(static_cast<std::size_t>(split) + 1);
  const double width = hi - lo;
  beta.front() = lo;
  for (int j = 1; j < split; ++j) {
    // Rounded; the clamps keep the sequence monotone inside [lo, hi], which is all the cover
    // needs (consecutive pieces share beta_j).
    const double b = lo + width * static_cast<double>(j) / static_cast<double>(split);
    beta[static_cast<std::size_t>(j)] = std::clamp(b, beta[static_cast<std::size_t>(j) - 1], hi);
  }
  beta.back() = hi;
  return beta;
}

Eigen::Index ParameterSubdivision::cell_dimension(const UncertainDynamics& dynamics) {
  if (dynamics.form() == DynamicsForm::interval) {
    const IntervalMatrix& hull = dynamics.hull();
    return (hull.lower.array() < hull.upper.array()).count();
  }
  return static_cast<Eigen::Index>(dynamics.vertices().size()) - 1;
}

double ParameterSubdivision::cell_count(const UncertainDynamics& dynamics, int split) {
  require_split(split);
  const Eigen::Index d = cell_dimension(dynamics);
  if (dynamics.form() == DynamicsForm::interval) {
    return std::pow(static_cast<double>(split), static_cast<double>(d));
  }
  // binom(s - 1 + d, d) = prod_{j=1..d} (s - 1 + j) / j; every partial product is the integer
  // binom(s - 1 + j, j), exact in double below 2^53. Stop once it is far above any cap.
  double count = 1.0;
  for (Eigen::Index j = 1; j <= d && count < 1e30; ++j) {
    count = count * static_cast<double>(split - 1 + j) / static_cast<double>(j);
  }
  return count;
}

ParameterSubdivision::ParameterSubdivision(const UncertainDynamics& dynamics, int split)
    : interval_form_(dynamics.form() == DynamicsForm::interval),
      split_(split),
      n_(dynamics.dimension()),
      dimension_(cell_dimension(dynamics)),
      count_(cell_count(dynamics, split)) {
  if (count_ > max_subdivision_runs) {
    throw InputError("split: expected at most " + detail::count_text(max_subdivision_runs) +
                     " cells of the parameter set, got " + detail::count_text(count_) +
                     " for split " + std::to_string(split) + " over " + std::to_string(dimension_) +
                     " uncertain coordinates (lower the split)");
  }
  k_.assign(static_cast<std::size_t>(dimension_), 0);
  box_ = dynamics.hull();
  if (interval_form_) {
    for (Eigen::Index c = 0; c < n_; ++c)
      for (Eigen::Index r = 0; r < n_; ++r)
        if (box_.lower(r, c) < box_.upper(r, c)) {
          entries_.emplace_back(r, c);
          breaks_.push_back(subdivision_breakpoints(box_.lower(r, c), box_.upper(r, c), split));
        }
    LPVBOX_DEMAND(static_cast<Eigen::Index>(entries_.size()) == dimension_);
    return;
  }
  // Since sum_i lambda_i = 1, A(lambda) = sum_i lambda_i V_i with V_i = A0 + Delta A_i, the
  // same sums as UncertainDynamics::hull() (so that split = 1 reproduces it exactly).
  const auto& vertices = dynamics.vertices();
  const int N = static_cast<int>(vertices.size());
  V_.reserve(vertices.size());
  for (const auto& vertex : vertices) V_.push_back(dynamics.A0() + vertex);
  multiplicity_.assign(vertices.size(), 0);
  // The knapsack order of each entry does not depend on the cell: sort once.
  rising_.resize(static_cast<std::size_t>(n_ * n_));
  falling_.resize(static_cast<std::size_t>(n_ * n_));
  for (Eigen::Index c = 0; c < n_; ++c)
    for (Eigen::Index r = 0; r < n_; ++r) {
      const std::size_t e = static_cast<std::size_t>(r + c * n_);
      const double last = V_.back()(r, c);
      for (int i = 0; i + 1 < N; ++i) {
        const double v = V_[static_cast<std::size_t>(i)](r, c);
        // Exact comparisons: v_i - v_N > 0 iff v_i > v_N, no rounding in the choice.
        if (v > last) rising_[e].push_back(i);
        if (v < last) falling_[e].push_back(i);
      }
      const auto value = [&](int i) { return V_[static_cast<std::size_t>(i)](r, c); };
      std::stable_sort(rising_[e].begin(), rising_[e].end(),
                       [&](int a, int b) { return value(a) > value(b); });
      std::stable_sort(falling_[e].begin(), falling_[e].end(),
                       [&](int a, int b) { return value(a) < value(b); });
    }
}

bool ParameterSubdivision::advance() {
  if (interval_form_) {  // odometer in base s
    for (auto& digit : k_) {
      if (++digit < split_) return true;
      digit = 0;
    }
    return false;
  }
  // Odometer over k >= 0 with sum_i k_i <= s - 1.
  for (auto& digit : k_) {
    if (k_sum_ + 1 <= split_ - 1) {
      ++digit;
      ++k_sum_;
      return true;
    }
    k_sum_ -= digit;
    digit = 0;
  }
  return false;
}

bool ParameterSubdivision::next(ParameterCell& cell) {
  if (!started_) {
    std::fill(k_.begin(), k_.end(), 0);
    k_sum_ = 0;
    started_ = true;
    done_ = false;
  } else if (done_ || !advance()) {
    done_ = true;
    return false;
  }
  cell.index.resize(k_.size());
  std::copy(k_.begin(), k_.end(), cell.index.begin());
  cell.hull.lower.resize(n_, n_);
  cell.hull.upper.resize(n_, n_);
  if (interval_form_) {
    interval_hull(cell.hull);
  } else {
    polytope_hull(cell.hull);
  }
  return true;
}

void ParameterSubdivision::interval_hull(IntervalMatrix& hull) const {
  hull.lower = box_.lower;
  hull.upper = box_.upper;
  for (std::size_t j = 0; j < entries_.size(); ++j) {
    const auto [r, c] = entries_[j];
    const auto k = static_cast<std::size_t>(k_[j]);
    hull.lower(r, c) = breaks_[j][k];
    hull.upper(r, c) = breaks_[j][k + 1];
  }
}

void ParameterSubdivision::polytope_hull(IntervalMatrix& hull) const {
  const int N = static_cast<int>(V_.size());
  const int budget = split_ - k_sum_;  // >= 1: steps of 1/s left for lambda_N
  const double s = static_cast<double>(split_);
  // (1/s) sum_i m_i v_i, or a bound of it in direction `sign` (+1 upper, -1 lower) when rounded.
  const auto vertex_value = [&](Eigen::Index r, Eigen::Index c, double sign) {
    double sum = 0.0, magnitude = 0.0, first = 0.0;
    bool have = false, single = true;
    for (int i = 0; i < N; ++i) {
      const int m = multiplicity_[static_cast<std::size_t>(i)];
      if (m == 0) continue;
      const double v = V_[static_cast<std::size_t>(i)](r, c);
      if (!have) {
        first = v;
        have = true;
      } else if (v != first) {
        single = false;
      }
      sum += static_cast<double>(m) * v;
      magnitude += static_cast<double>(m) * std::abs(v);
    }
    LPVBOX_DEMAND(have);
    if (single) return first;  // the exact vertex value (the multiplicities add up to s)
    // N products, N - 1 sums and one division (rounding.hpp): outward by gamma(N + 1).
    const double value = sum / s;
    const double margin = rounding::gamma(N + 1) * (magnitude / s) + rounding::underflow(N + 1);
    return sign > 0 ? rounding::up(value + margin) : rounding::down(value - margin);
  };
  for (Eigen::Index c = 0; c < n_; ++c)
    for (Eigen::Index r = 0; r < n_; ++r) {
      const std::size_t e = static_cast<std::size_t>(r + c * n_);
      for (int pass = 0; pass < 2; ++pass) {
        // Start at lambda_i = k_i / s (i < N), lambda_N = budget / s, then move up to `budget`
        // steps of 1/s from lambda_N to the best vertices (fractional knapsack, exact here).
        for (int i = 0; i + 1 < N; ++i) {
          multiplicity_[static_cast<std::size_t>(i)] = k_[static_cast<std::size_t>(i)];
        }
        multiplicity_.back() = budget;
        const std::vector<int>& order = pass == 0 ? rising_[e] : falling_[e];
        const std::size_t moves = std::min(order.size(), static_cast<std::size_t>(budget));
        for (std::size_t j = 0; j < moves; ++j) {
          ++multiplicity_[static_cast<std::size_t>(order[j])];
          --multiplicity_.back();
        }
        // Clipped to the whole set's hull, a valid bound too: a cell's hull never pokes out of
        // it through the rounding margin (so refining never loosens a bound).
        if (pass == 0) {
          hull.upper(r, c) = std::min(vertex_value(r, c, +1.0), box_.upper(r, c));
        } else {
          hull.lower(r, c) = std::max(vertex_value(r, c, -1.0), box_.lower(r, c));
        }
      }
    }
}

}  // namespace lpvbox
