#include "run_model.hpp"

#include "../../prediction_detail.hpp"

#include <lpvbox/errors.hpp>
#include <lpvbox/interval/rounding.hpp>

#include <algorithm>
#include <cmath>

namespace lpvbox::highway::detail {

ModelRun run_model(const LpvSystem& system, const HighwayPredictionOptions& options,
                   bool time_invariant_parameters, double dt, Eigen::Index steps, PredictionCache* cache) {
  PredictionOptions po;
  po.method = options.method;
  if (po.method == Method::subdivision && !time_invariant_parameters) po.method = Method::novel;
  po.integrator = options.integrator;
  po.aggregation = options.aggregation;
  po.dt = dt;
  po.horizon = static_cast<double>(steps) * dt;
  po.split = options.split;
  Prediction p = cache != nullptr ? predict(system, po, *cache) : predict(system, po);
  LPVBOX_DEMAND(p.steps() == steps);
  ModelRun run;
  run.method = po.method;
  run.lower = std::move(p.lower);
  run.upper = std::move(p.upper);
  if (p.tube_lower) {
    run.tube_lower = std::move(*p.tube_lower);
    run.tube_upper = std::move(*p.tube_upper);
  } else {
    run.tube_lower = run.lower.topRows(steps).cwiseMin(run.lower.bottomRows(steps));
    run.tube_upper = run.upper.topRows(steps).cwiseMax(run.upper.bottomRows(steps));
  }
  return run;
}

}  // namespace lpvbox::highway::detail

#include <lpvbox/interval/interval_arithmetic.hpp>

#include "../../model/affine_vertices.hpp"

#include <cstring>
#include <string>

namespace lpvbox::highway::detail {

const lpvbox::detail::TransformError& remembered_rows(const MetzlerTransform& transform,
                                                      const char* hint) {
  struct Entry {
    Eigen::MatrixXd S, S_inverse;
    lpvbox::detail::TransformError rows;
    bool filled = false;
  };
  constexpr std::size_t slots = 4;
  thread_local std::array<Entry, slots> entries;
  thread_local std::size_t next = 0;
  const auto same_bits = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() &&
           std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
  };
  for (const Entry& entry : entries) {
    if (entry.filled && same_bits(entry.S, transform.S) && same_bits(entry.S_inverse, transform.S_inverse)) {
      return entry.rows;
    }
  }
  Entry& entry = entries[next];
  next = (next + 1) % slots;
  entry.filled = false;  // until filled (transform_error may throw)
  entry.S = transform.S;
  entry.S_inverse = transform.S_inverse;
  entry.rows = lpvbox::detail::transform_error(transform, hint);
  entry.filled = true;
  return entry.rows;
}

PieceError coordinate_error_2(const MetzlerTransform& transform,
                              const lpvbox::detail::TransformError& own,
                              const Eigen::Matrix2d& A_abs, double d_max) {
  const Eigen::Matrix2d Pa = transform.S_inverse.cwiseAbs(), Sa = transform.S.cwiseAbs();
  Eigen::Matrix2d PA;
  for (Eigen::Index i = 0; i < 2; ++i) {
    for (Eigen::Index j = 0; j < 2; ++j) PA(i, j) = Pa(i, 0) * A_abs(0, j) + Pa(i, 1) * A_abs(1, j);
  }
  const double g = rounding::gamma(2 * 2 + 2), g_input = rounding::gamma(2 + 2);
  PieceError e;
  for (Eigen::Index i = 0; i < 2; ++i) {
    // gamma (PA Sa) + delta PA 1 1^T, summed over the row.
    double row[2];
    for (Eigen::Index j = 0; j < 2; ++j) {
      row[j] = g * (PA(i, 0) * Sa(0, j) + PA(i, 1) * Sa(1, j)) +
               own.delta * (PA(i, 0) * 1.0 + PA(i, 1) * 1.0);
    }
    e.state_rows(i) = (row[0] + row[1]) * (1.0 + 1e-10);
    // gamma(m + 2) (|P| I) 1 d_max.
    e.input_pad(i) =
        g_input * ((Pa(i, 0) * 1.0 + Pa(i, 1) * 0.0) + (Pa(i, 0) * 0.0 + Pa(i, 1) * 1.0)) * d_max;
  }
  return e;
}

