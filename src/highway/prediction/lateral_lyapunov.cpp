#include <lpvbox/errors.hpp>
#include <lpvbox/highway/prediction/lateral_lyapunov.hpp>
#include <lpvbox/interval/rounding.hpp>

#include "rounded_intervals.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>

namespace lpvbox::highway {

using detail::add;
using detail::multiply;

namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

Bounds point(double x) { return {x, x}; }
Bounds negate(const Bounds& a) { return {-a[1], -a[0]}; }
/// multiply(point(a), point(b)): its four products are the one a b, rounded outward (the same
/// bits without the copies and the searches: thousands of these per prediction).
Bounds point_product(double a, double b) {
  const double p = a * b;
  return {rounding::down(p), rounding::up(p)};
}

/// The smallest generalised eigenvalue of (Q, P), P > 0, 2x2 symmetric: the root of
/// det(Q - l P) = 0. Only an estimate (certified_decay checks the result rigorously).
double smallest_generalised_eigenvalue(const Eigen::Matrix2d& Q, const Eigen::Matrix2d& P) {
  const double a = P(0, 0) * P(1, 1) - P(0, 1) * P(0, 1);
  const double b = -(Q(0, 0) * P(1, 1) + Q(1, 1) * P(0, 0) - 2.0 * Q(0, 1) * P(0, 1));
  const double c = Q(0, 0) * Q(1, 1) - Q(0, 1) * Q(0, 1);
  const double disc = std::max(b * b - 4.0 * a * c, 0.0);
  return (-b - std::sqrt(disc)) / (2.0 * a);
}

/// -(A^T P + P A) for A = [[0, 1], [-k, -c]].
Eigen::Matrix2d dissipation(const Eigen::Matrix2d& P, double k, double c) {
  Eigen::Matrix2d A;
  A << 0.0, 1.0, -k, -c;
  return -(A.transpose() * P + P * A);
}

/// The estimated decay rate of P over the four vertices (k, c).
double estimated_decay(const Eigen::Matrix2d& P, const Bounds& k, const Bounds& c) {
  double alpha = infinity;
  for (const double kv : k) {
    for (const double cv : c)
      alpha = std::min(alpha, smallest_generalised_eigenvalue(dissipation(P, kv, cv), P));
  }
  return alpha;
}

/// Whether A^T P + P A + alpha P <= 0 at the vertex (k, c), in outward-rounded interval
/// arithmetic: a symmetric 2x2 M is negative semidefinite iff M11 <= 0, M22 <= 0 and
/// M11 M22 >= M12^2.
bool certified_at(const Eigen::Matrix2d& P, double k, double c, double alpha) {
  const double p11 = P(0, 0), p12 = P(0, 1), p22 = P(1, 1);
  // M11 = -2 k p12 + alpha p11
  const Bounds m11 = add(negate(point_product(2.0 * k, p12)), point_product(alpha, p11));
  // M12 = p11 - c p12 - k p22 + alpha p12
  const Bounds m12 =
      add(add(add(point(p11), negate(point_product(c, p12))), negate(point_product(k, p22))),
          point_product(alpha, p12));
  // M22 = 2 p12 - 2 c p22 + alpha p22
  const Bounds m22 = add(add(point(2.0 * P(0, 1)), negate(point_product(2.0 * c, p22))),
                         point_product(alpha, p22));
  if (!(m11[1] <= 0.0 && m22[1] <= 0.0)) return false;
  return multiply(m11, m22)[0] >= multiply(m12, m12)[1];
}

/// The grid search of lateral_lyapunov(): the steady-state bound of |e_1| is
/// 2 g omega / alpha * sqrt((P^-1)_11) = (2 omega / alpha) sqrt(q / (q - p^2)) for P11 = 1.
Eigen::Matrix2d search_form(const Bounds& k, const Bounds& c) {
  const auto score = [&](double p, double q) {
    if (!(q - p * p > 1e-9)) return infinity;
    Eigen::Matrix2d P;
    P << 1.0, p, p, q;
    const double alpha = estimated_decay(P, k, c);
    // Without a positive rate, prefer the least negative one (a bound over finite times).
    return alpha > 0.0 ? std::sqrt(q / (q - p * p)) / alpha : 1e300 - alpha;
  };
  double best_p = 0.0, best_lq = 0.0, best = infinity;
  double p_step = 0.05, lq_step = 0.05;
  double p_from = -1.0, lq_from = -3.0;
  int count = 81;
  for (int round = 0; round < 3; ++round) {
    for (int i = 0; i < count; ++i) {
      for (int j = 0; j < count; ++j) {
        const double p = p_from + p_step * i, lq = lq_from + lq_step * j;
        const double s = score(p, std::pow(10.0, lq));
        if (s < best) best = s, best_p = p, best_lq = lq;
      }
    }
    // Zoom in around the best point.
    p_from = best_p - 2.0 * p_step, lq_from = best_lq - 2.0 * lq_step;
    p_step /= 5.0, lq_step /= 5.0;
    count = 21;
  }
  Eigen::Matrix2d P;
  const double q = std::pow(10.0, best_lq);
  P << 1.0, best_p, best_p, q;
  return P;
}

Bounds decay_rate_parameter(const ThetaBox& theta, double rho) {
  return {rounding::down(theta.theta5[0] - rho), rounding::up(theta.theta5[1] + rho)};
}

}  // namespace

