#include "numerical_checks.hpp"

#include "numerics/format_number.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <utility>

namespace lpvbox::detail {
namespace {

constexpr double max_steps = 1e8;  // as step_count (src/prediction.cpp)

/// Keeps the entry of largest magnitude seen; ties keep the first.
class Largest {
 public:
  void vector(const std::string& field, const Eigen::Ref<const Eigen::VectorXd>& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) see(field + "[" + std::to_string(i) + "]", v(i));
  }
  void matrix(const std::string& field, const Eigen::Ref<const Eigen::MatrixXd>& M) {
    for (Eigen::Index i = 0; i < M.rows(); ++i) {
      for (Eigen::Index j = 0; j < M.cols(); ++j) {
        see(field + "[" + std::to_string(i) + "][" + std::to_string(j) + "]", M(i, j));
      }
    }
  }
  ModelEntry result() && { return std::move(best_); }

 private:
  void see(std::string field, double value) {
    if (!found_ || std::abs(value) > std::abs(best_.value)) {
      best_ = {std::move(field), value};
      found_ = true;
    }
  }
  ModelEntry best_;
  bool found_ = false;
};

}  // namespace

namespace {
std::string scale_message(const std::string& cause, const std::string& remedy, double needed_dt) {
  if (std::isfinite(needed_dt) && needed_dt > 0.0) {
    return cause + "; use PredictionOptions::dt <= " + format_4g(needed_dt) + " s, or " + remedy;
  }
  return cause + "; " + remedy;
}
}  // namespace

ScaleError::ScaleError(std::string cause, std::string remedy, double needed_dt)
    : NumericalError(scale_message(cause, remedy, needed_dt)),
      cause_(std::move(cause)),
      remedy_(std::move(remedy)),
      needed_dt_(needed_dt) {}

ScaleError::ScaleError(Whole, std::string message, std::string cause)
    : NumericalError(message), cause_(std::move(cause)), needed_dt_(std::nan("")) {}

ScaleError ScaleError::with_message(std::string message, std::string cause) {
  return {Whole{}, std::move(message), std::move(cause)};
}

ModelEntry largest_entry(const LpvSystem& system) {
  Largest largest;
  const UncertainDynamics& d = system.dynamics();
  switch (d.form()) {
    case DynamicsForm::polytope:
      largest.matrix("dynamics.A0", d.A0());
      for (std::size_t k = 0; k < d.vertices().size(); ++k) {
        largest.matrix("dynamics.vertices[" + std::to_string(k) + "]", d.vertices()[k]);
      }
      break;
    case DynamicsForm::affine:
      // The vertices are derived from dynamics.affine (A(theta_v) - A0 at the box's corners).
      largest.matrix("dynamics.A0 (of dynamics.affine)", d.A0());
      largest.matrix("dynamics.affine (the hull's lower corner)", d.hull().lower);
      largest.matrix("dynamics.affine (the hull's upper corner)", d.hull().upper);
      break;
    case DynamicsForm::interval:
      largest.matrix("dynamics.lower", d.hull().lower);
      largest.matrix("dynamics.upper", d.hull().upper);
      largest.matrix("dynamics.A0", d.A0());
      break;
  }
  largest.matrix("B", system.B());
  const InputBounds& input = system.input();
  if (input.is_constant()) {
    largest.vector("input.lower", input.lower_samples().col(0));
    largest.vector("input.upper", input.upper_samples().col(0));
  } else {
    const std::vector<double>& times = input.times();
    largest.vector("input.t", Eigen::Map<const Eigen::VectorXd>(
                                  times.data(), static_cast<Eigen::Index>(times.size())));
    for (Eigen::Index k = 0; k < input.lower_samples().cols(); ++k) {
      largest.vector("input.lower[" + std::to_string(k) + "]", input.lower_samples().col(k));
      largest.vector("input.upper[" + std::to_string(k) + "]", input.upper_samples().col(k));
    }
  }
  largest.vector("x0.lower", system.x0().lower);
  largest.vector("x0.upper", system.x0().upper);
  largest.vector("center", system.center());
  return std::move(largest).result();
}

void rethrow_scale_error(const ScaleError& error, const LpvSystem& system, double dt,
                         double horizon) {
  const double needed = error.needed_dt();
  if (std::isfinite(needed) && needed > 0.0 && needed < dt && std::isfinite(horizon) &&
      horizon / needed <= max_steps) {
    throw NumericalError(error.what());
  }
  const ModelEntry entry = largest_entry(system);
  if (std::abs(entry.value) >= extreme_magnitude) {
    throw InputError(entry.field + ": expected an entry of magnitude below " +
                     format_4g(extreme_magnitude) + ", got " + format_4g(entry.value) +
                     " (at this size, " + error.cause() +
                     "); rescale the model: units of time and of the states that bring its "
                     "entries nearer 1");
  }
  throw NumericalError(error.remedy().empty() ? std::string(error.what())
                                              : error.cause() + "; " + error.remedy());
}

void require_finite(const Box& box, const std::string& what) {
  if (!box.lower.allFinite() || !box.upper.allFinite()) {
    throw ScaleError(what + " overflows (infinity or NaN)",
                     "bring x0 and center nearer to each other");
  }
}