namespace {
constexpr const char* lateral_hint = " (highway lateral model)";

/// lpvbox::multiply(A, x) (eq. Interval1) for a 2 x 2 A: the operations of its Eigen products
/// (lemma1_product), without heap temporaries.
void multiply_2(const Eigen::MatrixXd& A, const Box& x, Eigen::Ref<Eigen::VectorXd> lower,
                Eigen::Ref<Eigen::VectorXd> upper) {
  LPVBOX_DEMAND(A.rows() == 2 && A.cols() == 2 && x.size() == 2);
  const Eigen::Matrix2d plus = positive_part(A), minus = negative_part(A);
  lpvbox::detail::lemma1_product(plus.data(), minus.data(), 2, 2, x.lower.data(), x.upper.data(),
                                 lower, upper);
}

/// z0 = S^-1 x0 as predict() maps the initial box: eq. (Interval1), and with `outward`
/// (guaranteed) widened by its rounding, gamma(2n + 2) |S^-1| 1 ||x0||_inf per row.
void initial_z_box(const MetzlerTransform& transform, const Box& x0, bool outward,
                   Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper) {
  multiply_2(transform.S_inverse, x0, lower, upper);
  if (!outward) return;
  const Eigen::Vector2d forward =
      rounding::gamma(2 * 2 + 2) * transform.S_inverse.cwiseAbs().rowwise().sum();
  const double norm = std::max(x0.lower.cwiseAbs().maxCoeff(), x0.upper.cwiseAbs().maxCoeff());
  for (Eigen::Index i = 0; i < 2; ++i) {
    const double pad = forward(i) * norm + rounding::underflow(8);
    lower(i) = rounding::down(lower(i) - pad);
    upper(i) = rounding::up(upper(i) + pad);
  }
}
}  // namespace

FixedBasisRunner::FixedBasisRunner(std::shared_ptr<const MetzlerTransform> transform, const Box& x0,
                                   Integrator& integrator, IntegratorKind kind)
    : transform_(std::move(transform)),
      integrator_(&integrator),
      guaranteed_integrator_(dynamic_cast<GuaranteedIntegrator*>(&integrator)),
      guaranteed_(kind == IntegratorKind::guaranteed),
      S_plus_(positive_part(transform_->S)),
      S_minus_(negative_part(transform_->S)) {
  LPVBOX_DEMAND(x0.size() == 2 && transform_->S.rows() == 2 && transform_->S.cols() == 2);
  initial_z_box(*transform_, x0, guaranteed_, z_lower_, z_upper_);
  if (guaranteed_) {
    // back_rows depends on S and S^-1 only (coordinate_error's other rows are the piece's):
    // remembered for the last few transforms, by the exact bits of S and S^-1.
    back_rows_ = remembered_rows(*transform_, lateral_hint).back_rows;
  }
}