const LateralLyapunov& lateral_lyapunov(const ThetaBox& theta, double rho_design) {
  using Key = std::array<double, 5>;
  static std::mutex mutex;
  static std::map<Key, std::unique_ptr<const LateralLyapunov>> forms;
  const Key key{theta.theta4_theta5[0], theta.theta4_theta5[1], theta.theta5[0], theta.theta5[1],
                rho_design};
  const std::lock_guard lock(mutex);
  if (const auto found = forms.find(key); found != forms.end()) return *found->second;
  auto form = std::make_unique<LateralLyapunov>();
  form->P = search_form(theta.theta4_theta5, decay_rate_parameter(theta, rho_design));
  const double p = form->P(0, 1), q = form->P(1, 1);
  const double det = rounding::down(q - rounding::up(p * p));  // > 0 by the search
  LPVBOX_DEMAND(det > 0.0);
  form->input_gain = 1.0;  // sqrt(P11), P11 = 1
  form->radius << rounding::up(std::sqrt(rounding::up(q / det))),
      rounding::up(std::sqrt(rounding::up(1.0 / det)));
  return *forms.emplace(key, std::move(form)).first->second;
}

double certified_decay(const LateralLyapunov& form, const Bounds& k, const Bounds& c) {
  const double estimate = estimated_decay(form.P, k, c);
  if (!std::isfinite(estimate)) return -infinity;
  double margin = 1e-9 * (1.0 + std::abs(estimate));
  for (int attempt = 0; attempt < 6; ++attempt, margin *= 10.0) {
    const double alpha = estimate - margin;
    bool ok = true;
    for (const double kv : k) {
      for (const double cv : c) ok = ok && certified_at(form.P, kv, cv, alpha);
    }
    if (ok) return alpha;
  }
  return -infinity;
}

double level_after(double w0, double alpha, double gain, const Bounds& t) {
  if (!(std::isfinite(w0) && std::isfinite(alpha) && std::isfinite(gain))) return infinity;
  // exp and expm1 are within a few ulps (glibc: <= 1 ulp) and a t carries one rounding, which
  // the relative 1e-12 covers for |alpha t / 2| up to 700 (beyond that the result overflows or
  // the bound below is used).
  constexpr double slack = 1.0 + 1e-12;
  double bound = 0.0;
  for (const double time : t) {
    const double half_rate = 0.5 * alpha;
    double w;
    if (half_rate == 0.0) {
      w = w0 + gain * time;
    } else {
      const double x = -half_rate * time;
      if (!(std::abs(x) <= 700.0)) return infinity;
      // W = w0 e^x + g (e^x - 1) / x * t, with (e^x - 1) / x = integral over [0, t] / t > 0.
      w = w0 * std::exp(x) + gain * (std::expm1(x) / (-half_rate));
    }
    bound = std::max(bound, rounding::up(std::abs(w) * slack * slack));
  }
  return bound;
}

double level_of(const LateralLyapunov& form, const Box& box) {
  LPVBOX_DEMAND(box.lower.size() == 2 && box.upper.size() == 2);
  // P11 e1^2 + 2 P12 e1 e2 + P22 e2^2 at the four corners; the squared terms are computed once
  // per coordinate value (the same operations as per corner).
  const double e1s[2] = {box.lower(0), box.upper(0)}, e2s[2] = {box.lower(1), box.upper(1)};
  Bounds first[2], last[2];
  for (int i = 0; i < 2; ++i) {
    first[i] = multiply(form.P(0, 0), point_product(e1s[i], e1s[i]));
    last[i] = multiply(form.P(1, 1), point_product(e2s[i], e2s[i]));
  }
  double level = 0.0;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      const Bounds v =
          add(add(first[i], multiply(2.0 * form.P(0, 1), point_product(e1s[i], e2s[j]))), last[j]);
      level = std::max(level, v[1]);
    }
  }
  if (!std::isfinite(level)) return infinity;
  return rounding::up(std::sqrt(level));
}

}  // namespace lpvbox::highway
