#include <lpvbox/errors.hpp>
#include <lpvbox/interval/interval_arithmetic.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>

#include "../numerics/sized_dispatch.hpp"
#include "pair_remainder.hpp"

#include <algorithm>
#include <type_traits>

namespace lpvbox {

PolytopicPredictor::PolytopicPredictor(const UncertainDynamics& dynamics,
                                       const Eigen::MatrixXd& B, InputBounds input,
                                       Aggregation aggregation)
    : split_(dynamics.A0()),
      delta_plus_(dynamics.delta_plus()),
      delta_minus_(dynamics.delta_minus()),
      per_entry_(dynamics.form() == DynamicsForm::interval),
      aggregation_(aggregation),
      input_term_(B, std::move(input)),
      scratch_lower_(dynamics.dimension()),
      scratch_upper_(dynamics.dimension()) {
  LPVBOX_DEMAND(B.rows() == dynamics.dimension());
  finish(dynamics.vertices());
}

PolytopicPredictor::PolytopicPredictor(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& B, InputBounds input,
                                       Aggregation aggregation)
    : split_(A0),
      aggregation_(aggregation),
      input_term_(B, std::move(input)),
      scratch_lower_(A0.rows()),
      scratch_upper_(A0.rows()) {}

template <typename Vertex>
std::unique_ptr<PolytopicPredictor> PolytopicPredictor::from_vertices(const Eigen::MatrixXd& A0,
                                                                      const std::vector<Vertex>& vertices,
                                                                      const Eigen::MatrixXd& B, InputBounds input,
                                                                      Aggregation aggregation) {
  LPVBOX_DEMAND(A0.rows() == A0.cols() && B.rows() == A0.rows() && !vertices.empty());
  // (make_unique cannot reach the private constructor.)
  std::unique_ptr<PolytopicPredictor> made(new PolytopicPredictor(A0, B, std::move(input), aggregation));
  made->set_vertices(vertices);
  return made;
}

template <typename Vertex>
void PolytopicPredictor::assign_vertices(const Eigen::MatrixXd& A0,
                                         const std::vector<Vertex>& vertices,
                                         const Eigen::MatrixXd& B, const InputBounds& input,
                                         Aggregation aggregation) {
  LPVBOX_DEMAND(A0.rows() == A0.cols() && B.rows() == A0.rows() && !vertices.empty());
  // What the private constructor initialises, in place.
  split_.assign(A0);
  input_term_.assign(B, input);
  per_entry_ = false;
  aggregation_ = aggregation;
  has_model_error_ = false;
  scratch_lower_.resize(A0.rows());
  scratch_upper_.resize(A0.rows());
  set_vertices(vertices);
}

template <typename Vertex>
void PolytopicPredictor::assign_vertices(const Eigen::MatrixXd& A0,
                                         const std::vector<Vertex>& vertices) {
  LPVBOX_DEMAND(A0.rows() == dimension() && A0.cols() == dimension() && !vertices.empty());
  split_.assign(A0);
  per_entry_ = false;
  has_model_error_ = false;
  set_vertices(vertices);
}

template <typename Vertex>
void PolytopicPredictor::set_vertices(const std::vector<Vertex>& vertices) {
  const Eigen::Index n = split_.metzler_part.rows();
  if constexpr (std::is_same_v<Vertex, Eigen::Matrix2d>) {
    if (is_two_state_polytope()) {
      // The sums, maxima and copies below and in finish(), in the same order, on fixed-size
      // values (the highway's lateral pieces: thousands per prediction).
      const auto count = static_cast<Eigen::Index>(vertices.size());
      Eigen::Matrix2d plus = Eigen::Matrix2d::Zero(), minus = Eigen::Matrix2d::Zero();
      Eigen::Vector2d row_sums = Eigen::Vector2d::Zero();
      stacked_plus_.resize(2 * count, 2);
      stacked_minus_.resize(2 * count, 2);
      for (Eigen::Index v = 0; v < count; ++v) {
        const Eigen::Matrix2d& vertex = vertices[static_cast<std::size_t>(v)];
        const Eigen::Matrix2d p = positive_part(vertex), m = negative_part(vertex);
        plus += p;
        minus += m;
        stacked_plus_.middleRows<2>(2 * v) = p;
        stacked_minus_.middleRows<2>(2 * v) = m;
        row_sums = row_sums.cwiseMax(vertex.cwiseAbs().rowwise().sum());
      }
      LPVBOX_DEMAND(count > 0 && (plus.array() >= 0.0).all() && (minus.array() >= 0.0).all());
      delta_plus_ = plus;
      delta_minus_ = minus;
      has_remainder_ = !split_.is_exact();
      vertex_count_ = count;
      vertex_row_sums_ = row_sums;
      vertex_lower_.resize(2 * count);
      vertex_upper_.resize(2 * count);
      return;
    }
  }
  // As UncertainDynamics::finish_polytope: Delta A_+ = sum_i Delta A_i^+, in the vertices' order.
  delta_plus_.setZero(n, n);
  delta_minus_.setZero(n, n);
  for (const auto& vertex : vertices) {
    LPVBOX_DEMAND(vertex.rows() == n && vertex.cols() == n);
    delta_plus_ += positive_part(vertex);
    delta_minus_ += negative_part(vertex);
  }
  finish(vertices);
}

template <typename Vertex>
void PolytopicPredictor::finish(const std::vector<Vertex>& vertices) {
  LPVBOX_DEMAND(input_term_.B_plus().rows() == split_.metzler_part.rows());
  LPVBOX_DEMAND((delta_plus_.array() >= 0.0).all() && (delta_minus_.array() >= 0.0).all());
  // A0 = M - N (MetzlerSplit); N = 0 for a Metzler A0 and then its product is skipped.
  has_remainder_ = !split_.is_exact();
  if (aggregation_ == Aggregation::sum || per_entry_) {
    vertex_row_sums_ = (delta_plus_ + delta_minus_).rowwise().sum();
  } else {
    LPVBOX_DEMAND(!vertices.empty());
    const Eigen::Index n = split_.metzler_part.rows();
    vertex_count_ = static_cast<Eigen::Index>(vertices.size());
    // The vertices stacked into one (count n) x n matrix: one pass over its columns computes
    // every vertex's bound at once, in a loop long enough to vectorise.
    stacked_plus_.resize(vertex_count_ * n, n);
    stacked_minus_.resize(vertex_count_ * n, n);
    vertex_row_sums_ = Eigen::VectorXd::Zero(n);
    for (Eigen::Index v = 0; v < vertex_count_; ++v) {
      const Vertex& vertex = vertices[static_cast<std::size_t>(v)];
      stacked_plus_.middleRows(v * n, n) = positive_part(vertex);
      stacked_minus_.middleRows(v * n, n) = negative_part(vertex);
      vertex_row_sums_ = vertex_row_sums_.cwiseMax(vertex.cwiseAbs().rowwise().sum());
    }
    vertex_lower_.resize(vertex_count_ * n);
    vertex_upper_.resize(vertex_count_ * n);
  }
}

template std::unique_ptr<PolytopicPredictor> PolytopicPredictor::from_vertices(
    const Eigen::MatrixXd&, const std::vector<Eigen::MatrixXd>&, const Eigen::MatrixXd&, InputBounds, Aggregation);
template std::unique_ptr<PolytopicPredictor> PolytopicPredictor::from_vertices(
    const Eigen::MatrixXd&, const std::vector<Eigen::Matrix2d>&, const Eigen::MatrixXd&, InputBounds, Aggregation);
template void PolytopicPredictor::assign_vertices(const Eigen::MatrixXd&,
                                                  const std::vector<Eigen::MatrixXd>&,
                                                  const Eigen::MatrixXd&, const InputBounds&,
                                                  Aggregation);
template void PolytopicPredictor::assign_vertices(const Eigen::MatrixXd&,
                                                  const std::vector<Eigen::Matrix2d>&,
                                                  const Eigen::MatrixXd&, const InputBounds&,
                                                  Aggregation);
template void PolytopicPredictor::assign_vertices(const Eigen::MatrixXd&,
                                                  const std::vector<Eigen::MatrixXd>&);
template void PolytopicPredictor::assign_vertices(const Eigen::MatrixXd&,
                                                  const std::vector<Eigen::Matrix2d>&);

template <int N>
void PolytopicPredictor::stacked_vertex_term(bool lemma1, const double* lower, const double* upper,
                                             double* w_lower, double* w_upper) const {
  // vertex_term()'s loops with n = N known: vertex by vertex, its n rows in the lanes of fixed-
  // size arrays kept in registers over the columns. Each row sums over j in the same order as
  // the stacked pass, and the vertices are folded in the same order: the same values.
  using Lanes = Eigen::Array<double, N, 1>;
  using Column = Eigen::Map<const Lanes>;
  const Eigen::Index rows = vertex_count_ * N;
  double a[N], b[N];
  for (int j = 0; j < N; ++j) {
    a[j] = lemma1 ? lower[j] : -std::max(-lower[j], 0.0);
    b[j] = lemma1 ? upper[j] : std::max(upper[j], 0.0);
  }
  const auto vertex = [&](Eigen::Index v, Lanes& sl, Lanes& su) {
    const double* dp = stacked_plus_.data() + v * N;
    const double* dm = stacked_minus_.data() + v * N;
    sl = Lanes::Zero();
    su = Lanes::Zero();
    for (int j = 0; j < N; ++j, dp += rows, dm += rows) {
      const Column p(dp), m(dm);
      sl += a[j] * p - b[j] * m;
      su += b[j] * p - a[j] * m;
    }
  };
  Lanes wl = Lanes::Zero(), wu = Lanes::Zero(), sl, su;
  vertex(0, wl, wu);
  for (Eigen::Index v = 1; v < vertex_count_; ++v) {
    vertex(v, sl, su);
    wl = wl.min(sl);
    wu = wu.max(su);
  }
  Eigen::Map<Lanes>{w_lower} = wl;
  Eigen::Map<Lanes>{w_upper} = wu;
}

template <int N>
void PolytopicPredictor::entry_vertex_term(bool lemma1, const double* lower, const double* upper,
                                           double* w_lower, double* w_upper) const {
  // vertex_term()'s interval-form loops with n = N known: the rows in the lanes of fixed-size
  // arrays (std::min/std::max per lane, the same argument order), each row summed over j in
  // the same order: the same values.
  using Lanes = Eigen::Array<double, N, 1>;
  using Column = Eigen::Map<const Lanes>;
  Lanes wl = Lanes::Zero(), wu = Lanes::Zero();
  const double* ap = delta_plus_.data();
  const double* am = delta_minus_.data();
  for (int j = 0; j < N; ++j, ap += N, am += N) {
    const Column p(ap), m(am);
    const double xl = lower[j], xu = upper[j];
    if (lemma1) {
      wu += (p * xu).max(-m * xl);
      wl += (p * xl).min(-m * xu);
    } else {
      const double xl_minus = std::max(-xl, 0.0), xu_plus = std::max(xu, 0.0);
      wu += (p * xu_plus).max(m * xl_minus);
      wl -= (p * xl_minus).max(m * xu_plus);
    }
  }
  Eigen::Map<Lanes>{w_lower} = wl;
  Eigen::Map<Lanes>{w_upper} = wu;
}

void PolytopicPredictor::vertex_term(const Eigen::Ref<const Eigen::VectorXd>& lower,
                                     const Eigen::Ref<const Eigen::VectorXd>& upper,
                                     Eigen::Ref<Eigen::VectorXd> w_lower,
                                     Eigen::Ref<Eigen::VectorXd> w_upper) const {
  const Eigen::Index n = lower.size();
  double* __restrict wl = w_lower.data();
  double* __restrict wu = w_upper.data();
  if (per_entry_ && aggregation_ != Aggregation::sum) {
    // Entry (r, j) ranges over [-a-, a+] independently of the others: the bound of each product
    // delta x_j over the box is attained at a corner, and the row's bound is their sum.
    const bool lemma1 = aggregation_ == Aggregation::max_lemma1;
    const auto sized = [&](auto size) {
      entry_vertex_term<decltype(size)::value>(lemma1, lower.data(), upper.data(), wl, wu);
      return true;
    };
    if (known_size_terms_ && detail::with_size<3, 8>(n, sized, [] { return false; })) return;
    for (Eigen::Index i = 0; i < n; ++i) wl[i] = wu[i] = 0.0;
    const double* ap = delta_plus_.data();
    const double* am = delta_minus_.data();
    for (Eigen::Index j = 0; j < n; ++j, ap += n, am += n) {
      const double xl = lower(j), xu = upper(j);
      const double xl_minus = std::max(-xl, 0.0), xu_plus = std::max(xu, 0.0);
      for (Eigen::Index i = 0; i < n; ++i) {
        if (lemma1) {
          wu[i] += std::max(ap[i] * xu, -am[i] * xl);
          wl[i] += std::min(ap[i] * xl, -am[i] * xu);
        } else {
          wu[i] += std::max(ap[i] * xu_plus, am[i] * xl_minus);
          wl[i] -= std::max(ap[i] * xl_minus, am[i] * xu_plus);
        }
      }
    }
    return;
  }
  if (aggregation_ == Aggregation::sum) {
    // Proof of Theorem 1: -DA+ x_lo^- - DA- x_hi^+ <= DA x <= DA+ x_hi^+ + DA- x_lo^-.
    for (Eigen::Index i = 0; i < n; ++i) wl[i] = wu[i] = 0.0;
    const double* __restrict dp = delta_plus_.data();
    const double* __restrict dm = delta_minus_.data();
    for (Eigen::Index j = 0; j < n; ++j, dp += n, dm += n) {
      const double xl_minus = std::max(-lower(j), 0.0), xu_plus = std::max(upper(j), 0.0);
      for (Eigen::Index i = 0; i < n; ++i) {
        wl[i] -= xl_minus * dp[i] + xu_plus * dm[i];
        wu[i] += xu_plus * dp[i] + xl_minus * dm[i];
      }
    }
    return;
  }
  // Sum_i lambda_i = 1: the vertex term lies between the elementwise min and max over vertices.
  // Lemma 1 per vertex: DA_i x in [DA_i^+ x_lo - DA_i^- x_hi, DA_i^+ x_hi - DA_i^- x_lo]; the
  // paper's per-vertex form replaces x_lo by -x_lo^- and x_hi by x_hi^+.
  const bool lemma1 = aggregation_ == Aggregation::max_lemma1;
  if (n == 2) {
    vertex_term_2(lower.data(), upper.data(), wl, wu);
    return;
  }
  const auto sized = [&](auto size) {
    stacked_vertex_term<decltype(size)::value>(lemma1, lower.data(), upper.data(), wl, wu);
    return true;
  };
  if (known_size_terms_ && detail::with_size<3, 8>(n, sized, [] { return false; })) return;
  const Eigen::Index rows = vertex_count_ * n;
  double* __restrict sl = vertex_lower_.data();
  double* __restrict su = vertex_upper_.data();
  for (Eigen::Index i = 0; i < rows; ++i) sl[i] = su[i] = 0.0;
  const double* __restrict dp = stacked_plus_.data();
  const double* __restrict dm = stacked_minus_.data();
  for (Eigen::Index j = 0; j < n; ++j, dp += rows, dm += rows) {
    const double xl = lower(j), xu = upper(j);
    const double a = lemma1 ? xl : -std::max(-xl, 0.0);
    const double b = lemma1 ? xu : std::max(xu, 0.0);
    for (Eigen::Index i = 0; i < rows; ++i) {
      sl[i] += a * dp[i] - b * dm[i];
      su[i] += b * dp[i] - a * dm[i];
    }
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    wl[i] = sl[i];
    wu[i] = su[i];
  }
  for (Eigen::Index v = 1; v < vertex_count_; ++v) {
    const double* __restrict vl = sl + v * n;
    const double* __restrict vu = su + v * n;
    for (Eigen::Index i = 0; i < n; ++i) {
      wl[i] = std::min(wl[i], vl[i]);
      wu[i] = std::max(wu[i], vu[i]);
    }
  }
}

void PolytopicPredictor::derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& lower,
                                    const Eigen::Ref<const Eigen::VectorXd>& upper,
                                    Eigen::Ref<Eigen::VectorXd> lower_rate,
                                    Eigen::Ref<Eigen::VectorXd> upper_rate) const {
  input_term_.evaluate(t, lower_rate, upper_rate);
  const Eigen::Index n = lower.size();
  double* __restrict lr = lower_rate.data();
  double* __restrict ur = upper_rate.data();
  const double* __restrict m = split_.metzler_part.data();
  if (aggregation_ == Aggregation::sum && !per_entry_) {
    // eq. (IP_main), column by column: one pass over the three matrices, no temporaries. Raw
    // restrict pointers let the compiler keep the rates in registers across columns.
    const double* __restrict dp = delta_plus_.data();
    const double* __restrict dm = delta_minus_.data();
    for (Eigen::Index j = 0; j < n; ++j, m += n, dp += n, dm += n) {
      const double xl = lower(j), xu = upper(j);
      const double xl_minus = std::max(-xl, 0.0), xu_plus = std::max(xu, 0.0);
      for (Eigen::Index i = 0; i < n; ++i) {
        lr[i] += xl * m[i] - xl_minus * dp[i] - xu_plus * dm[i];
        ur[i] += xu * m[i] + xu_plus * dp[i] + xl_minus * dm[i];
      }
    }
  } else {
    for (Eigen::Index j = 0; j < n; ++j, m += n) {
      const double xl = lower(j), xu = upper(j);
      for (Eigen::Index i = 0; i < n; ++i) {
        lr[i] += xl * m[i];
        ur[i] += xu * m[i];
      }
    }
    vertex_term(lower, upper, scratch_lower_, scratch_upper_);
    lower_rate += scratch_lower_;
    upper_rate += scratch_upper_;
  }
  if (has_remainder_) {
    // Crosswise bounds of -N x for x in [lower, upper], N >= 0.
    lower_rate.noalias() -= split_.remainder * upper;
    upper_rate.noalias() -= split_.remainder * lower;
  }
}

