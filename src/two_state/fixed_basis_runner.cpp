#include "fixed_basis_runner.hpp"

#include <lpvbox/errors.hpp>
#include <lpvbox/interval/interval_arithmetic.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/model/uncertain_dynamics.hpp>

#include "../integrator/pair_step.hpp"
#include "coordinate_error_2.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace lpvbox::detail {

FixedBasisRunner::FixedBasisRunner(std::shared_ptr<const MetzlerTransform> transform, const Box& x0,
                                   Integrator& integrator, IntegratorKind kind, const char* hint)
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
    back_rows_ = remembered_rows(*transform_, hint).back_rows;
  }
}

const PolytopicPredictor& FixedBasisPiece::build(
    const std::shared_ptr<const MetzlerTransform>& transform_pointer, const Eigen::Matrix2d& A0,
    const FixedSizePolytope& set, const InputBounds& input, Aggregation aggregation,
    IntegratorKind integrator, const char* hint) {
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
  if (integrator == IntegratorKind::guaranteed) {
    const double d_max = std::max(d_lower.cwiseAbs().maxCoeff(), d_upper.cwiseAbs().maxCoeff());
    // B = I (its |B| product is exact).
    if (transform_ != transform_pointer) {  // a run's pieces share one
      transform_delta_ = remembered_rows(transform, hint).delta;
      transform_ = transform_pointer;
    }
    TransformError own;
    own.delta = transform_delta_;  // (coordinate_error_2 reads the delta alone)
    const CoordinateError2 error = coordinate_error_2(transform, own, 2.0 * abs_max, d_max);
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

bool FixedBasisRunner::advance(const PolytopicPredictor& piece, double dt, Eigen::Index steps,
                               TimeSeries& lower, TimeSeries& upper) {
  LPVBOX_DEMAND(piece.dimension() == 2 && lower.cols() == 2 && upper.cols() == 2 &&
                lower.rows() >= steps && upper.rows() >= steps);
  integrator_->reset();  // another piece (possibly the same object as another run's)
  const bool enclosed = integrator_->encloses_steps();
  bool finite = true;
  for (Eigen::Index k = 0; k < steps; ++k) {
    if (guaranteed_integrator_ != nullptr) {
      PairStepAccess::step_enclosed_2(*guaranteed_integrator_, piece, t_, dt, z_lower_.data(),
                                      z_upper_.data(), tube_lower_.data(), tube_upper_.data());
    } else if (enclosed) {
      integrator_->step_enclosed(piece, t_, dt, z_lower_, z_upper_, tube_lower_, tube_upper_);
    } else {
      integrator_->step(piece, t_, dt, z_lower_, z_upper_);
    }
    t_ += dt;
    // x = S z by Lemma 1, with the operations of Eigen's matrix-vector product.
    Eigen::Vector2d lo, hi;
    lemma1_product(S_plus_.data(), S_minus_.data(), 2, 2, z_lower_.data(), z_upper_.data(), lo, hi);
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
    finite = finite && std::isfinite(lo(0)) && std::isfinite(lo(1)) && std::isfinite(hi(0)) &&
             std::isfinite(hi(1));
  }
  return finite;
}

}  // namespace lpvbox::detail
