#include <lpvbox/errors.hpp>
#include <lpvbox/integrator/euler_integrator.hpp>
#include <lpvbox/integrator/guaranteed_integrator.hpp>
#include <lpvbox/interval/interval_arithmetic.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/predictor/naive_predictor.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>

#include "novel_path.hpp"
#include "numerical_checks.hpp"
#include "prediction_detail.hpp"
#include "shared_memo.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lpvbox {
namespace {

constexpr double max_steps = 1e8;  // (K+1) x n x 2 doubles must fit in memory

template <typename Enum, std::size_t N>
Enum parse_enum(std::string_view text, std::string_view field, const Enum (&values)[N]) {
  std::string accepted;
  for (const Enum value : values) {
    if (text == to_string(value)) return value;
    accepted += (accepted.empty() ? "" : ", ") + std::string(to_string(value));
  }
  throw InputError(std::string(field) + ": expected one of " + accepted + ", got '" +
                   std::string(text) + "'");
}

}  // namespace

namespace detail {

CoordinateError coordinate_error(const MetzlerTransform& transform, const LpvSystem& system,
                                 const UncertainDynamics* dynamics) {
  const Eigen::Index n = transform.S.rows();
  const detail::TransformError own =
      detail::transform_error(transform, detail::ill_conditioned_hint);
  const UncertainDynamics& d = dynamics != nullptr ? *dynamics : system.dynamics();
  Eigen::MatrixXd A_abs = d.hull().lower.cwiseAbs().cwiseMax(d.hull().upper.cwiseAbs());
  if (!d.vertices().empty()) {
    Eigen::MatrixXd vertex_abs = Eigen::MatrixXd::Zero(n, n);
    for (const auto& v : d.vertices()) vertex_abs = vertex_abs.cwiseMax(v.cwiseAbs());
    A_abs = A_abs.cwiseMax(d.A0().cwiseAbs() + vertex_abs);
  }
  double d_max = 0.0;
  const Eigen::MatrixXd& lower = system.input().lower_samples();
  const Eigen::MatrixXd& upper = system.input().upper_samples();
  for (Eigen::Index k = 0; k < lower.cols(); ++k)
    d_max = std::max(d_max, lower.col(k).cwiseAbs().maxCoeff());
  for (Eigen::Index k = 0; k < upper.cols(); ++k)
    d_max = std::max(d_max, upper.col(k).cwiseAbs().maxCoeff());
  return detail::coordinate_error(transform, own, A_abs, system.B().cwiseAbs(), d_max);
}

namespace {

/// A centre that moves by rounding only (a shift below 1e-9 of the largest entry, the affine
/// form's A0 against its corners' mean) would double the cost for nothing.
bool moves_by_rounding_only(const Eigen::MatrixXd& shift, double scale) {
  return !(shift.cwiseAbs().maxCoeff() > 1e-9 * scale);
}

}  // namespace

std::optional<Recentred> recentred_at_centroid(const UncertainDynamics& dynamics) {
  if (dynamics.form() == DynamicsForm::interval) {
    // The same box about its midpoint: nothing is rounded but A0 (kept inside the box).
    const IntervalMatrix& box = dynamics.hull();
    Eigen::MatrixXd middle = (box.lower + 0.5 * (box.upper - box.lower)).cwiseMax(box.lower).cwiseMin(box.upper);
    const double scale = std::max(box.lower.cwiseAbs().maxCoeff(), box.upper.cwiseAbs().maxCoeff());
    if (moves_by_rounding_only(middle - dynamics.A0(), scale)) return std::nullopt;
    Eigen::MatrixXd none = Eigen::MatrixXd::Zero(middle.rows(), middle.cols());
    return Recentred{UncertainDynamics::interval(box.lower, box.upper, std::move(middle)), std::move(none)};
  }
  if (dynamics.vertices().empty()) return std::nullopt;
  const std::vector<Eigen::MatrixXd>& vertices = dynamics.vertices();
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(dynamics.A0().rows(), dynamics.A0().cols());
  for (const Eigen::MatrixXd& v : vertices) mean += v;
  mean /= static_cast<double>(vertices.size());  // any matrix: it cancels exactly
  double scale = dynamics.A0().cwiseAbs().maxCoeff();
  for (const Eigen::MatrixXd& v : vertices) scale = std::max(scale, v.cwiseAbs().maxCoeff());
  if (moves_by_rounding_only(mean, scale)) return std::nullopt;
  Eigen::MatrixXd centre = dynamics.A0() + mean;
  if (!centre.allFinite()) return std::nullopt;  // extreme entries (issue 24): the model's own only
  std::vector<Eigen::MatrixXd> moved;
  Eigen::MatrixXd largest = Eigen::MatrixXd::Zero(centre.rows(), centre.cols());
  for (const Eigen::MatrixXd& v : vertices) {
    moved.push_back(v - mean);
    if (!moved.back().allFinite()) return std::nullopt;
    largest = largest.cwiseMax(moved.back().cwiseAbs());
  }
  // Each of the two sums is rounded once: fl(a + b) = (a + b)(1 + e), |e| <= u, so the
  // computed vertex is within u/(1 - u) (|A_c| + |Delta A_i'|) of the exact one; 2u covers it
  // (additions are exact in the subnormal range, so no underflow term).
  Eigen::MatrixXd error = (2.0 * rounding::unit) * (centre.cwiseAbs() + largest);
  if (!error.allFinite()) return std::nullopt;
  return Recentred{UncertainDynamics::polytope(std::move(centre), std::move(moved)), std::move(error)};
}

void map_rows(const Eigen::MatrixXd& S, const TimeSeries& z_lower, const TimeSeries& z_upper,
              TimeSeries& lower, TimeSeries& upper) {
  const Eigen::MatrixXd Sp = positive_part(S), Sm = negative_part(S);
  lower = z_lower * Sp.transpose() - z_upper * Sm.transpose();
  upper = z_upper * Sp.transpose() - z_lower * Sm.transpose();
}

void add_centre(TimeSeries& lower, TimeSeries& upper, const Eigen::VectorXd& c, bool outward) {
  lower.rowwise() += c.transpose();
  upper.rowwise() += c.transpose();
  if (!outward) return;
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    if (c(i) == 0.0) continue;  // exact
    for (Eigen::Index k = 0; k < lower.rows(); ++k) {
      lower(k, i) = rounding::down(lower(k, i));
      upper(k, i) = rounding::up(upper(k, i));
    }
  }
}

