#include <lpvbox/errors.hpp>
#include <lpvbox/transform/metzler_split.hpp>
#include <lpvbox/transform/metzler_transform.hpp>
#include <lpvbox/validation/random_systems.hpp>

#include "../numerics/condition_number.hpp"
#include "../numerics/portable_uniform.hpp"
#include "../numerics/spectral_abscissa.hpp"
#include "../predictor/rotating/block_norm_bound.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace lpvbox::validation {
namespace {

using Rng = std::mt19937_64;

// Portable draws: std::uniform_real_distribution differs between standard libraries, so a
// seed would not give the same system everywhere.
double uniform(Rng& rng, double lo, double hi) {
  return lo + (hi - lo) * detail::uniform_unit(rng);
}
int integer(Rng& rng, int lo, int hi) {  // [lo, hi]
  return lo + static_cast<int>(rng() % static_cast<std::uint64_t>(hi - lo + 1));
}
bool chance(Rng& rng, double p) { return uniform(rng, 0.0, 1.0) < p; }

/// Entries nonzero with probability `density`, uniform in [lo, hi] where nonzero.
Eigen::MatrixXd sparse_random(Rng& rng, Eigen::Index rows, Eigen::Index cols, double density,
                              double lo, double hi) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i)
      if (chance(rng, density)) M(i, j) = uniform(rng, lo, hi);
  return M;
}

/// A well-conditioned basis, close enough to I that A0 keeps a usable transformation.
Eigen::MatrixXd random_basis(Rng& rng, Eigen::Index n) {
  for (;;) {
    const double spread = 0.6 / std::sqrt(static_cast<double>(n));
    const Eigen::MatrixXd V =
        Eigen::MatrixXd::Identity(n, n) + sparse_random(rng, n, n, 1.0, -spread, spread);
    if (detail::condition_number(V) <= 20.0) return V;
  }
}

/// V diag([[a, b], [-b, a]], ..., r) V^-1: pairs with a in [a_lo, a_hi] and |b| / |a| in
/// [ratio_lo, ratio_hi] (random sign), a real eigenvalue in [-3, -0.5] when n is odd.
Eigen::MatrixXd paired_centre(Rng& rng, Eigen::Index n, double a_lo, double a_hi, double ratio_lo,
                              double ratio_hi) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  Eigen::Index i = 0;
  for (; i + 1 < n; i += 2) {
    const double a = uniform(rng, a_lo, a_hi);
    const double b = uniform(rng, ratio_lo, ratio_hi) * -a * (chance(rng, 0.5) ? 1.0 : -1.0);
    J(i, i) = a;
    J(i + 1, i + 1) = a;
    J(i, i + 1) = b;
    J(i + 1, i) = -b;
  }
  if (i < n) J(i, i) = uniform(rng, -3.0, -0.5);
  const Eigen::MatrixXd V = random_basis(rng, n);
  return V * J * V.inverse();
}

Eigen::MatrixXd random_centre(Rng& rng, SystemFamily family, Eigen::Index n) {
  switch (family) {
    case SystemFamily::metzler: {
      // Strict row dominance: every Gershgorin disc lies left of -0.5.
      Eigen::MatrixXd A0 = sparse_random(rng, n, n, 0.6, 0.0, 1.0);
      for (Eigen::Index i = 0; i < n; ++i) {
        A0(i, i) = 0.0;
        A0(i, i) = -A0.row(i).sum() - uniform(rng, 0.5, 2.0);
      }
      return A0;
    }
    case SystemFamily::real_eigenvalues: {
      Eigen::VectorXd eigenvalues(n);
      for (Eigen::Index i = 0; i < n; ++i) eigenvalues(i) = uniform(rng, -3.0, -0.5);
      const Eigen::MatrixXd V = random_basis(rng, n);
      return V * eigenvalues.asDiagonal() * V.inverse();
    }
    case SystemFamily::complex_eigenvalues:
      // a + |b| < 0: the real-Jordan predictor's symmetric mode a +- |b| is Hurwitz.
      return paired_centre(rng, n, -3.0, -0.8, 0.15, 0.6);
    case SystemFamily::oscillatory:
      // |b| / |a| in [2, 10]: the static predictors' symmetric mode a + |b| > 0.
      return paired_centre(rng, n, -1.5, -0.5, 2.0, 10.0);
  }
  LPVBOX_DEMAND(false);
}

/// The raw (unscaled) shape of the uncertainty; `build` scales it by s.
struct UncertaintyShape {
  std::vector<Eigen::MatrixXd> vertices;  // polytope
  std::vector<AffineTerm> terms;          // affine (matrices unscaled)
  Eigen::MatrixXd below, above;           // interval: A0 - s below, A0 + s above