void PolytopicPredictor::widen_for_model_error(const Eigen::Ref<const Eigen::VectorXd>& state_rows,
                                               const Eigen::Ref<const Eigen::VectorXd>& input_pad) {
  LPVBOX_DEMAND(state_rows.size() == dimension() && input_pad.size() == dimension());
  LPVBOX_DEMAND((state_rows.array() >= 0.0).all() && (input_pad.array() >= 0.0).all());
  model_error_rows_ = state_rows;
  model_error_input_ = input_pad;
  has_model_error_ = true;
}

void PolytopicPredictor::remainder_bounds(double t0, double t1,
                                          const Eigen::Ref<const Eigen::VectorXd>& lower,
                                          const Eigen::Ref<const Eigen::VectorXd>& upper,
                                          Eigen::Ref<Eigen::VectorXd> remainder_lower,
                                          Eigen::Ref<Eigen::VectorXd> remainder_upper) const {
  // The vertex term is monotone (nondecreasing in upper, nonincreasing in lower), so its value at
  // the ends of the region bounds it over the region; the input over [t0, t1] by InputTerm.
  input_term_.enclose(t0, t1, remainder_lower, remainder_upper);
  const Eigen::Index n = lower.size();
  // A 2-state polytope (the highway models: most steps) straight into locals, else the scratch.
  double local_lower[2], local_upper[2];
  const double* w_lower = scratch_lower_.data();
  const double* w_upper = scratch_upper_.data();
  if (is_two_state_polytope()) {
    vertex_term_2(lower.data(), upper.data(), local_lower, local_upper);
    w_lower = local_lower;
    w_upper = local_upper;
  } else {
    vertex_term(lower, upper, scratch_lower_, scratch_upper_);
  }
  // Each row of the vertex term is a sum of at most 2n products of entries bounded in absolute
  // value by vertex_row_sums_ times ||x||_inf; one more rounding for the addition.
  const double x_norm = std::max(lower.cwiseAbs().maxCoeff(), upper.cwiseAbs().maxCoeff());
  const double g = rounding::gamma(2 * static_cast<int>(n) + 2);
  const double eta = rounding::underflow(2 * static_cast<int>(n) + 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double lo = remainder_lower(i) + w_lower[i];
    const double hi = remainder_upper(i) + w_upper[i];
    double pad = g * (vertex_row_sums_(i) * x_norm + std::abs(remainder_lower(i)) +
                      std::abs(remainder_upper(i))) + eta;
    if (has_model_error_) {
      pad += model_error_rows_(i) * x_norm + model_error_input_(i);
    }
    remainder_lower(i) = lo - pad;
    remainder_upper(i) = hi + pad;
  }
}

void PolytopicPredictor::remainder_bounds_2(double t0, double t1, const double* lower,
                                            const double* upper, double* remainder_lower,
                                            double* remainder_upper) const {
  if (!is_two_state_polytope()) {
    IntervalPredictor::remainder_bounds_2(t0, t1, lower, upper, remainder_lower, remainder_upper);
    return;
  }
  remainder_pair(t0, t1, lower, upper, remainder_lower, remainder_upper);
}

}  // namespace lpvbox