Box shifted_initial_box(const LpvSystem& system, bool outward) {
  const Eigen::VectorXd& c = system.center();
  Box shifted{system.x0().lower - c, system.x0().upper - c};  // x - x_c
  if (outward) {
    for (Eigen::Index i = 0; i < c.size(); ++i) {
      if (c(i) == 0.0) continue;  // exact
      shifted.lower(i) = rounding::down(shifted.lower(i));
      shifted.upper(i) = rounding::up(shifted.upper(i));
    }
  }
  return shifted;
}

TransformError transform_error(const MetzlerTransform& transform, const std::string& hint) {
  const Eigen::MatrixXd& P = transform.S_inverse;
  const Eigen::MatrixXd& S = transform.S;
  const Eigen::Index n = S.rows();
  const int m = static_cast<int>(n);
  const Eigen::MatrixXd Pa = P.cwiseAbs(), Sa = S.cwiseAbs();
  // R = I - P S; entries of Q - S = S R (I - R)^{-1} are at most ||S|| ||R|| / (1 - ||R||).
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(n, n) - P * S;
  const double r = (R.cwiseAbs() + rounding::gamma(m + 1) * Pa * Sa).rowwise().sum().maxCoeff();
  if (!(r < 0.5)) {
    throw NumericalError("the change of coordinates is too ill-conditioned for guaranteed "
                         "bounds (||I - S^-1 S|| = " + std::to_string(r) + ")" + hint);
  }
  TransformError e;
  e.delta = Sa.rowwise().sum().maxCoeff() * r / (1.0 - r) * (1.0 + 1e-10);
  e.back_rows = (rounding::gamma(2 * m + 2) * Sa.rowwise().sum()).array() + e.delta * static_cast<double>(n);
  return e;
}