  UncertainDynamics build(DynamicsForm form, const Eigen::MatrixXd& A0, double s) const {
    switch (form) {
      case DynamicsForm::polytope: {
        std::vector<Eigen::MatrixXd> scaled;
        for (const auto& v : vertices) scaled.push_back(s * v);
        return UncertainDynamics::polytope(A0, std::move(scaled));
      }
      case DynamicsForm::affine: {
        // A(theta) = A + sum_j theta_j s M_j with A chosen so that the mean is A0.
        std::vector<AffineTerm> scaled = terms;
        Eigen::MatrixXd A = A0;
        for (auto& term : scaled) {
          term.matrix *= s;
          A -= 0.5 * (term.range_lower + term.range_upper) * term.matrix;
        }
        // A0 given: recomputing the mean would round, and could make a Metzler A0 lose it.
        return UncertainDynamics::affine(A, scaled, A0);
      }
      case DynamicsForm::interval:
        return UncertainDynamics::interval(A0 - s * below, A0 + s * above, A0);
    }
    LPVBOX_DEMAND(false);
  }
};

UncertaintyShape random_uncertainty(Rng& rng, DynamicsForm form, Eigen::Index n) {
  UncertaintyShape shape;
  switch (form) {
    case DynamicsForm::polytope: {
      const int count = integer(rng, 1, 4);
      for (int i = 0; i < count; ++i) {
        // Sometimes A0 itself is a vertex, as in the motivating example.
        shape.vertices.push_back(i == 0 && chance(rng, 1.0 / 3.0)
                                     ? Eigen::MatrixXd::Zero(n, n)
                                     : sparse_random(rng, n, n, 0.5, -1.0, 1.0));
      }
      break;
    }
    case DynamicsForm::affine: {
      const int count = integer(rng, 1, 3);
      for (int j = 0; j < count; ++j) {
        AffineTerm term;
        term.param = "p" + std::to_string(j + 1);
        term.range_lower = uniform(rng, -1.0, 0.5);
        term.range_upper = term.range_lower + uniform(rng, 0.2, 1.5);
        term.matrix = sparse_random(rng, n, n, 0.5, -1.0, 1.0);
        shape.terms.push_back(std::move(term));
      }
      break;
    }
    case DynamicsForm::interval:
      shape.below = sparse_random(rng, n, n, 0.6, 0.0, 1.0);
      shape.above = sparse_random(rng, n, n, 0.6, 0.0, 1.0);
      break;
  }
  return shape;
}

/// Abscissa of the predictor's symmetric mode M + N + Delta A_+ + Delta A_- in the coordinates
/// predict would use (the sum aggregation; max and max-lemma1 are never looser).
double symmetric_mode_abscissa(const UncertainDynamics& dynamics,
                               const MetzlerTransform& transform) {
  const UncertainDynamics moved = transform.apply(dynamics);
  return detail::spectral_abscissa(transform.metzler_part + transform.remainder +
                                   moved.delta_plus() + moved.delta_minus());
}

/// Abscissa of the rotating predictor's block-norm system D_b + Gamma (issue 18): the margin
/// that bounds it whatever the rotation's wrapping.
double block_norm_abscissa(const UncertainDynamics& dynamics, const MetzlerTransform& transform) {
  const UncertainDynamics moved = transform.apply(dynamics);
  const Eigen::Index n = dynamics.dimension();
  const detail::BlockNormBound norms(moved, Eigen::MatrixXd::Zero(n, 1), InputBounds::zero(1),
                                     transform.frame);
  return detail::spectral_abscissa(norms.linear());
}

/// Constant or piecewise-linear input bounds; a component is known exactly (lower == upper
/// throughout) with probability 1/5.
InputBounds random_input(Rng& rng, Eigen::Index m, bool time_varying, double horizon) {
  std::vector<double> times{0.0};
  if (time_varying) {
    // Samples up to about 0.8 of the horizon: the bounds then stay constant, as InputBounds
    // holds the last sample.
    while (times.back() < 0.8 * horizon) times.push_back(times.back() + uniform(rng, 0.1, 0.5));
  }
  Eigen::VectorXd centre(m);
  std::vector<bool> known(static_cast<std::size_t>(m));
  for (Eigen::Index i = 0; i < m; ++i) {
    centre(i) = uniform(rng, -0.5, 0.5);
    known[static_cast<std::size_t>(i)] = chance(rng, 0.2);
  }
  std::vector<Eigen::VectorXd> lower, upper;
  for (std::size_t k = 0; k < times.size(); ++k) {
    Eigen::VectorXd lo(m), hi(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      const double mid = centre(i) + (time_varying ? uniform(rng, -0.3, 0.3) : 0.0);
      const double half = known[static_cast<std::size_t>(i)] ? 0.0 : uniform(rng, 0.02, 0.4);
      lo(i) = mid - half;
      hi(i) = mid + half;
    }
    lower.push_back(lo);
    upper.push_back(hi);
  }
  return InputBounds::piecewise_linear(std::move(times), std::move(lower), std::move(upper));
}

}  // namespace

std::string_view to_string(SystemFamily family) {
  switch (family) {
    case SystemFamily::metzler:
      return "metzler";
    case SystemFamily::real_eigenvalues:
      return "real-eigenvalues";
    case SystemFamily::complex_eigenvalues:
      return "complex-eigenvalues";
    case SystemFamily::oscillatory:
      return "oscillatory";
  }
  return "unknown";
}