void require_finite_predictor_data(const UncertainDynamics& dynamics, const Eigen::MatrixXd& B,
                                   const Box& box, bool transformed) {
  // The messages are built only for a failure: this runs in every prediction's set-up.
  const auto check = [&](const auto& part, const char* name) {
    if (part.allFinite()) return;
    const std::string of = transformed ? "the change of coordinates of " : "";
    require_finite(part, of + name,
                   transformed ? "use PredictionOptions::method naive (no change of coordinates)"
                               : "bring the model's entries nearer 1");
  };
  check(dynamics.A0(), "A0");
  for (const Eigen::MatrixXd& vertex : dynamics.vertices()) check(vertex, "the vertices Delta A_i");
  check(dynamics.delta_plus(), "Delta A_+ (the sum of the vertices' positive parts)");
  check(dynamics.delta_minus(), "Delta A_- (the sum of the vertices' negative parts)");
  check(dynamics.hull().lower, "the hull of the admissible A (its lower corner)");
  check(dynamics.hull().upper, "the hull of the admissible A (its upper corner)");
  check(B, "B");
  check(box.lower, "the initial box");
  check(box.upper, "the initial box");
}

bool is_finite(const MetzlerTransform& t) {
  return t.S.allFinite() && t.S_inverse.allFinite() && t.transformed_A0.allFinite() &&
         t.metzler_part.allFinite() && t.remainder.allFinite() &&
         std::isfinite(t.symmetric_mode_abscissa) && !std::isnan(t.condition_number);
}

void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& values, const std::string& what,
                    const std::string& remedy) {
  if (!values.allFinite()) throw ScaleError(what + " overflows (infinity or NaN)", remedy);
}

// Explicit Euler on y' = J y is y_{k+1} = (I + dt J) y_k. Two conditions on dt:
//  - stability (the stability region of explicit Euler is the disc |1 + z| <= 1, Hairer and
//    Wanner, Solving Ordinary Differential Equations II, section IV.2): for each eigenvalue
//    lambda of J, |1 + dt lambda|^2 = 1 + 2 dt Re(lambda) + dt^2 |lambda|^2 < 1, that is
//    dt < -2 Re(lambda) / |lambda|^2 (only possible for Re(lambda) < 0; an eigenvalue with
//    Re(lambda) >= 0 grows in the continuous system too and sets no limit here);
//  - order: the interval predictor is cooperative in y = (lower, -upper) (J Metzler), and the
//    Euler map keeps the order of boxes (lower <= upper) when it is monotone, that is when
//    I + dt J >= 0 entrywise: dt <= 1 / max_i(-J_ii) (the off-diagonal entries are >= 0). For
//    J = -a < 0 (one state) the box turns inside out as soon as dt > 1/a, while Euler is
//    stable up to 2/a.
// The vertex term adds to the diagonal in a data-dependent way, so the limit is necessary, not
// sufficient; the integrator still checks every box it writes.
double euler_step_limit(const IntervalPredictor& predictor) {
  const Eigen::MatrixXd& M = predictor.linear_metzler();
  const Eigen::MatrixXd& N = predictor.linear_cross();
  const Eigen::Index n = M.rows();
  if (n == 0 || !M.allFinite() || !N.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd J(2 * n, 2 * n);
  J << M, N, N, M;
  double limit = std::numeric_limits<double>::infinity();
  const double most_negative = J.diagonal().minCoeff();
  if (most_negative < 0.0) limit = 1.0 / -most_negative;
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(J, /*computeEigenvectors=*/false);
  if (solver.info() == Eigen::Success) {
    for (const std::complex<double>& lambda : solver.eigenvalues()) {
      if (lambda.real() < 0.0) limit = std::min(limit, -2.0 * lambda.real() / std::norm(lambda));
    }
  }
  return limit;
}

void throw_euler_failure(const IntervalPredictor& predictor, double t, double dt, bool inverted) {
  const double limit = euler_step_limit(predictor);
  const std::string at = "at PredictionOptions::dt = " + format_4g(dt) + " s";
  const std::string what = inverted ? "the box turned inside out (lower > upper)"
                                    : "the bounds overflowed to infinity or NaN";
  const std::string guaranteed =
      "use PredictionOptions::integrator guaranteed (sound at any step)";
  if (std::isfinite(limit) && dt > limit) {
    // Half the limit: the vertex term and rounding need some room below it.
    throw ScaleError("explicit Euler is unstable " + at + ": " + what + " at t = " +
                         format_4g(t + dt) + " s; its linear part needs dt < " + format_4g(limit) +
                         " s (dt < 2|Re lambda| / |lambda|^2 for each eigenvalue lambda, and "
                         "dt <= 1 / max(-J_ii) to keep boxes ordered)",
                     guaranteed, 0.5 * limit);
  }
  throw ScaleError("explicit Euler " + at + ": " + what + " at t = " + format_4g(t + dt) +
                       " s (the predictor diverges, or its vertex term is too large for this "
                       "step)",
                   "shorten PredictionOptions::horizon, or " + guaranteed);
}

}  // namespace lpvbox::detail