CoordinateError coordinate_error(const MetzlerTransform& transform, const TransformError& own,
                                 const Eigen::MatrixXd& A_abs, const Eigen::MatrixXd& B_abs,
                                 double d_max) {
  const Eigen::Index n = transform.S.rows();
  const int m = static_cast<int>(n);
  const Eigen::MatrixXd Pa = transform.S_inverse.cwiseAbs(), Sa = transform.S.cwiseAbs();
  const Eigen::MatrixXd PA = Pa * A_abs;
  CoordinateError e;
  e.state_rows = (rounding::gamma(2 * m + 2) * (PA * Sa) +
                  own.delta * PA * Eigen::MatrixXd::Ones(n, n)).rowwise().sum() * (1.0 + 1e-10);
  const int inputs = static_cast<int>(B_abs.cols());
  e.input_pad = rounding::gamma(inputs + 2) * (Pa * B_abs).rowwise().sum() * d_max;
  e.forward_rows = rounding::gamma(2 * m + 2) * Pa.rowwise().sum();
  e.back_rows = own.back_rows;
  return e;
}

std::unique_ptr<Integrator> make_integrator(IntegratorKind kind, Eigen::Index n) {
  switch (kind) {
    case IntegratorKind::euler: return std::make_unique<EulerIntegrator>(n);
    case IntegratorKind::guaranteed: return std::make_unique<GuaranteedIntegrator>(n);
  }
  LPVBOX_DEMAND(false);
}

Trajectory integrate(const IntervalPredictor& predictor, Integrator& integrator, const Box& z0,
                     double dt, Eigen::Index steps) {
  const Eigen::Index n = z0.size();
  integrator.reset();  // a new run: nothing carried over from another predictor or box
  Trajectory out;
  out.lower.resize(steps + 1, n);
  out.upper.resize(steps + 1, n);
  Eigen::VectorXd lo = z0.lower, hi = z0.upper;
  out.lower.row(0) = lo.transpose();
  out.upper.row(0) = hi.transpose();
  if (integrator.encloses_steps()) {
    out.tube_lower.emplace(steps, n);
    out.tube_upper.emplace(steps, n);
    Eigen::VectorXd tube_lo(n), tube_hi(n);
    for (Eigen::Index k = 0; k < steps; ++k) {
      integrator.step_enclosed(predictor, static_cast<double>(k) * dt, dt, lo, hi, tube_lo, tube_hi);
      out.lower.row(k + 1) = lo.transpose();
      out.upper.row(k + 1) = hi.transpose();
      out.tube_lower->row(k) = tube_lo.transpose();
      out.tube_upper->row(k) = tube_hi.transpose();
    }
  } else {
    for (Eigen::Index k = 0; k < steps; ++k) {
      integrator.step(predictor, static_cast<double>(k) * dt, dt, lo, hi);
      out.lower.row(k + 1) = lo.transpose();
      out.upper.row(k + 1) = hi.transpose();
    }
  }
  return out;
}

}  // namespace detail

namespace {

/// Whether a kept (A0, options) is the one asked for, by the exact bits of A0.
bool same_key(const Eigen::MatrixXd& kept_A0, const TransformOptions& kept, const Eigen::MatrixXd& A0,
              const TransformOptions& options) {
  return kept_A0.rows() == A0.rows() && kept_A0.cols() == A0.cols() &&
         std::memcmp(kept_A0.data(), A0.data(), static_cast<std::size_t>(A0.size()) * sizeof(double)) == 0 &&
         kept.max_condition_number == options.max_condition_number &&
         kept.tolerance == options.tolerance && kept.time_varying == options.time_varying;
}

detail::BitsKey transform_key(const Eigen::MatrixXd& A0, const TransformOptions& options) {
  detail::BitsKey key;
  key.add(options.max_condition_number).add(options.tolerance).add(options.time_varying ? 1.0 : 0.0).add(A0);
  return key;
}

}  // namespace

struct PredictionCache::Impl {
  struct Transform {
    Eigen::MatrixXd A0;
    TransformOptions options;
    std::shared_ptr<const MetzlerTransform> transform;
  };
  struct Kept {
    IntegratorKind kind;
    Eigen::Index dimension;
    int slot;
    std::unique_ptr<Integrator> integrator;
  };
  struct Bases {
    Eigen::MatrixXd A0;
    TransformOptions options;
    std::shared_ptr<const std::vector<MetzlerTransform>> bases;
  };
  static constexpr std::size_t max_transforms = 256;
  std::vector<Transform> transforms;
  std::vector<Bases> bases;
  std::vector<Kept> integrators;
  std::vector<std::unique_ptr<detail::RunMemos>> run_memos;  // per basis slot
};