LpvSystem random_system(const RandomSystemSpec& spec, std::uint64_t seed) {
  const Eigen::Index n = spec.dimension;
  const Eigen::Index min_n = spec.family == SystemFamily::metzler ? 1 : 2;
  if (n < min_n || n > 8) {
    throw InputError("RandomSystemSpec::dimension: expected " + std::to_string(min_n) +
                     " to 8 for the " + std::string(to_string(spec.family)) + " family, got " +
                     std::to_string(n));
  }
  Rng rng(seed);
  // The static families were drawn with the static candidates: the same systems, seed for seed.
  const bool oscillatory = spec.family == SystemFamily::oscillatory;
  const TransformOptions static_only{.time_varying = oscillatory};

  // The centre, until choose_metzler_transform accepts it with a Hurwitz symmetric mode (and,
  // for the non-Metzler families, until it is indeed not Metzler).
  Eigen::MatrixXd A0;
  for (int attempt = 0;; ++attempt) {
    LPVBOX_DEMAND(attempt < 1000);
    A0 = random_centre(rng, spec.family, n);
    if (spec.family != SystemFamily::metzler && is_metzler(A0)) continue;
    try {
      const MetzlerTransform t = choose_metzler_transform(A0, static_only);
      if (t.symmetric_mode_abscissa < 0.0 && t.is_time_varying() == oscillatory) break;
    } catch (const NumericalError&) {
      // no usable change of coordinates for this draw: draw again
    }
  }

  // The uncertainty, halved until it uses at most half of the margin of M + N.
  const UncertaintyShape shape = random_uncertainty(rng, spec.form, n);
  double scale = 1.0;
  UncertainDynamics dynamics = shape.build(spec.form, A0, scale);
  for (int attempt = 0;; ++attempt) {
    LPVBOX_DEMAND(attempt < 60);
    const MetzlerTransform transform = choose_metzler_transform(dynamics.A0(), static_only);
    const double margin = -transform.symmetric_mode_abscissa;
    const double abscissa = oscillatory ? block_norm_abscissa(dynamics, transform)
                                        : symmetric_mode_abscissa(dynamics, transform);
    if (margin > 0.0 && abscissa <= -0.5 * margin) break;
    scale *= 0.5;
    dynamics = shape.build(spec.form, A0, scale);
  }

  Eigen::MatrixXd B;
  if (chance(rng, 0.5)) {
    B = Eigen::MatrixXd::Identity(n, n);
  } else {
    B = sparse_random(rng, n, integer(rng, 1, static_cast<int>(std::min<Eigen::Index>(3, n))), 0.7,
                      -1.0, 1.0);
  }
  static constexpr double steps[] = {0.01, 0.02, 0.05};
  const double horizon = uniform(rng, 1.0, 2.0);
  const double dt = steps[integer(rng, 0, 2)];
  InputBounds input = random_input(rng, B.cols(), spec.time_varying_input, horizon);

  Eigen::VectorXd x0_lower(n), x0_upper(n), center = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double mid = uniform(rng, -1.0, 1.0);
    const double half = chance(rng, 0.2) ? 0.0 : uniform(rng, 0.01, 0.3);
    x0_lower(i) = mid - half;
    x0_upper(i) = mid + half;
  }
  if (chance(rng, 0.5)) {
    for (Eigen::Index i = 0; i < n; ++i) center(i) = uniform(rng, -0.5, 0.5);
  }

  LpvSystem system(std::move(dynamics), std::move(B), std::move(input),
                   Box(std::move(x0_lower), std::move(x0_upper)), std::move(center));
  static constexpr const char* forms[] = {"polytope", "affine", "interval"};
  system.name = "random-" + std::string(to_string(spec.family)) + "-" +
                forms[static_cast<int>(spec.form)] + "-n" + std::to_string(n) +
                (spec.time_varying_input ? "-tv" : "") + "-seed" + std::to_string(seed);
  system.horizon = horizon;
  system.dt = dt;
  return system;
}

RandomSystemSpec suite_spec(std::size_t index) {
  RandomSystemSpec spec;
  // index = 3a + family: over 18 consecutive indices a takes 6 consecutive values, which give
  // the 3 forms with both kinds of input bounds.
  spec.family = static_cast<SystemFamily>(index % 3);
  spec.form = static_cast<DynamicsForm>((index / 3) % 3);
  spec.time_varying_input = (index / 9) % 2 == 1;
  // 8 and 7 are prime to 3, so every dimension meets every family.
  spec.dimension = spec.family == SystemFamily::metzler ? static_cast<Eigen::Index>(1 + index % 8)
                                                        : static_cast<Eigen::Index>(2 + index % 7);
  return spec;
}

RandomSystemSpec generic_spec(std::size_t index) {
  RandomSystemSpec spec = suite_spec(index);
  spec.dimension = static_cast<Eigen::Index>(2 + index % 7);
  return spec;
}

LpvSystem generic_system(std::size_t index, std::uint64_t first_seed) {
  LpvSystem system = random_system(generic_spec(index), first_seed + index);
  system.horizon = 3.0;
  return system;
}

}  // namespace lpvbox::validation
