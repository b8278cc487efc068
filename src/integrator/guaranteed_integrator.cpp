#include <lpvbox/errors.hpp>
#include <lpvbox/integrator/guaranteed_integrator.hpp>
#include <lpvbox/interval/rounding.hpp>

#include "../numerical_checks.hpp"
#include "../predictor/pair_remainder.hpp"
#include "../numerics/grid_time_enclosure.hpp"
#include "../numerics/sized_dispatch.hpp"
#include "../shared_memo.hpp"
#include "pair_step.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>
#include <type_traits>

namespace lpvbox {
using detail::time_above;
using detail::time_below;

GuaranteedIntegrator::GuaranteedIntegrator(Eigen::Index dimension)
    : n_(dimension),
      linear_lower_(dimension), linear_upper_(dimension),
      remainder_lower_(dimension), remainder_upper_(dimension),
      rate_lower_(dimension), rate_upper_(dimension),
      guess_lower_(dimension), guess_upper_(dimension),
      fall_(dimension), rise_(dimension),
      next_lower_(dimension), next_upper_(dimension),
      enclosure_lower_(dimension), enclosure_upper_(dimension),
      previous_fall_(dimension), previous_rise_(dimension),
      tube_lower_(dimension), tube_upper_(dimension) {}

void GuaranteedIntegrator::reset() {
  predictor_ = nullptr;
  dt_ = 0.0;
  have_previous_ = false;
}

namespace {

/// The same bits (not only ==: -0.0 and 0.0 are told apart, Phi is looked up by identity).
bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}

}  // namespace

void GuaranteedIntegrator::bind(const IntervalPredictor& predictor, double dt) {
  if (predictor_ == &predictor && dt_ == dt) return;
  LPVBOX_DEMAND(predictor.dimension() == n_ && std::isfinite(dt) && dt > 0.0);
  const Eigen::MatrixXd& M = predictor.linear_metzler();
  const Eigen::MatrixXd& N = predictor.linear_cross();
  predictor_ = &predictor;
  dt_ = dt;
  have_previous_ = false;
  const auto matches = [&](const LevelSet& set) {
    return std::memcmp(&set.dt, &dt, sizeof dt) == 0 && same_bits(set.M, M) && same_bits(set.N, N);
  };
  // A set holds what depends on M and N alone (checked when it was made).
  const auto use = [&](LevelSet& set) {
    current_ = &set;
    has_cross_ = set.has_cross;
    linear_rows_ = set.linear_rows;
  };
  // Most rebinds come back to the last set (the pieces of one run share M, N and dt).
  if (current_ != nullptr && matches(*current_)) return use(*current_);
  current_ = nullptr;
  for (LevelSet& set : level_sets_) {
    if (matches(set)) return use(set);
  }
  LPVBOX_DEMAND(M.rows() == n_ && N.rows() == n_ && (N.array() >= 0.0).all());
  if (level_sets_.size() == max_level_sets) level_sets_.clear();
  if (level_sets_.capacity() == 0) level_sets_.reserve(max_level_sets);  // current_ stays valid
  LevelSet set;
  set.M = M;
  set.N = N;
  set.dt = dt;
  set.has_cross = (N.array() != 0.0).any();
  set.linear_rows = (M.cwiseAbs() + N).rowwise().sum();
  // Most steps need level 0 only. A deeper level may move the others (advance() keeps no
  // reference to a Level across a call of level(), only Refs to their vectors' heap data,
  // which a move keeps): no reservation for all max_depth + 1 levels, a 1.5 kB block whose
  // allocation made malloc consolidate its free lists at every new linear part.
  static_assert(std::is_nothrow_move_constructible_v<Level>, "a reallocation must move the vectors' heap data");
  set.levels.reserve(2);
  level_sets_.push_back(std::move(set));
  use(level_sets_.back());
}

namespace {

/// The enclosures computed in this process, by the exact bits of M, N and h: Phi is a function
/// of these alone, so every integrator (every thread, every prediction) shares them; the values
/// are those computed afresh. (A template so that only the integrator's members name its
/// private Phi.)
template <typename Phi>
detail::SharedMemo<Phi>& phi_memo() {
  static detail::SharedMemo<Phi> memo(4096);
  return memo;
}

}  // namespace