namespace detail {
RunMemos& PredictionCacheAccess::run_memos(PredictionCache& cache, int slot) {
  LPVBOX_DEMAND(slot >= 0);
  auto& memos = cache.impl_->run_memos;
  while (memos.size() <= static_cast<std::size_t>(slot))
    memos.push_back(std::make_unique<RunMemos>());
  return *memos[static_cast<std::size_t>(slot)];
}
}  // namespace detail

PredictionCache::PredictionCache() : impl_(std::make_unique<Impl>()) {}
PredictionCache::~PredictionCache() = default;
PredictionCache::PredictionCache(PredictionCache&&) noexcept = default;
PredictionCache& PredictionCache::operator=(PredictionCache&&) noexcept = default;

std::shared_ptr<const MetzlerTransform> PredictionCache::metzler_transform(const Eigen::MatrixXd& A0,
                                                                           const TransformOptions& options) {
  for (const Impl::Transform& t : impl_->transforms) {
    if (same_key(t.A0, t.options, A0, options)) return t.transform;
  }
  // Then the process's: choose_metzler_transform is a function of A0 and the options alone,
  // so every cache (every thread, every call of predict_traffic) shares what was chosen, by
  // the exact bits.
  static detail::SharedMemo<MetzlerTransform> shared(4096);
  detail::BitsKey key = transform_key(A0, options);
  std::shared_ptr<const MetzlerTransform> transform = shared.find(key);
  if (!transform) {
    transform = std::make_shared<const MetzlerTransform>(choose_metzler_transform(A0, options));
    shared.insert(std::move(key), transform);
  }
  if (impl_->transforms.size() == Impl::max_transforms) impl_->transforms.clear();
  impl_->transforms.push_back({A0, options, transform});
  return transform;
}

std::shared_ptr<const std::vector<MetzlerTransform>> PredictionCache::intersection_bases(
    const Eigen::MatrixXd& A0, const TransformOptions& options) {
  for (const Impl::Bases& b : impl_->bases) {
    if (same_key(b.A0, b.options, A0, options)) return b.bases;
  }
  static detail::SharedMemo<std::vector<MetzlerTransform>> shared(1024);
  detail::BitsKey key = transform_key(A0, options);
  std::shared_ptr<const std::vector<MetzlerTransform>> bases = shared.find(key);
  if (!bases) {
    bases = std::make_shared<const std::vector<MetzlerTransform>>(lpvbox::intersection_bases(A0, options));
    shared.insert(std::move(key), bases);
  }
  if (impl_->bases.size() == Impl::max_transforms) impl_->bases.clear();
  impl_->bases.push_back({A0, options, bases});
  return bases;
}

Integrator& PredictionCache::integrator(IntegratorKind kind, Eigen::Index dimension, int slot) {
  for (const Impl::Kept& k : impl_->integrators) {
    if (k.kind == kind && k.dimension == dimension && k.slot == slot) return *k.integrator;
  }
  impl_->integrators.push_back({kind, dimension, slot, detail::make_integrator(kind, dimension)});
  return *impl_->integrators.back().integrator;
}

std::string_view to_string(Method method) {
  switch (method) {
    case Method::novel: return "novel";
    case Method::naive: return "naive";
    case Method::subdivision: return "subdivision";
  }
  return "unknown";
}

std::string_view to_string(IntegratorKind integrator) {
  switch (integrator) {
    case IntegratorKind::guaranteed: return "guaranteed";
    case IntegratorKind::euler: return "euler";
  }
  return "unknown";
}

std::string_view to_string(Aggregation aggregation) {
  switch (aggregation) {
    case Aggregation::sum: return "sum";
    case Aggregation::max: return "max";
    case Aggregation::max_lemma1: return "max-lemma1";
  }
  return "unknown";
}

std::string_view to_string(Coordinates coordinates) {
  switch (coordinates) {
    case Coordinates::intersect: return "intersect";
    case Coordinates::single: return "single";
  }
  return "unknown";
}

Coordinates parse_coordinates(std::string_view text, std::string_view field) {
  static constexpr Coordinates values[] = {Coordinates::intersect, Coordinates::single};
  return parse_enum(text, field, values);
}

Method parse_method(std::string_view text, std::string_view field) {
  static constexpr Method values[] = {Method::novel, Method::naive, Method::subdivision};
  return parse_enum(text, field, values);
}

