// The novel method in several bases at once (issue 23, PredictionOptions::coordinates
// intersect): one polytopic predictor per basis, their boxes mapped back to x - x_c and
// intersected after every step, and the intersection fed back into every basis.
//
// Why it is sound: each basis's predictor bounds z_j(t_{k+1}) = S_j^{-1} x(t_{k+1}) for every
// trajectory whose z_j(t_k) lies in its box at t_k (Theorem 1 over one step, the guaranteed
// integrator's enclosure). Every box mapped back by Lemma 1 (with the coordinates' error)
// contains x(t_{k+1}), so their intersection does; its Lemma 1 image in basis j (with the
// rounding of the forward map, as for z0) contains z_j(t_{k+1}), so the box of basis j may be
// intersected with it before the next step. The tubes are intersected the same way (not fed
// back). docs/soundness.md section 9.

#include <lpvbox/errors.hpp>
#include <lpvbox/integrator/integrator.hpp>
#include <lpvbox/interval/interval_arithmetic.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>

#include "model/shared_enclosures.hpp"
#include "novel_path.hpp"
#include "numerical_checks.hpp"
#include "numerics/sized_dispatch.hpp"
#include "prediction_detail.hpp"
#include "predictor/input_memo_access.hpp"
#include "rotating_run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

namespace lpvbox::detail {
namespace {

/// One basis of the run: its predictor, integrator and box, and the maps to and from x.
struct Basis {
  const MetzlerTransform* transform = nullptr;
  bool changes = false;  // S != I: the maps round and carry the coordinates' error
  Eigen::MatrixXd S_positive, S_negative, P_positive, P_negative;
  std::optional<CoordinateError> error;
  std::unique_ptr<PolytopicPredictor> predictor;  // static bases
  std::unique_ptr<RotatingRun> rotating;           // the rotating basis (issue 18)
  Integrator* integrator = nullptr;
  Eigen::VectorXd lower, upper, tube_lower, tube_upper;
  bool alive = true;  // a further basis whose step failed stops (it bounds nothing after)
};

/// Eigen's allFinite of both bounds, as one plain loop (it runs for every basis and step): x - x
/// is 0 for a finite x and NaN for an infinite or NaN one, so the sum is 0 exactly when every
/// bound is finite (a loop without branches, which vectorises).
bool finite_box(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  const double* __restrict l = lower.data();
  const double* __restrict u = upper.data();
  double sum = 0.0;
  for (Eigen::Index i = 0; i < lower.size(); ++i) sum += (l[i] - l[i]) + (u[i] - u[i]);
  return sum == 0.0;
}

/// [lower, upper] intersected with [other_lower, other_upper], in place.
void intersect_into(Eigen::VectorXd& lower, Eigen::VectorXd& upper,
                    const Eigen::VectorXd& other_lower, const Eigen::VectorXd& other_upper) {
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    lower(i) = std::max(lower(i), other_lower(i));
    upper(i) = std::min(upper(i), other_upper(i));
  }
}

double box_norm(const double* lower, const double* upper, Eigen::Index n) {
  double norm = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    norm = std::max(norm, std::max(std::abs(lower[i]), std::abs(upper[i])));
  return norm;
}

/// Lemma 1 (eq. Interval1) with the split P = P+ - P-, widened outward by `rows`(i) |box|_inf
/// + underflow(8) (the rounding of the products and the coordinates' error), for `Boxes` boxes
/// at once (the state's and the tube's: one pass over P). `N` > 0 is n known when compiling
/// (the same operations, unrolled).
template <int N, int Boxes>
void map_boxes_sized(const Eigen::MatrixXd& positive, const Eigen::MatrixXd& negative,
                     const Eigen::VectorXd& rows, const Eigen::VectorXd* const* in,
                     Eigen::VectorXd* const* out) {
  // Plain loops: at these sizes Eigen's matrix-vector kernels cost more than the products.
  const Eigen::Index n = N > 0 ? N : in[0]->size();
  double norm[Boxes];
  for (int b = 0; b < Boxes; ++b) norm[b] = box_norm(in[2 * b]->data(), in[2 * b + 1]->data(), n);
  const double* p = positive.data();
  const double* m = negative.data();
  const auto finish_row = [&](Eigen::Index i, int b, double lo, double hi) {
    const double pad = rows(i) * norm[b] + rounding::underflow(8);
    (*out[2 * b])(i) = rounding::down(lo - pad);
    (*out[2 * b + 1])(i) = rounding::up(hi + pad);
  };
  if constexpr (N > 0) {
    // Column by column (P is column-major), every row's sums side by side in fixed-size arrays
    // (SSE2 pairs of rows; plain arrays were vectorised along the columns, with the sums
    // spilled), one box at a time (two at once spilled P to the stack): each row still sums
    // over j in order from 0 (the same bits as below).
    using Column = Eigen::Array<double, N, 1>;
    using In = Eigen::Map<const Column>;
    for (int b = 0; b < Boxes; ++b) {
      const double* __restrict l = in[2 * b]->data();
      const double* __restrict u = in[2 * b + 1]->data();
      Column lo = Column::Zero(), hi = Column::Zero();
      for (Eigen::Index j = 0; j < N; ++j) {
        const In pj(p + j * N), mj(m + j * N);
        lo += pj * l[j] - mj * u[j];
        hi += pj * u[j] - mj * l[j];
      }
      for (int i = 0; i < N; ++i) finish_row(i, b, lo(i), hi(i));
    }
  } else {
    for (Eigen::Index i = 0; i < n; ++i) {
      double lo[Boxes], hi[Boxes];
      for (int b = 0; b < Boxes; ++b) lo[b] = hi[b] = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        const double pij = p[j * n + i], mij = m[j * n + i];  // column-major
        for (int b = 0; b < Boxes; ++b) {
          const double l = (*in[2 * b])(j), u = (*in[2 * b + 1])(j);
          lo[b] += pij * l - mij * u;
          hi[b] += pij * u - mij * l;
        }
      }
      for (int b = 0; b < Boxes; ++b) finish_row(i, b, lo[b], hi[b]);
    }
  }
}

