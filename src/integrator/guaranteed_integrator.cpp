#include <lpvbox/errors.hpp>
#include <lpvbox/integrator/guaranteed_integrator.hpp>
#include <lpvbox/interval/rounding.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace lpvbox {
namespace {

double norm_inf(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b) {
  return std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
}

/// The interval of real times that a computed time t stands for (t = k dt rounded).
double time_below(double t) { return t - 64.0 * rounding::unit * std::abs(t); }
double time_above(double t) { return t + 64.0 * rounding::unit * std::abs(t); }

}  // namespace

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

void GuaranteedIntegrator::bind(const IntervalPredictor& predictor, double dt) {
  if (predictor_ == &predictor && dt_ == dt) return;
  LPVBOX_DEMAND(predictor.dimension() == n_ && std::isfinite(dt) && dt > 0.0);
  const Eigen::MatrixXd& M = predictor.linear_metzler();
  const Eigen::MatrixXd& N = predictor.linear_cross();
  LPVBOX_DEMAND(M.rows() == n_ && N.rows() == n_ && (N.array() >= 0.0).all());
  predictor_ = &predictor;
  dt_ = dt;
  has_cross_ = (N.array() != 0.0).any();
  linear_rows_ = (M.cwiseAbs() + N).rowwise().sum();
  levels_.clear();
  levels_.reserve(max_depth + 1);
  have_previous_ = false;
}

const GuaranteedIntegrator::Level& GuaranteedIntegrator::level(int depth) {
  while (static_cast<int>(levels_.size()) <= depth) {
    Level l;
    l.h = std::ldexp(dt_, -static_cast<int>(levels_.size()));  // exact
    const Eigen::MatrixXd& M = predictor_->linear_metzler();
    if (!has_cross_) {
      // J = diag(M, M): Phi = diag(Phi_M, Phi_M).
      const MetzlerExponential e = enclose_metzler_exponential(M, l.h, l.h);
      l.phi_diagonal = e.phi_upper;
      l.phi_rows = e.phi_upper.rowwise().sum();
      l.radius_rows = (e.phi_upper - e.phi_lower).rowwise().sum();
    } else {
      // J = [[M, N], [N, M]] is symmetric under swapping the halves, so the two diagonal blocks
      // of Phi are equal (and so are the off-diagonal ones): intersect their enclosures.
      const Eigen::MatrixXd& N = predictor_->linear_cross();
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
      l.phi_diagonal = d_hi;
      l.phi_cross = c_hi;
      l.phi_rows = (d_hi + c_hi).rowwise().sum();
      l.radius_rows = (d_hi - d_lo + c_hi - c_lo).rowwise().sum();
    }
    l.tube_lower.resize(n_);
    l.tube_upper.resize(n_);
    levels_.push_back(std::move(l));
  }
  return levels_[static_cast<std::size_t>(depth)];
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
  advance(predictor, t, 0, lower, upper, tube_lower, tube_upper);
}

void GuaranteedIntegrator::advance(const IntervalPredictor& predictor, double t0, int depth,
                                   Eigen::Ref<Eigen::VectorXd> lower,
                                   Eigen::Ref<Eigen::VectorXd> upper,
                                   Eigen::Ref<Eigen::VectorXd> tube_lower,
                                   Eigen::Ref<Eigen::VectorXd> tube_upper) {
  const Level& here = level(depth);
  if (try_step(predictor, here, t0, lower, upper, tube_lower, tube_upper)) return;
  if (depth == max_depth) {
    std::ostringstream message;
    message << "guaranteed integrator: no enclosure of the step at t = " << t0 << " s even split into "
            << (1 << max_depth) << " pieces (the bounds grow too fast: the predictor diverges, or "
            << "the system is too stiff for dt = " << dt_ << " s); use a smaller --dt or a "
            << "shorter --horizon";
    throw NumericalError(message.str());
  }
  // Two halves; the tube of the step is the hull of theirs. The next level's scratch is used
  // only at that level, so the recursion does not overwrite it.
  const Level& half = level(depth + 1);
  const double h = half.h;
  Eigen::Ref<Eigen::VectorXd> first_lower = levels_[static_cast<std::size_t>(depth + 1)].tube_lower;
  Eigen::Ref<Eigen::VectorXd> first_upper = levels_[static_cast<std::size_t>(depth + 1)].tube_upper;
  advance(predictor, t0, depth + 1, lower, upper, first_lower, first_upper);
  // The second half splits, if at all, into levels deeper than depth + 1: first_* survive it.
  advance(predictor, t0 + h, depth + 1, lower, upper, tube_lower, tube_upper);
  tube_lower = tube_lower.cwiseMin(first_lower);
  tube_upper = tube_upper.cwiseMax(first_upper);
}