IntegratorKind parse_integrator(std::string_view text, std::string_view field) {
  static constexpr IntegratorKind values[] = {IntegratorKind::guaranteed, IntegratorKind::euler};
  return parse_enum(text, field, values);
}

Aggregation parse_aggregation(std::string_view text, std::string_view field) {
  static constexpr Aggregation values[] = {Aggregation::sum, Aggregation::max,
                                           Aggregation::max_lemma1};
  return parse_enum(text, field, values);
}

Eigen::Index Prediction::index_at(double time) const {
  LPVBOX_DEMAND(t.size() > 0 && dt > 0.0);
  const double k = std::round(time / dt);
  return static_cast<Eigen::Index>(std::clamp(k, 0.0, static_cast<double>(steps())));
}

Eigen::Index step_count(double horizon, double dt) {
  if (!std::isfinite(dt) || dt <= 0.0) {
    throw InputError("dt: expected a number > 0, got " + std::to_string(dt));
  }
  if (!std::isfinite(horizon) || horizon <= 0.0) {
    throw InputError("horizon: expected a number > 0, got " + std::to_string(horizon));
  }
  const double steps = std::ceil(horizon / dt * (1.0 - 1e-9));
  if (steps > max_steps) {
    throw InputError("horizon / dt: expected at most " + std::to_string(max_steps) +
                     " steps, got " + std::to_string(steps) + " (increase dt or shorten the horizon)");
  }
  return static_cast<Eigen::Index>(steps);
}