const PolytopicPredictor& FixedBasisPiece::build(
    const std::shared_ptr<const MetzlerTransform>& transform_pointer, const Eigen::Matrix2d& A0,
    const FixedSizePolytope& set, const InputBounds& input, Aggregation aggregation,
    bool guaranteed) {
  constexpr Eigen::Index n = 2;
  LPVBOX_DEMAND(transform_pointer != nullptr && !set.vertices.empty() && input.is_constant() &&
                input.dimension() == n);
  const MetzlerTransform& transform = *transform_pointer;
  // The same set around the runner's centre: V_i = A0' + Delta A_i', Delta A_i = V_i - A0.
  vertices_.clear();
  Eigen::Matrix2d abs_max = A0.cwiseAbs();
  for (const Eigen::Matrix2d& d : set.vertices) {
    const Eigen::Matrix2d V = set.centre + d;
    vertices_.emplace_back(V - A0);
    abs_max = abs_max.cwiseMax(V.cwiseAbs());
  }
  const bool finite =
      A0.allFinite() && std::all_of(vertices_.begin(), vertices_.end(),
                                    [](const Eigen::Matrix2d& v) { return v.allFinite(); });
  if (!finite) {
    // UncertainDynamics::polytope rejects a non-finite set (InputError naming the entry): the
    // same error as a model built from it.
    (void)UncertainDynamics::polytope(
        A0, std::vector<Eigen::MatrixXd>(vertices_.begin(), vertices_.end()));
    LPVBOX_DEMAND(finite);  // unreachable: polytope threw
  }
  // Rounding of V_i and V_i - A0 (each one operation per entry): widen every vertex outward is
  // not possible for a polytope, so it goes to the model error below with |A| doubled.
  const bool changes = transform.changes_coordinates();
  // B: S^-1, or the identity. The piece's input term is kept when B, the input and the
  // aggregation are those of the last build (a vehicle's pieces share its transform).
  const Eigen::Matrix2d B =
      changes ? Eigen::Matrix2d(transform.S_inverse) : Eigen::Matrix2d::Identity();
  // The constant input's bounds (evaluate() of a constant input is its one sample).
  const Eigen::Vector2d d_lower = input.lower_samples().col(0),
                        d_upper = input.upper_samples().col(0);
  const auto same_bits = [](const auto& a, const auto& b) {
    const auto bytes = static_cast<std::size_t>(a.size()) * sizeof(double);
    return std::memcmp(a.data(), b.data(), bytes) == 0;
  };
  // (B_ holds 4 entries once a piece exists.)
  const bool same_input_term = piece_ && aggregation == aggregation_ && same_bits(B, B_) &&
                               same_bits(d_lower, d_lower_) && same_bits(d_upper, d_upper_);
  B_ = B;  // no reallocation after the first build
  d_lower_ = d_lower;
  d_upper_ = d_upper;
  aggregation_ = aggregation;
  const std::vector<Eigen::Matrix2d>* piece_vertices = &vertices_;
  if (changes) {
    // transform.apply(UncertainDynamics::polytope(A0, vertices)) computes S^-1 A0 S and
    // S^-1 Delta A_i S with these same products (coefficient-based for 2 x 2); the predictor of
    // those dynamics is assigned without building them (their hull, copies).
    const Eigen::Matrix2d S = transform.S;
    const Eigen::Matrix2d S_inverse = transform.S_inverse;
    centre_ = Eigen::Matrix2d(S_inverse * A0 * S);
    z_vertices_.clear();
    for (const auto& vertex : vertices_) z_vertices_.push_back(S_inverse * vertex * S);
    piece_vertices = &z_vertices_;
  } else {
    centre_ = A0;
  }
  if (!piece_) {
    piece_ = PolytopicPredictor::from_vertices(centre_, *piece_vertices, B_, input, aggregation);
  } else if (same_input_term) {
    piece_->assign_vertices(centre_, *piece_vertices);
  } else {
    piece_->assign_vertices(centre_, *piece_vertices, B_, input, aggregation);
  }
  if (guaranteed) {
    const double d_max = std::max(d_lower.cwiseAbs().maxCoeff(), d_upper.cwiseAbs().maxCoeff());
    // B = I (its |B| product is exact).
    if (transform_ != transform_pointer) {  // a lateral run's pieces share one
      transform_delta_ = remembered_rows(transform, lateral_hint).delta;
      transform_ = transform_pointer;
    }
    lpvbox::detail::TransformError own;
    own.delta = transform_delta_;  // (coordinate_error_2 reads the delta alone)
    const PieceError error = coordinate_error_2(transform, own, 2.0 * abs_max, d_max);
    // The vertices V_i - A0 were rounded: |fl(V - A0) - (V - A0)| <= u |V - A0|, per ||x||.
    // Every factor is >= 0: fixed-size products, no temporaries on the heap.
    const Eigen::Matrix2d P_abs = transform.S_inverse.cwiseAbs(), S_abs = transform.S.cwiseAbs();
    Eigen::Vector2d rows = Eigen::Vector2d::Zero();
    for (const auto& v : vertices_) {
      const Eigen::Matrix2d v_abs = v.cwiseAbs();
      const Eigen::Matrix2d left = P_abs * v_abs;
      const Eigen::Matrix2d product = left * S_abs;
      rows = rows.cwiseMax(product.rowwise().sum());
    }
    const Eigen::Vector2d state_rows = error.state_rows + 4.0 * rounding::unit * rows;
    piece_->widen_for_model_error(state_rows, error.input_pad);
  }
  return *piece_;
}