bool GuaranteedIntegrator::try_step(const IntervalPredictor& predictor, const Level& level,
                                    double t0, Eigen::Ref<Eigen::VectorXd> lower,
                                    Eigen::Ref<Eigen::VectorXd> upper,
                                    Eigen::Ref<Eigen::VectorXd> tube_lower,
                                    Eigen::Ref<Eigen::VectorXd> tube_upper) {
  const Eigen::Index n = n_;
  const int terms = 2 * static_cast<int>(n) + 2;
  const double g = rounding::gamma(terms), eta = rounding::underflow(terms);
  // The real step is [t0, t0 + h] with t0 = k dt exactly; the computed times are widened.
  const double t_begin = time_below(t0), t_end = time_above(t0 + level.h);

  // Linear part J y_k: (M lower - N upper, M upper - N lower), within e_linear.
  const Eigen::MatrixXd& M = predictor.linear_metzler();
  linear_lower_.noalias() = M * lower;
  linear_upper_.noalias() = M * upper;
  if (has_cross_) {
    const Eigen::MatrixXd& N = predictor.linear_cross();
    linear_lower_.noalias() -= N * upper;
    linear_upper_.noalias() -= N * lower;
  }
  const double state_norm = norm_inf(lower, upper);

  // First guess of the tube: as far past the start as the last step's tube reached, doubled.
  for (Eigen::Index i = 0; i < n; ++i) {
    const double epsilon = 1e-12 * (std::abs(lower(i)) + std::abs(upper(i))) + 1e-300;
    const double fall = have_previous_ ? 2.0 * previous_fall_(i) : 0.0;
    const double rise = have_previous_ ? 2.0 * previous_rise_(i) : 0.0;
    guess_lower_(i) = lower(i) - fall - epsilon;
    guess_upper_(i) = upper(i) + rise + epsilon;
  }

  constexpr int attempts = 4;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    predictor.remainder_bounds(t_begin, t_end, guess_lower_, guess_upper_, remainder_lower_,
                               remainder_upper_);
    // Rates J y_k + phi(guess): a lower bound of the lower rate and an upper bound of the upper
    // rate once widened by rate_error.
    double rate_error = 0.0, rate_norm = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      rate_lower_(i) = linear_lower_(i) + remainder_lower_(i);
      rate_upper_(i) = linear_upper_(i) + remainder_upper_(i);
      const double e = g * (linear_rows_(i) * state_norm + std::abs(linear_lower_(i)) +
                            std::abs(linear_upper_(i)) + std::abs(remainder_lower_(i)) +
                            std::abs(remainder_upper_(i))) + eta;
      rate_error = std::max(rate_error, e);
      rate_norm = std::max({rate_norm, std::abs(rate_lower_(i)), std::abs(rate_upper_(i))});
    }
    double fall_norm = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      fall_(i) = std::max(rate_error - rate_lower_(i), 0.0);  // (lower rate)^-
      rise_(i) = std::max(rate_upper_(i) + rate_error, 0.0);  // (upper rate)^+
      fall_norm = std::max({fall_norm, fall_(i), rise_(i)});
    }
    // One pass over Phi's blocks: the tube y_k - Phi (rate)^- and the step y_k + Phi rate.
    enclosure_lower_ = lower;
    enclosure_upper_ = upper;
    next_lower_ = lower;
    next_upper_ = upper;
    {
      double* __restrict el = enclosure_lower_.data();
      double* __restrict eu = enclosure_upper_.data();
      double* __restrict nl = next_lower_.data();
      double* __restrict nu = next_upper_.data();
      const double* __restrict pd = level.phi_diagonal.data();
      for (Eigen::Index j = 0; j < n; ++j, pd += n) {
        const double f = fall_(j), r = rise_(j), rl = rate_lower_(j), ru = rate_upper_(j);
        for (Eigen::Index i = 0; i < n; ++i) {
          el[i] -= pd[i] * f;
          eu[i] += pd[i] * r;
          nl[i] += pd[i] * rl;
          nu[i] += pd[i] * ru;
        }
      }
      if (has_cross_) {
        const double* __restrict pc = level.phi_cross.data();
        for (Eigen::Index j = 0; j < n; ++j, pc += n) {
          const double f = fall_(j), r = rise_(j), rl = rate_lower_(j), ru = rate_upper_(j);
          for (Eigen::Index i = 0; i < n; ++i) {
            el[i] -= pc[i] * r;
            eu[i] += pc[i] * f;
            nl[i] -= pc[i] * ru;
            nu[i] -= pc[i] * rl;
          }
        }
      }
    }
    // Outward by the rounding of these sums, the error of the rates and the width of Phi's
    // enclosure (Phi v >= Phi_upper v - (Phi_upper - Phi_lower) |v|).
    bool enclosed = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double start = std::max(std::abs(lower(i)), std::abs(upper(i)));
      const double tube_slack = g * (start + level.phi_rows(i) * fall_norm) + eta;
      const double step_slack = level.phi_rows(i) * rate_error +
                                level.radius_rows(i) * rate_norm +
                                g * (start + level.phi_rows(i) * rate_norm) + eta;
      enclosure_lower_(i) -= tube_slack;
      enclosure_upper_(i) += tube_slack;
      next_lower_(i) -= step_slack;
      next_upper_(i) += step_slack;
      // First exit: the tube computed from the guess must lie strictly inside the guess.
      enclosed = enclosed && enclosure_lower_(i) > guess_lower_(i) &&
                 enclosure_upper_(i) < guess_upper_(i);
    }
    if (enclosed) {
      for (Eigen::Index i = 0; i < n; ++i) {
        previous_fall_(i) = lower(i) - enclosure_lower_(i);
        previous_rise_(i) = enclosure_upper_(i) - upper(i);
        // Both the tube and the step bound the end point; keep the tighter.
        lower(i) = std::max(next_lower_(i), enclosure_lower_(i));
        upper(i) = std::min(next_upper_(i), enclosure_upper_(i));
      }
      have_previous_ = true;
      tube_lower = enclosure_lower_;
      tube_upper = enclosure_upper_;
      return true;
    }
    // Widen the guess past the tube it produced, more at each attempt.
    const double grow = 2.0 * (1 << attempt);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double epsilon = 1e-9 * (std::abs(lower(i)) + std::abs(upper(i))) + 1e-300;
      guess_lower_(i) = std::min(guess_lower_(i),
                                 lower(i) - grow * (lower(i) - enclosure_lower_(i)) - epsilon);
      guess_upper_(i) = std::max(guess_upper_(i),
                                 upper(i) + grow * (enclosure_upper_(i) - upper(i)) + epsilon);
    }
  }
  return false;
}

}  // namespace lpvbox