namespace {

/// predict() with the integrator and the change of coordinates from `cache` when given, fresh
/// ones otherwise (the same values: both are functions of their inputs only).
Prediction predict_with(const LpvSystem& system, const PredictionOptions& options, PredictionCache* cache) {
  Prediction p;
  p.name = system.name;
  p.state_names = system.state_names;
  p.method = options.method;
  p.integrator = options.integrator;
  p.aggregation = options.aggregation;
  p.dt = options.dt.value_or(system.dt);
  const Eigen::Index steps = step_count(options.horizon.value_or(system.horizon), p.dt);
  p.t.resize(steps + 1);
  for (Eigen::Index k = 0; k <= steps; ++k) p.t(k) = static_cast<double>(k) * p.dt;

  if (options.method == Method::subdivision) {
    detail::predict_subdivision(system, options, steps, p);
    return p;
  }

  const Eigen::Index n = system.state_dimension();
  const Eigen::VectorXd& c = system.center();
  const bool outward = options.integrator == IntegratorKind::guaranteed;  // rounding counts
  const Box shifted_x0 = detail::shifted_initial_box(system, outward);
  detail::require_finite(shifted_x0, "the initial box x0 - center");
  detail::require_finite_predictor_data(system.dynamics(), system.B(), shifted_x0, false);
  std::unique_ptr<Integrator> fresh;
  if (cache == nullptr) fresh = detail::make_integrator(options.integrator, n);
  Integrator* integrator = cache != nullptr ? &cache->integrator(options.integrator, n) : fresh.get();

  detail::Trajectory run;
  if (options.method == Method::naive) {
    const NaivePredictor predictor(system.dynamics().hull(), system.B(), system.input());
    run = detail::integrate(predictor, *integrator, shifted_x0, p.dt, steps);
  } else {
    // With Coordinates::intersect (guaranteed only: euler's boxes are not sound, so they
    // need not intersect) the bases come with the chosen one first.
    const bool intersect =
        options.coordinates == Coordinates::intersect && options.integrator == IntegratorKind::guaranteed;
    std::shared_ptr<const std::vector<MetzlerTransform>> bases, centred_bases;
    std::shared_ptr<const MetzlerTransform> kept;
    MetzlerTransform computed;
    const Eigen::MatrixXd& A0 = system.dynamics().A0();
    // The polytope about its centroid as a second decomposition (issue 23): A0 may be far from
    // the middle of the set (a vertex, or outside it), which the vertex term then pays for.
    std::optional<detail::Recentred> centred;
    if (intersect) centred = detail::recentred_at_centroid(system.dynamics());
    if (intersect && cache != nullptr) {
      bases = cache->intersection_bases(A0, options.transform);
    } else if (cache != nullptr) {
      kept = cache->metzler_transform(A0, options.transform);
    } else {
      // Without a cache: the bases from one set of candidates (each built once), kept as a
      // list only when further ones apply.
      if (intersect) {
        std::vector<MetzlerTransform> all = intersection_bases(A0, options.transform);
        if (all.size() > 1) {
          bases = std::make_shared<const std::vector<MetzlerTransform>>(std::move(all));
        } else {
          computed = std::move(all.front());
        }
      } else {
        computed = choose_metzler_transform(A0, options.transform);
      }
    }
    if (centred) {
      // A second decomposition only adds: where its centre has no usable coordinates (defective,
      // overflowing, or no stable basis), it is left out and the model's own runs as before.
      const Eigen::MatrixXd& centre = centred->dynamics.A0();
      // Its complex-pair bases (rotating, real-Jordan) only where the model's own centre has
      // one: beside a Metzler or real-spectrum A0 the centroid's rotating basis, the dearest,
      // moved one width at 3 s of the 134 such systems of measure_generic, by 2.7 %
      // (docs/benchmarks.md, "The bases that pay").
      TransformOptions centre_options = options.transform;
      const auto complex_pair = [](const MetzlerTransform& t) {
        return t.method == TransformMethod::rotating || t.method == TransformMethod::real_jordan;
      };
      if (!(bases ? std::any_of(bases->begin(), bases->end(), complex_pair)
                  : complex_pair(computed)))
        centre_options.time_varying = false;
      try {
        centred_bases = cache != nullptr ? cache->intersection_bases(centre, centre_options)
                                         : std::make_shared<const std::vector<MetzlerTransform>>(
                                               intersection_bases(centre, centre_options));
      } catch (const NumericalError&) {
        centred_bases = nullptr;
      } catch (const InputError&) {
        centred_bases = nullptr;
      }
      if (centred_bases && !(centred_bases->front().symmetric_mode_abscissa < 0.0)) centred_bases = nullptr;
    }
    if (centred_bases) {
      if (!bases) {
        bases = std::make_shared<const std::vector<MetzlerTransform>>(1, computed);
      }
    }
    const MetzlerTransform& transform = bases ? bases->front() : kept ? *kept : computed;
    if (bases && (bases->size() > 1 || centred_bases)) {
      // The model's own bases, then those of the centroid's decomposition; beside the
      // centroid's, the model's own further bases changed no measured width, so only its
      // chosen one runs then (which keeps the result within the one-basis prediction).
      std::vector<detail::IntersectionBasis> runs;
      for (const MetzlerTransform& t : *bases) {
        runs.push_back({&t, nullptr, nullptr});
        if (centred_bases) break;
      }
      if (centred_bases) {
        // Of the centroid's bases, a static real-Jordan one (chosen or further) stays out beside
        // its rotating one, as among further bases (the same S, the coupling the rotation
        // removes), and a further Schur basis does not run: over the 200 systems of
        // measure_generic leaving them out moved one width at 3 s, by 0.2 % (the Schur basis
        // none).
        const bool rotating =
            std::any_of(centred_bases->begin(), centred_bases->end(),
                        [](const MetzlerTransform& t) { return t.is_time_varying(); });
        for (const MetzlerTransform& t : *centred_bases) {
          if ((t.method == TransformMethod::schur && &t != &centred_bases->front()) ||
              (rotating && t.method == TransformMethod::real_jordan)) {
            continue;
          }
          runs.push_back({&t, &centred->dynamics, &centred->model_error});
        }
      }
      std::vector<std::unique_ptr<Integrator>> fresh_extra;
      std::vector<Integrator*> integrators{integrator};
      for (std::size_t j = 1; j < runs.size(); ++j) {
        if (cache != nullptr) {
          integrators.push_back(&cache->integrator(options.integrator, n, static_cast<int>(j)));
        } else {
          fresh_extra.push_back(detail::make_integrator(options.integrator, n));
          integrators.push_back(fresh_extra.back().get());
        }
      }
      std::vector<detail::RunMemos*> memos;
      if (cache != nullptr) {
        for (std::size_t j = 0; j < runs.size(); ++j)
          memos.push_back(&detail::PredictionCacheAccess::run_memos(*cache, static_cast<int>(j)));
      }
      std::vector<std::size_t> used;
      run =
          detail::integrate_intersected(runs, system, options.aggregation, integrators, shifted_x0,
                                        p.dt, steps, &used, cache != nullptr ? &memos : nullptr);
      const std::size_t own_count = runs.size() - (centred_bases ? centred_bases->size() : 0);
      for (const std::size_t j : used) {
        if (j > 0) p.intersected_with.push_back(runs[j].transform->method);
        if (j >= own_count) p.recentred = true;
      }
    } else if (transform.changes_coordinates()) {
      // z = S^-1 (x - x_c): A0, every Delta A_i and B are transformed; the initial box by
      // eq. (Interval1), which is exact for each coordinate (mapping two corners is not).
      const UncertainDynamics dynamics = transform.apply(system.dynamics());
      const Eigen::MatrixXd B = transform.S_inverse * system.B();
      Box z0 = multiply(transform.S_inverse, shifted_x0);
      detail::require_finite_predictor_data(dynamics, B, z0, /*transformed=*/true);
      std::optional<detail::CoordinateError> error;
      if (outward) {
        error = detail::coordinate_error(transform, system);
        detail::pad_initial_z_box(error->forward_rows, shifted_x0, z0.lower, z0.upper);
      }
      if (transform.is_time_varying()) {
        // w = R(t)^T z, mapped back to z by R(t) row by row (issue 18).
        run = detail::integrate_rotating(
            transform, dynamics, B, system.input(), options.aggregation, error ? &*error : nullptr,
            *integrator, z0, p.dt, steps,
            cache != nullptr ? &detail::PredictionCacheAccess::run_memos(*cache, 0) : nullptr);
      } else {
        PolytopicPredictor predictor(dynamics, B, system.input(), options.aggregation);
        if (error) predictor.widen_for_model_error(error->state_rows, error->input_pad);
        run = detail::integrate(predictor, *integrator, z0, p.dt, steps);
      }
      // Back to x - x_c by eq. (Interval1), all rows at once: x = S z.
      TimeSeries lower, upper;
      const auto back = [&](TimeSeries& lo, TimeSeries& hi) {
        // (The pad uses the norm of z: the rows are replaced after.)
        detail::map_back(transform.S, error ? &error->back_rows : nullptr, lo, hi, lower, upper);
        lo = std::move(lower);
        hi = std::move(upper);
      };
      back(run.lower, run.upper);
      if (run.tube_lower) back(*run.tube_lower, *run.tube_upper);
    } else {
      const PolytopicPredictor predictor(system.dynamics(), system.B(), system.input(),
                                         options.aggregation);
      run = detail::integrate(predictor, *integrator, shifted_x0, p.dt, steps);
    }
    if (bases || kept) {
      p.transform = transform;
    } else {
      p.transform = std::move(computed);
    }
  }
  p.lower = std::move(run.lower);
  p.upper = std::move(run.upper);
  detail::add_centre(p.lower, p.upper, c, outward);
  if (run.tube_lower) {
    detail::add_centre(*run.tube_lower, *run.tube_upper, c, outward);
    p.tube_lower = std::move(run.tube_lower);
    p.tube_upper = std::move(run.tube_upper);
  }
  detail::require_finite_bounds(p.lower, p.upper, options.method);
  // Never an inverted box (issue 24): lower > upper would claim that no trajectory exists.
  if (!detail::is_ordered(p.lower, p.upper) ||
      (p.tube_lower && !detail::is_ordered(*p.tube_lower, *p.tube_upper))) {
    throw detail::ScaleError(
        "the bounds came out inverted (lower > upper): rounding at this "
        "scale of the model's entries",
        "rescale the model (units that bring its entries nearer 1)");
  }
  return p;
}

}  // namespace

namespace {

/// predict_with(), its scale errors turned into an InputError or a NumericalError, as the size
/// of the model's entries says (issue 24).
Prediction predict_checked(const LpvSystem& system, const PredictionOptions& options,
                           PredictionCache* cache) {
  try {
    return predict_with(system, options, cache);
  } catch (const detail::ScaleError& e) {
    detail::rethrow_scale_error(e, system, options.dt.value_or(system.dt),
                                options.horizon.value_or(system.horizon));
  }
}

}  // namespace

Prediction predict(const LpvSystem& system, const PredictionOptions& options) {
  return predict_checked(system, options, nullptr);
}

Prediction predict(const LpvSystem& system, const PredictionOptions& options, PredictionCache& cache) {
  return predict_checked(system, options, &cache);
}

}  // namespace lpvbox