void FixedBasisRunner::advance(const PolytopicPredictor& piece, double dt, Eigen::Index steps, TimeSeries& lower,
                               TimeSeries& upper) {
  LPVBOX_DEMAND(piece.dimension() == 2 && lower.cols() == 2 && upper.cols() == 2 && lower.rows() >= steps &&
                upper.rows() >= steps);
  integrator_->reset();  // another piece (possibly the same object as another run's)
  const bool enclosed = integrator_->encloses_steps();
  bool finite = true;
  for (Eigen::Index k = 0; k < steps; ++k) {
    if (guaranteed_integrator_ != nullptr) {
      guaranteed_integrator_->step_enclosed_2(piece, t_, dt, z_lower_.data(), z_upper_.data(),
                                              tube_lower_.data(), tube_upper_.data());
    } else if (enclosed) {
      integrator_->step_enclosed(piece, t_, dt, z_lower_, z_upper_, tube_lower_, tube_upper_);
    } else {
      integrator_->step(piece, t_, dt, z_lower_, z_upper_);
    }
    t_ += dt;
    // x = S z by Lemma 1, with the operations of Eigen's matrix-vector product.
    Eigen::Vector2d lo, hi;
    lpvbox::detail::lemma1_product(S_plus_.data(), S_minus_.data(), 2, 2, z_lower_.data(), z_upper_.data(), lo, hi);
    if (guaranteed_) {
      const double norm = std::max(std::max(std::abs(z_lower_(0)), std::abs(z_lower_(1))),
                                   std::max(std::abs(z_upper_(0)), std::abs(z_upper_(1))));
      for (Eigen::Index i = 0; i < 2; ++i) {
        const double pad = back_rows_(i) * norm + rounding::underflow(8);
        lo(i) = rounding::down(lo(i) - pad);
        hi(i) = rounding::up(hi(i) + pad);
      }
    }
    lower(k, 0) = lo(0);
    lower(k, 1) = lo(1);
    upper(k, 0) = hi(0);
    upper(k, 1) = hi(1);
    finite = finite && std::isfinite(lo(0)) && std::isfinite(lo(1)) && std::isfinite(hi(0)) && std::isfinite(hi(1));
  }
  if (!finite) throw NumericalError("the lateral bounds overflowed to infinity");
}