const GuaranteedIntegrator::Level& GuaranteedIntegrator::level(int depth) {
  std::vector<Level>& levels = current_->levels;
  while (static_cast<int>(levels.size()) <= depth) {
    Level l;
    l.h = std::ldexp(dt_, -static_cast<int>(levels.size()));  // exact
    const Eigen::MatrixXd& M = current_->M;
    detail::BitsKey key;
    key.add(l.h).add(M);
    if (has_cross_) key.add(current_->N);  // without it, Phi depends on M alone
    l.phi = phi_memo<Phi>().find(key);
    if (!l.phi) {
      Phi phi;
      if (!has_cross_) {
        // J = diag(M, M): Phi = diag(Phi_M, Phi_M).
        const MetzlerExponential e = enclose_metzler_exponential(M, l.h, l.h);
        phi.diagonal = e.phi_upper;
        phi.rows = e.phi_upper.rowwise().sum();
        phi.radius_rows = (e.phi_upper - e.phi_lower).rowwise().sum();
      } else {
        // J = [[M, N], [N, M]] is symmetric under swapping the halves, so the two diagonal
        // blocks of Phi are equal (and so are the off-diagonal ones): intersect their enclosures.
        const Eigen::MatrixXd& N = current_->N;
        Eigen::MatrixXd J(2 * n_, 2 * n_);
        J << M, N, N, M;
        const MetzlerExponential e = enclose_metzler_exponential(J, l.h, l.h);
        const auto block = [&](const Eigen::MatrixXd& m, Eigen::Index r, Eigen::Index c) {
          return Eigen::MatrixXd(m.block(r * n_, c * n_, n_, n_));
        };
        const Eigen::MatrixXd d_lo = block(e.phi_lower, 0, 0).cwiseMax(block(e.phi_lower, 1, 1));
        const Eigen::MatrixXd d_hi = block(e.phi_upper, 0, 0).cwiseMin(block(e.phi_upper, 1, 1));
        const Eigen::MatrixXd c_lo = block(e.phi_lower, 0, 1).cwiseMax(block(e.phi_lower, 1, 0));
        const Eigen::MatrixXd c_hi = block(e.phi_upper, 0, 1).cwiseMin(block(e.phi_upper, 1, 0));
        phi.diagonal = d_hi;
        phi.cross = c_hi;
        phi.rows = (d_hi + c_hi).rowwise().sum();
        phi.radius_rows = (d_hi - d_lo + c_hi - c_lo).rowwise().sum();
      }
      l.phi = std::make_shared<const Phi>(std::move(phi));
      phi_memo<Phi>().insert(std::move(key), l.phi);
    }
    l.tube_lower.resize(n_);
    l.tube_upper.resize(n_);
    levels.push_back(std::move(l));
  }
  return levels[static_cast<std::size_t>(depth)];
}

void GuaranteedIntegrator::step(const IntervalPredictor& predictor, double t, double dt,
                                Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper) {
  step_enclosed(predictor, t, dt, lower, upper, tube_lower_, tube_upper_);
}

void GuaranteedIntegrator::step_enclosed(const IntervalPredictor& predictor, double t, double dt,
                                         Eigen::Ref<Eigen::VectorXd> lower,
                                         Eigen::Ref<Eigen::VectorXd> upper,
                                         Eigen::Ref<Eigen::VectorXd> tube_lower,
                                         Eigen::Ref<Eigen::VectorXd> tube_upper) {
  LPVBOX_DEMAND(lower.size() == n_ && upper.size() == n_ && tube_lower.size() == n_ &&
                tube_upper.size() == n_);
  bind(predictor, dt);
  advance(predictor, t, 0, lower.data(), upper.data(), tube_lower.data(), tube_upper.data());
}

namespace {

/// A predictor's remainder of N states through its virtual interface (N = 2: its 2-state entry).
template <int N>
struct VirtualRemainder {
  const IntervalPredictor& predictor;
  void operator()(double t0, double t1, const double* guess_lower, const double* guess_upper,
                  double* remainder_lower, double* remainder_upper) const {
    if constexpr (N == 2) {
      detail::PairStepAccess::remainder_bounds_2(predictor, t0, t1, guess_lower, guess_upper,
                                                 remainder_lower, remainder_upper);
    } else {
      using In = Eigen::Map<const Eigen::VectorXd>;
      Eigen::Map<Eigen::VectorXd> lower(remainder_lower, N), upper(remainder_upper, N);
      predictor.remainder_bounds(t0, t1, In(guess_lower, N), In(guess_upper, N), lower, upper);
    }
  }
};

}  // namespace