template <int Boxes>
void map_boxes(const Eigen::MatrixXd& positive, const Eigen::MatrixXd& negative,
               const Eigen::VectorXd& rows, const Eigen::VectorXd* const* in,
               Eigen::VectorXd* const* out) {
  with_size<3, 6>(
      in[0]->size(),
      [&](auto size) {
        map_boxes_sized<decltype(size)::value, Boxes>(positive, negative, rows, in, out);
      },
      [&] { map_boxes_sized<0, Boxes>(positive, negative, rows, in, out); });
}

/// map_boxes for one box.
void map_box(const Eigen::MatrixXd& positive, const Eigen::MatrixXd& negative,
             const Eigen::VectorXd& rows, const Eigen::VectorXd& lower,
             const Eigen::VectorXd& upper, Eigen::VectorXd& out_lower, Eigen::VectorXd& out_upper) {
  const Eigen::VectorXd* in[2] = {&lower, &upper};
  Eigen::VectorXd* out[2] = {&out_lower, &out_upper};
  map_boxes<1>(positive, negative, rows, in, out);
}

}  // namespace

Trajectory integrate_intersected(const std::vector<IntersectionBasis>& bases,
                                 const LpvSystem& system, Aggregation aggregation,
                                 const std::vector<Integrator*>& integrators, const Box& x0,
                                 double dt, Eigen::Index steps, std::vector<std::size_t>* used,
                                 const std::vector<RunMemos*>* memos) {
  LPVBOX_DEMAND(!bases.empty() && integrators.size() == bases.size() &&
                (memos == nullptr || memos->size() == bases.size()));
  const Eigen::Index n = x0.size();
  std::vector<Basis> runs(bases.size());
  // Every basis encloses the input over the same step: the first computes it, the others reuse it.
  const InputBounds input = SharedEnclosures::of(system.input());
  const auto set_up = [&](std::size_t j) {
    const MetzlerTransform& t = *bases[j].transform;
    const UncertainDynamics& own = bases[j].dynamics != nullptr ? *bases[j].dynamics : system.dynamics();
    const Eigen::MatrixXd* model_error =
        bases[j].model_error != nullptr && !bases[j].model_error->isZero(0.0) ? bases[j].model_error : nullptr;
    Basis& b = runs[j];
    b.transform = &t;
    b.changes = t.changes_coordinates();
    b.integrator = integrators[j];
    LPVBOX_DEMAND(b.integrator->encloses_steps());
    b.integrator->reset();
    if (b.changes) {
      const UncertainDynamics dynamics = t.apply(own);
      const Eigen::MatrixXd B = t.S_inverse * system.B();
      Box z0 = multiply(t.S_inverse, x0);
      require_finite_predictor_data(dynamics, B, z0, /*transformed=*/true);
      b.error = coordinate_error(t, system, &own);
      if (model_error != nullptr) {
        // A(theta) = (this decomposition's matrix) + E, |E| <= model_error: in z, P E Q with
        // |Q| <= |S| + delta (section 5), a row pad per ||z||_inf.
        const TransformError te = transform_error(t, ill_conditioned_hint);
        const Eigen::MatrixXd PE = t.S_inverse.cwiseAbs() * *model_error;
        b.error->state_rows +=
            ((PE * t.S.cwiseAbs()).rowwise().sum() + te.delta * static_cast<double>(n) * PE.rowwise().sum()) *
            (1.0 + 1e-10);
      }
      b.S_positive = positive_part(t.S);
      b.S_negative = negative_part(t.S);
      b.P_positive = positive_part(t.S_inverse);
      b.P_negative = negative_part(t.S_inverse);
      pad_initial_z_box(b.error->forward_rows, x0, z0.lower, z0.upper);  // z0 = S^-1 x0 is rounded
      b.lower = z0.lower;
      b.upper = z0.upper;
      if (t.is_time_varying()) {
        b.rotating = std::make_unique<RotatingRun>(t, dynamics, B, input, aggregation, &*b.error,
                                                   *b.integrator, z0, dt, steps,
                                                   memos != nullptr ? (*memos)[j] : nullptr);
      } else {
        b.predictor = std::make_unique<PolytopicPredictor>(dynamics, B, input, aggregation);
        b.predictor->widen_for_model_error(b.error->state_rows, b.error->input_pad);
      }
    } else {
      b.predictor = std::make_unique<PolytopicPredictor>(own, system.B(), input, aggregation);
      if (model_error != nullptr) {
        b.predictor->widen_for_model_error(model_error->rowwise().sum() * (1.0 + 1e-10),
                                           Eigen::VectorXd::Zero(n));
      }
      b.lower = x0.lower;
      b.upper = x0.upper;
    }
    if (b.predictor && memos != nullptr)
      InputMemoAccess::lend(*b.predictor, (*memos)[j]->input, dt, steps);
    b.tube_lower.resize(n);
    b.tube_upper.resize(n);
  };
  // The first basis is the one predict() would run alone: its failures are predict()'s. A
  // further basis that cannot run (its coordinates too ill-conditioned for guaranteed bounds,
  // an overflow) only adds nothing, so it is dropped.
  std::vector<bool> active(bases.size(), true);
  for (std::size_t j = 0; j < bases.size(); ++j) {
    if (j == 0) {
      set_up(j);
      continue;
    }
    try {
      set_up(j);
    } catch (const NumericalError&) {
      active[j] = false;
    }
  }
  if (used != nullptr) {
    used->clear();
    for (std::size_t j = 0; j < bases.size(); ++j)
      if (active[j]) used->push_back(j);
  }
  {
    std::vector<Basis> kept;
    for (std::size_t j = 0; j < bases.size(); ++j)
      if (active[j]) kept.push_back(std::move(runs[j]));
    runs = std::move(kept);
  }

  Trajectory out;
  out.lower.resize(steps + 1, n);
  out.upper.resize(steps + 1, n);
  out.tube_lower.emplace(steps, n);
  out.tube_upper.emplace(steps, n);
  Eigen::VectorXd lower(n), upper(n), tube_lower(n), tube_upper(n), mapped_lower(n), mapped_upper(n);
  // The intersection of the bases' boxes mapped back (and of their tubes, after a step: both
  // mapped in one pass over S).
  Eigen::VectorXd tube_mapped_lower(n), tube_mapped_upper(n);
  const auto intersect_back = [&](bool with_tubes) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    lower.setConstant(-inf);
    upper.setConstant(inf);
    tube_lower.setConstant(-inf);
    tube_upper.setConstant(inf);
    for (const Basis& b : runs) {
      if (!b.alive) continue;
      const Eigen::VectorXd *ml = &b.lower, *mu = &b.upper, *tl = &b.tube_lower,
                            *tu = &b.tube_upper;
      if (b.changes) {
        const Eigen::VectorXd* in[4] = {&b.lower, &b.upper, &b.tube_lower, &b.tube_upper};
        Eigen::VectorXd* mapped[4] = {&mapped_lower, &mapped_upper, &tube_mapped_lower,
                                      &tube_mapped_upper};
        if (with_tubes) {
          map_boxes<2>(b.S_positive, b.S_negative, b.error->back_rows, in, mapped);
        } else {
          map_boxes<1>(b.S_positive, b.S_negative, b.error->back_rows, in, mapped);
        }
        ml = &mapped_lower;
        mu = &mapped_upper;
        tl = &tube_mapped_lower;
        tu = &tube_mapped_upper;
      }
      // A basis whose box overflowed bounds nothing (and its NaNs must not enter cwiseMax).
      if (finite_box(*ml, *mu)) intersect_into(lower, upper, *ml, *mu);
      if (with_tubes && finite_box(*tl, *tu)) intersect_into(tube_lower, tube_upper, *tl, *tu);
    }
  };
  const auto feed_back = [&](Eigen::Index k) {
    if (!finite_box(lower, upper)) return;  // every basis overflowed
    for (Basis& b : runs) {
      if (!b.alive) continue;
      if (b.changes) {
        map_box(b.P_positive, b.P_negative, b.error->forward_rows, lower, upper, mapped_lower,
                mapped_upper);
        intersect_into(b.lower, b.upper, mapped_lower, mapped_upper);
        if (b.rotating) b.rotating->narrow(k, b.lower, b.upper);
      } else {
        intersect_into(b.lower, b.upper, lower, upper);
      }
    }
  };
  intersect_back(false);
  out.lower.row(0) = lower.transpose();
  out.upper.row(0) = upper.transpose();
  feed_back(0);
  for (Eigen::Index k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    for (std::size_t j = 0; j < runs.size(); ++j) {
      Basis& b = runs[j];
      if (!b.alive) continue;
      try {
        if (b.rotating) {
          b.rotating->step(k, b.lower, b.upper, &b.tube_lower, &b.tube_upper);
        } else {
          b.integrator->step_enclosed(*b.predictor, t, dt, b.lower, b.upper, b.tube_lower, b.tube_upper);
        }
      } catch (const NumericalError&) {
        if (j == 0) throw;  // predict()'s own basis: its failure is predict()'s
        b.alive = false;
      }
    }
    intersect_back(true);
    out.lower.row(k + 1) = lower.transpose();
    out.upper.row(k + 1) = upper.transpose();
    out.tube_lower->row(k) = tube_lower.transpose();
    out.tube_upper->row(k) = tube_upper.transpose();
    feed_back(k + 1);
  }
  return out;
}

}  // namespace lpvbox::detail