const ModelRun* AffineModelRunner::run(const Eigen::Matrix2d& A,
                                       const std::vector<AffineTerm2>& terms,
                                       const InputBounds& input, const Box& x0,
                                       const HighwayPredictionOptions& options, double dt,
                                       Eigen::Index steps, PredictionCache& cache) {
  LPVBOX_DEMAND(x0.size() == 2 && input.dimension() == 2 && steps >= 1 && !terms.empty() &&
                std::isfinite(dt) && dt > 0.0);
  // UncertainDynamics::affine(A, terms): its checks (a non-finite entry goes to the general
  // path, which names it), the mean as the centre A0, the corners minus A0 as the vertices.
  if (!A.allFinite()) return nullptr;
  for (const AffineTerm2& term : terms) {
    if (!std::isfinite(term.lower) || !std::isfinite(term.upper) || term.lower > term.upper ||
        !term.matrix.allFinite()) {
      return nullptr;
    }
  }
  const std::size_t count = terms.size();
  const auto lower = [&](std::size_t j) { return terms[j].lower; };
  const auto upper = [&](std::size_t j) { return terms[j].upper; };
  const auto matrix = [&](std::size_t j) -> const Eigen::Matrix2d& { return terms[j].matrix; };
  const Eigen::Matrix2d centre = lpvbox::detail::affine_mean(A, count, lower, upper, matrix);
  if (!centre.allFinite()) return nullptr;
  lpvbox::detail::affine_vertices(A, centre, count, lower, upper, matrix, vertices_);
  for (const Eigen::Matrix2d& v : vertices_) {
    if (!v.allFinite()) return nullptr;
  }

  // predict() with the novel method (src/prediction.cpp), step by step. x_c = 0: x - x_c is x.
  const bool outward = options.integrator == IntegratorKind::guaranteed;
  centre_ = centre;  // no reallocation after the first run
  const std::shared_ptr<const MetzlerTransform> transform =
      cache.metzler_transform(centre_, PredictionOptions{}.transform);
  const bool changes = transform->changes_coordinates();
  Box z0 = x0;
  Eigen::Vector2d back_rows = Eigen::Vector2d::Zero();
  if (changes) {
    // transform.apply(dynamics): S^-1 A0 S and S^-1 Delta A_i S (the same products for 2 x 2),
    // B = S^-1 I.
    const Eigen::Matrix2d S = transform->S, P = transform->S_inverse;
    centre_ = Eigen::Matrix2d(P * centre * S);
    z_vertices_.clear();
    for (const Eigen::Matrix2d& v : vertices_) z_vertices_.push_back(P * v * S);
    B_ = Eigen::Matrix2d(P * Eigen::Matrix2d::Identity());
  } else {
    B_ = Eigen::Matrix2d::Identity();
  }
  const std::vector<Eigen::Matrix2d>& predictor_vertices = changes ? z_vertices_ : vertices_;
  if (!predictor_) {
    predictor_ = PolytopicPredictor::from_vertices(centre_, predictor_vertices, B_, input,
                                                   options.aggregation);
  } else {
    predictor_->assign_vertices(centre_, predictor_vertices, B_, input, options.aggregation);
  }
  if (changes) {
    initial_z_box(*transform, x0, outward, z0.lower, z0.upper);
    if (outward) {
      // coordinate_error(transform, system): |A(theta)| bounded by the hull of the dynamics
      // and by |A0| + max_i |Delta A_i|, the largest |d| of the input samples.
      const lpvbox::detail::TransformError& own =
          remembered_rows(*transform, "; use --integrator euler or another model");
      Eigen::Matrix2d hull_lower = centre + vertices_.front(), hull_upper = hull_lower;
      Eigen::Matrix2d vertex_abs = Eigen::Matrix2d::Zero();
      for (const Eigen::Matrix2d& v : vertices_) {
        hull_lower = hull_lower.cwiseMin(centre + v);
        hull_upper = hull_upper.cwiseMax(centre + v);
        vertex_abs = vertex_abs.cwiseMax(v.cwiseAbs());
      }
      const Eigen::Matrix2d A_abs = hull_lower.cwiseAbs()
                                        .cwiseMax(hull_upper.cwiseAbs())
                                        .cwiseMax(centre.cwiseAbs() + vertex_abs);
      double d_max = 0.0;
      const Eigen::MatrixXd& d_lower = input.lower_samples();
      const Eigen::MatrixXd& d_upper = input.upper_samples();
      for (Eigen::Index k = 0; k < d_lower.cols(); ++k)
        d_max = std::max(d_max, d_lower.col(k).cwiseAbs().maxCoeff());
      for (Eigen::Index k = 0; k < d_upper.cols(); ++k)
        d_max = std::max(d_max, d_upper.col(k).cwiseAbs().maxCoeff());
      const PieceError error = coordinate_error_2(*transform, own, A_abs, d_max);
      predictor_->widen_for_model_error(error.state_rows, error.input_pad);
      back_rows = own.back_rows;
    }
  }

  // lpvbox::detail::integrate.
  Integrator& integrator = cache.integrator(options.integrator, 2);
  integrator.reset();
  const bool enclosed = integrator.encloses_steps();
  auto* const guaranteed = dynamic_cast<GuaranteedIntegrator*>(&integrator);
  z_lower_.resize(steps + 1, 2);
  z_upper_.resize(steps + 1, 2);
  lower_ = z0.lower;
  upper_ = z0.upper;
  z_lower_.row(0) = lower_.transpose();
  z_upper_.row(0) = upper_.transpose();
  if (enclosed) {
    z_tube_lower_.resize(steps, 2);
    z_tube_upper_.resize(steps, 2);
    tube_lower_.resize(2);
    tube_upper_.resize(2);
  }
  for (Eigen::Index k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (guaranteed != nullptr) {
      guaranteed->step_enclosed_2(*predictor_, t, dt, lower_.data(), upper_.data(),
                                  tube_lower_.data(), tube_upper_.data());
      z_tube_lower_.row(k) = tube_lower_.transpose();
      z_tube_upper_.row(k) = tube_upper_.transpose();
    } else if (enclosed) {
      integrator.step_enclosed(*predictor_, t, dt, lower_, upper_, tube_lower_, tube_upper_);
      z_tube_lower_.row(k) = tube_lower_.transpose();
      z_tube_upper_.row(k) = tube_upper_.transpose();
    } else {
      integrator.step(*predictor_, t, dt, lower_, upper_);
    }
    z_lower_.row(k + 1) = lower_.transpose();
    z_upper_.row(k + 1) = upper_.transpose();
  }

  // Back to x by eq. (Interval1), widened by the coordinates' error per ||z||, then the centre
  // x_c = 0 added (as predict(): x + 0 turns -0 into 0).
  const auto back = [&](TimeSeries& z_lo, TimeSeries& z_hi, TimeSeries& lo, TimeSeries& hi) {
    if (!changes) {
      std::swap(lo, z_lo);
      std::swap(hi, z_hi);
    } else {
      lpvbox::detail::map_rows(transform->S, z_lo, z_hi, lo, hi);
      if (outward) {
        for (Eigen::Index k = 0; k < lo.rows(); ++k) {
          const double norm =
              std::max(z_lo.row(k).cwiseAbs().maxCoeff(), z_hi.row(k).cwiseAbs().maxCoeff());
          for (Eigen::Index i = 0; i < 2; ++i) {
            const double pad = back_rows(i) * norm + rounding::underflow(8);
            lo(k, i) = rounding::down(lo(k, i) - pad);
            hi(k, i) = rounding::up(hi(k, i) + pad);
          }
        }
      }
    }
    lo.array() += 0.0;
    hi.array() += 0.0;
  };
  back(z_lower_, z_upper_, run_.lower, run_.upper);
  if (!run_.lower.allFinite() || !run_.upper.allFinite()) {
    throw NumericalError("the bounds overflowed to infinity (the " +
                         std::string(to_string(Method::novel)) +
                         " predictor diverges); shorten --horizon or use --method novel");
  }
  if (enclosed) {
    back(z_tube_lower_, z_tube_upper_, run_.tube_lower, run_.tube_upper);
  } else {
    run_.tube_lower = run_.lower.topRows(steps).cwiseMin(run_.lower.bottomRows(steps));
    run_.tube_upper = run_.upper.topRows(steps).cwiseMax(run_.upper.bottomRows(steps));
  }
  run_.method = Method::novel;
  return &run_;
}

LateralPieceCache::Key LateralPieceCache::make_key(const Eigen::Matrix2d& A0, const Bounds& speed,
                                                   bool rate_form) {
  Key key{};
  std::memcpy(key.data(), A0.data(), 4 * sizeof(double));
  std::memcpy(key.data() + 4, speed.data(), 2 * sizeof(double));
  key[6] = rate_form ? 1 : 0;
  return key;
}

}  // namespace lpvbox::highway::detail