void GuaranteedIntegrator::step_enclosed_2(const IntervalPredictor& predictor, double t, double dt,
                                           double* lower, double* upper, double* tube_lower,
                                           double* tube_upper) {
  enter_pair_step(predictor, t, dt, lower, upper, tube_lower, tube_upper,
                  VirtualRemainder<2>{predictor});
}

void GuaranteedIntegrator::step_enclosed_2(const PolytopicPredictor& predictor, double t, double dt,
                                           double* lower, double* upper, double* tube_lower,
                                           double* tube_upper) {
  if (!predictor.is_two_state_polytope()) {
    const IntervalPredictor& any = predictor;
    return step_enclosed_2(any, t, dt, lower, upper, tube_lower, tube_upper);
  }
  const auto remainder = [&predictor](double t0, double t1, const double* guess_lower,
                                      const double* guess_upper, double* remainder_lower,
                                      double* remainder_upper) {
    predictor.remainder_pair(t0, t1, guess_lower, guess_upper, remainder_lower, remainder_upper);
  };
  enter_pair_step(predictor, t, dt, lower, upper, tube_lower, tube_upper, remainder);
}

template <typename Remainder>
void GuaranteedIntegrator::enter_pair_step(const IntervalPredictor& predictor, double t, double dt,
                                           double* lower, double* upper, double* tube_lower,
                                           double* tube_upper, const Remainder& remainder) {
  LPVBOX_DEMAND(n_ == 2);
  if (predictor_ != &predictor || dt_ != dt) bind(predictor, dt);  // (bind's own first check)
  // advance() at depth 0, its first try without the dispatch.
  const std::vector<Level>& built = current_->levels;
  const Level& here = !built.empty() ? built.front() : level(0);
  const bool done =
      known_size_steps_
          ? try_lanes_step<2>(here, t, lower, upper, tube_lower, tube_upper, remainder)
          : try_step(predictor, here, t, lower, upper, tube_lower, tube_upper);
  if (!done) split(predictor, t, 0, lower, upper, tube_lower, tube_upper);
}

void GuaranteedIntegrator::advance(const IntervalPredictor& predictor, double t0, int depth,
                                   double* lower, double* upper, double* tube_lower,
                                   double* tube_upper) {
  const std::vector<Level>& built = current_->levels;
  const Level& here = static_cast<std::size_t>(depth) < built.size()
                          ? built[static_cast<std::size_t>(depth)]
                          : level(depth);
  if (try_step(predictor, here, t0, lower, upper, tube_lower, tube_upper)) return;
  split(predictor, t0, depth, lower, upper, tube_lower, tube_upper);
}

void GuaranteedIntegrator::split(const IntervalPredictor& predictor, double t0, int depth,
                                 double* lower, double* upper, double* tube_lower,
                                 double* tube_upper) {
  if (depth == max_depth) {
    std::ostringstream message;
    message << "guaranteed integrator: no enclosure of the step at t = " << t0
            << " s even split into " << (1 << max_depth)
            << " pieces (the bounds grow too fast: the predictor diverges, or "
            << "the system is too stiff for dt = " << dt_ << " s)";
    const std::string cause = message.str();  // issue 24: may be the size of the model's entries
    message << "; use a smaller PredictionOptions::dt or a shorter PredictionOptions::horizon";
    throw detail::ScaleError::with_message(message.str(), cause);
  }
  // Two halves; the tube of the step is the hull of theirs. The next level's scratch is used
  // only at that level, so the recursion does not overwrite it.
  const Level& half = level(depth + 1);
  const double h = half.h;
  std::vector<Level>& levels = current_->levels;
  double* first_lower = levels[static_cast<std::size_t>(depth + 1)].tube_lower.data();
  double* first_upper = levels[static_cast<std::size_t>(depth + 1)].tube_upper.data();
  advance(predictor, t0, depth + 1, lower, upper, first_lower, first_upper);
  // The second half splits, if at all, into levels deeper than depth + 1: first_* survive it
  // (a deeper level may move the levels, not their vectors' heap data).
  advance(predictor, t0 + h, depth + 1, lower, upper, tube_lower, tube_upper);
  for (Eigen::Index i = 0; i < n_; ++i) {
    tube_lower[i] = std::min(tube_lower[i], first_lower[i]);
    tube_upper[i] = std::max(tube_upper[i], first_upper[i]);
  }
}

bool GuaranteedIntegrator::try_step(const IntervalPredictor& predictor, const Level& level,
                                    double t0, double* lower, double* upper, double* tube_lower,
                                    double* tube_upper) {
  // Up to 8 states (the highway models are 2-state) the step runs on fixed-size arrays: the same
  // operations in the same order, so the same values, in about half the time.
  const auto general = [&] {
    return try_step_general(predictor, level, t0, lower, upper, tube_lower, tube_upper);
  };
  if (!known_size_steps_) return general();
  return detail::with_size<2, 8>(
      n_,
      [&](auto size) {
        constexpr int N = decltype(size)::value;
        return try_lanes_step<N>(level, t0, lower, upper, tube_lower, tube_upper,
                                 VirtualRemainder<N>{predictor});
      },
      general);
}

bool GuaranteedIntegrator::try_step_general(const IntervalPredictor& predictor, const Level& level,
                                            double t0, double* lower, double* upper,
                                            double* tube_lower, double* tube_upper) {
  const Eigen::Index n = n_;
  const int terms = 2 * static_cast<int>(n) + 2;
  const double g = rounding::gamma(terms), eta = rounding::underflow(terms);
  // The real step is [t0, t0 + h] with t0 = k dt exactly; the computed times are widened.
  const double t_begin = time_below(t0), t_end = time_above(t0 + level.h);
  // The scratch of the step: the members (sized n).
  double* __restrict ll = linear_lower_.data();
  double* __restrict lu = linear_upper_.data();
  const double* xl = lower;  // not restrict: lower is written at the end
  const double* xu = upper;

  // First guess of the tube: as far past the start as the last step's tube reached, doubled.
  double* __restrict gl = guess_lower_.data();
  double* __restrict gu = guess_upper_.data();
  const double* __restrict pf = previous_fall_.data();
  const double* __restrict pr = previous_rise_.data();
  const bool reach = have_previous_;  // else the values are stale (another run) or unset
  double state_norm = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    ll[i] = lu[i] = 0.0;
    const double magnitude = std::max(std::abs(xl[i]), std::abs(xu[i]));
    state_norm = std::max(state_norm, magnitude);
    const double epsilon = 2e-12 * magnitude + 0x1p-900;
    gl[i] = xl[i] - (reach ? 2.0 * pf[i] : 0.0) - epsilon;
    gu[i] = xu[i] + (reach ? 2.0 * pr[i] : 0.0) + epsilon;
  }
  // Linear part J y_k: (M lower - N upper, M upper - N lower), raw loops (no temporaries).
  {
    const double* __restrict m = predictor.linear_metzler().data();
    for (Eigen::Index j = 0; j < n; ++j, m += n) {
      const double a = xl[j], b = xu[j];
      for (Eigen::Index i = 0; i < n; ++i) {
        ll[i] += m[i] * a;
        lu[i] += m[i] * b;
      }
    }
    if (has_cross_) {
      const double* __restrict c = predictor.linear_cross().data();
      for (Eigen::Index j = 0; j < n; ++j, c += n) {
        const double a = xl[j], b = xu[j];
        for (Eigen::Index i = 0; i < n; ++i) {
          ll[i] -= c[i] * b;
          lu[i] -= c[i] * a;
        }
      }
    }
  }

  double* __restrict wl = remainder_lower_.data();
  double* __restrict wu = remainder_upper_.data();
  const Eigen::Map<const Eigen::VectorXd> guess_lower(gl, n), guess_upper(gu, n);
  Eigen::Map<Eigen::VectorXd> remainder_lower(wl, n), remainder_upper(wu, n);
  double* __restrict rl = rate_lower_.data();
  double* __restrict ru = rate_upper_.data();
  double* __restrict fa = fall_.data();
  double* __restrict ri = rise_.data();
  double* __restrict el = enclosure_lower_.data();
  double* __restrict eu = enclosure_upper_.data();
  double* __restrict nl = next_lower_.data();
  double* __restrict nu = next_upper_.data();

  constexpr int attempts = 4;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    predictor.remainder_bounds(t_begin, t_end, guess_lower, guess_upper, remainder_lower,
                               remainder_upper);
    // Rates J y_k + phi(guess): a lower bound of the lower rate and an upper bound of the upper
    // rate once widened by rate_error (the matrix products' and this addition's rounding).
    // e bounds the error of component i; rate_error, their maximum, enters the slack below.
    const double* __restrict linear_rows = linear_rows_.data();
    double rate_error = 0.0, rate_norm = 0.0, fall_norm = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      rl[i] = ll[i] + wl[i];
      ru[i] = lu[i] + wu[i];
      const double e = g * (linear_rows[i] * state_norm + std::abs(ll[i]) + std::abs(lu[i]) +
                            std::abs(wl[i]) + std::abs(wu[i])) + eta;
      rate_error = std::max(rate_error, e);
      rate_norm = std::max(rate_norm, std::max(std::abs(rl[i]), std::abs(ru[i])));
      fa[i] = std::max(e - rl[i], 0.0);  // (lower rate)^-
      ri[i] = std::max(ru[i] + e, 0.0);  // (upper rate)^+
      fall_norm = std::max(fall_norm, std::max(fa[i], ri[i]));
    }
    // One pass over Phi's blocks: the tube y_k - Phi (rate)^- and the step y_k + Phi rate.
    for (Eigen::Index i = 0; i < n; ++i) {
      el[i] = nl[i] = xl[i];
      eu[i] = nu[i] = xu[i];
    }
    const double* __restrict pd = level.phi->diagonal.data();
    for (Eigen::Index j = 0; j < n; ++j, pd += n) {
      const double f = fa[j], r = ri[j], a = rl[j], b = ru[j];
      for (Eigen::Index i = 0; i < n; ++i) {
        el[i] -= pd[i] * f;
        eu[i] += pd[i] * r;
        nl[i] += pd[i] * a;
        nu[i] += pd[i] * b;
      }
    }
    if (has_cross_) {
      const double* __restrict pc = level.phi->cross.data();
      for (Eigen::Index j = 0; j < n; ++j, pc += n) {
        const double f = fa[j], r = ri[j], a = rl[j], b = ru[j];
        for (Eigen::Index i = 0; i < n; ++i) {
          el[i] -= pc[i] * r;
          eu[i] += pc[i] * f;
          nl[i] -= pc[i] * b;
          nu[i] -= pc[i] * a;
        }
      }
    }
    // Outward by the rounding of these sums, the error of the rates and the width of Phi's
    // enclosure (Phi v >= Phi_upper v - (Phi_upper - Phi_lower) |v|).
    bool enclosed = true;
    const double* __restrict phi_rows = level.phi->rows.data();
    const double* __restrict radius_rows = level.phi->radius_rows.data();
    for (Eigen::Index i = 0; i < n; ++i) {
      const double start = std::max(std::abs(xl[i]), std::abs(xu[i]));
      const double tube_slack = g * (start + phi_rows[i] * fall_norm) + eta;
      const double step_slack = phi_rows[i] * rate_error + radius_rows[i] * rate_norm +
                                g * (start + phi_rows[i] * rate_norm) + eta;
      el[i] -= tube_slack;
      eu[i] += tube_slack;
      nl[i] -= step_slack;
      nu[i] += step_slack;
      // First exit: the tube computed from the guess must lie strictly inside the guess.
      enclosed = enclosed && el[i] > gl[i] && eu[i] < gu[i];
    }
    if (enclosed) {
      double* pfw = previous_fall_.data();
      double* prw = previous_rise_.data();
      double* tl = tube_lower;
      double* tu = tube_upper;
      double* lo = lower;
      double* hi = upper;
      for (Eigen::Index i = 0; i < n; ++i) {
        pfw[i] = lo[i] - el[i];
        prw[i] = eu[i] - hi[i];
        tl[i] = el[i];
        tu[i] = eu[i];
        // Both the tube and the step bound the end point; keep the tighter.
        lo[i] = std::max(nl[i], el[i]);
        hi[i] = std::min(nu[i], eu[i]);
      }
      have_previous_ = true;
      return true;
    }
    // Widen the guess past the tube it produced, more at each attempt.
    const double grow = 2.0 * (1 << attempt);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double epsilon = 1e-9 * (std::abs(xl[i]) + std::abs(xu[i])) + 0x1p-900;
      gl[i] = std::min(gl[i], xl[i] - grow * (xl[i] - el[i]) - epsilon);
      gu[i] = std::max(gu[i], xu[i] + grow * (eu[i] - xu[i]) + epsilon);
    }
  }
  return false;
}

template <int N, typename Remainder>
bool GuaranteedIntegrator::try_lanes_step(const Level& level, double t0, double* lower,
                                          double* upper, double* tube_lower, double* tube_upper,
                                          const Remainder& remainder) {
  // try_step_general's step, line for line (see there for the why), on fixed-size arrays:
  // component i in lane i (SSE2 pairs for N = 2, 4, ...). Eigen's min/max of arrays are
  // std::min/std::max per lane (the same argument order), the column products run in the
  // scalar loops' order, and the norms are reduced over the lanes in that order too.
  static_assert(N >= 2);
  LPVBOX_DEMAND(n_ == N);
  using Pair = Eigen::Array<double, N, 1>;
  using In = Eigen::Map<const Pair>;
  using Out = Eigen::Map<Pair>;
  constexpr int terms = 2 * N + 2;
  constexpr double g = rounding::gamma(terms), eta = rounding::underflow(terms);
  const auto fold = [](double start, const Pair& v) {
    for (int i = 0; i < N; ++i) start = std::max(start, v(i));
    return start;
  };
  const double t_begin = time_below(t0), t_end = time_above(t0 + level.h);
  const Pair xl = In(lower), xu = In(upper);
  const Pair magnitude = xl.abs().max(xu.abs());
  const double state_norm = fold(0.0, magnitude);
  Pair gl, gu;
  {
    const Pair epsilon = 2e-12 * magnitude + 0x1p-900;
    const Pair reach_fall = have_previous_ ? Pair(2.0 * In(previous_fall_.data())) : Pair::Zero();
    const Pair reach_rise = have_previous_ ? Pair(2.0 * In(previous_rise_.data())) : Pair::Zero();
    gl = xl - reach_fall - epsilon;
    gu = xu + reach_rise + epsilon;
  }
  Pair ll = Pair::Zero(), lu = Pair::Zero();
  {
    // The bound set's copies of the predictor's M and N (the same bits, checked by bind()):
    // no virtual calls, around which the pairs would be spilled.
    const double* m = current_->M.data();
    for (int j = 0; j < N; ++j) {
      ll += In(m + N * j) * xl(j);
      lu += In(m + N * j) * xu(j);
    }
    if (has_cross_) {
      const double* c = current_->N.data();
      for (int j = 0; j < N; ++j) {
        ll -= In(c + N * j) * xu(j);
        lu -= In(c + N * j) * xl(j);
      }
    }
  }
  const Pair linear_rows = In(linear_rows_.data());
  const Pair phi_rows = In(level.phi->rows.data());
  const Pair radius_rows = In(level.phi->radius_rows.data());
  const double* pd = level.phi->diagonal.data();
  const double* pc = has_cross_ ? level.phi->cross.data() : nullptr;
  constexpr int attempts = 4;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    double w_lower[N], w_upper[N];
    remainder(t_begin, t_end, gl.data(), gu.data(), w_lower, w_upper);
    const Pair wl = In(w_lower), wu = In(w_upper);
    const Pair rl = ll + wl, ru = lu + wu;
    const Pair e = g * (linear_rows * state_norm + ll.abs() + lu.abs() + wl.abs() + wu.abs()) + eta;
    const double rate_error = fold(0.0, e);
    const double rate_norm = fold(0.0, rl.abs().max(ru.abs()));
    const Pair fa = (e - rl).max(0.0), ri = (ru + e).max(0.0);
    const double fall_norm = fold(0.0, fa.max(ri));
    Pair el = xl, eu = xu, nl = xl, nu = xu;
    for (int j = 0; j < N; ++j) {
      const In p(pd + N * j);
      el -= p * fa(j);
      eu += p * ri(j);
      nl += p * rl(j);
      nu += p * ru(j);
    }
    if (pc != nullptr) {
      for (int j = 0; j < N; ++j) {
        const In p(pc + N * j);
        el -= p * ri(j);
        eu += p * fa(j);
        nl -= p * ru(j);
        nu -= p * rl(j);
      }
    }
    const Pair tube_slack = g * (magnitude + phi_rows * fall_norm) + eta;
    const Pair step_slack = phi_rows * rate_error + radius_rows * rate_norm +
                            g * (magnitude + phi_rows * rate_norm) + eta;
    el -= tube_slack;
    eu += tube_slack;
    nl -= step_slack;
    nu += step_slack;
    if ((el > gl).all() && (eu < gu).all()) {
      const auto store = [](double* to, const Pair& v) { Out{to} = v; };
      store(previous_fall_.data(), xl - el);
      store(previous_rise_.data(), eu - xu);
      store(tube_lower, el);
      store(tube_upper, eu);
      store(lower, nl.max(el));
      store(upper, nu.min(eu));
      have_previous_ = true;
      return true;
    }
    const double grow = 2.0 * (1 << attempt);
    const Pair epsilon = 1e-9 * (xl.abs() + xu.abs()) + 0x1p-900;
    gl = gl.min(xl - grow * (xl - el) - epsilon);
    gu = gu.max(xu + grow * (eu - xu) + epsilon);
  }
  return false;
}

}  // namespace lpvbox
