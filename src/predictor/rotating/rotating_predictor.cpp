#include <lpvbox/errors.hpp>
#include <lpvbox/interval/interval_arithmetic.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/predictor/rotating_predictor.hpp>

#include "../../numerics/step_memo.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>

namespace lpvbox {
namespace {

constexpr double u = rounding::unit;

/// y = A x for a small column-major A (no call into Eigen's general product: these are 4 x 4).
void multiply(const Eigen::MatrixXd& A, const double* __restrict x, double* __restrict y) {
  const Eigen::Index rows = A.rows(), cols = A.cols();
  for (Eigen::Index i = 0; i < rows; ++i) y[i] = 0.0;
  const double* __restrict a = A.data();
  for (Eigen::Index j = 0; j < cols; ++j, a += rows) {
    const double xj = x[j];
    for (Eigen::Index i = 0; i < rows; ++i) y[i] += a[i] * xj;
  }
}

}  // namespace

RotatingPredictor::RotatingPredictor(const UncertainDynamics& dynamics, const Eigen::MatrixXd& B,
                                     InputBounds input, RotatingFrame frame, Aggregation aggregation)
    : frame_(std::move(frame)), aggregation_(aggregation), input_(std::move(input)) {
  const Eigen::Index n = dynamics.dimension();
  LPVBOX_DEMAND(frame_.dimension() == n && B.rows() == n && input_.dimension() == B.cols());
  D_ = frame_.real_parts();
  zero_ = Eigen::MatrixXd::Zero(n, n);
  const Eigen::MatrixXd Omega = frame_.generator();
  P_ = frame_.block_ones();
  B_ = B;
  B_abs_ = B.cwiseAbs();
  PB_abs_ = P_ * B_abs_;
  // E_0: what the computed centre has beyond D + Omega; the subtraction's rounding is covered
  // by (1 + 4u) on its magnitude.
  const Eigen::MatrixXd residue = (dynamics.A0() - D_ - Omega).cwiseAbs() * (1.0 + 4.0 * u);
  const double grow = 1.0 + rounding::gamma(2 * static_cast<int>(n) + 2);
  residue_turned_ = P_ * residue * P_ * grow;
  residue_rows_ = residue_turned_.rowwise().sum() * grow;

  std::vector<Eigen::MatrixXd> vertices;
  if (dynamics.form() == DynamicsForm::interval) {
    // Delta A in [-Delta A_-, Delta A_+] entrywise: its centre, and a radius that covers the
    // centre's rounding.
    const Eigen::MatrixXd centre = 0.5 * (dynamics.delta_plus() - dynamics.delta_minus());
    radius_ = (0.5 * (dynamics.delta_plus() + dynamics.delta_minus()) + u * centre.cwiseAbs()) *
              (1.0 + 4.0 * u);
    vertices.push_back(centre);
  } else {
    vertices = dynamics.vertices();
  }
  vertex_count_ = static_cast<Eigen::Index>(vertices.size());
  LPVBOX_DEMAND(vertex_count_ > 0);
  stacked_vertices_.resize(vertex_count_ * n, n);
  lipschitz_ = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd magnitude = Eigen::MatrixXd::Zero(n, n);
  const Eigen::MatrixXd Omega_abs = Omega.cwiseAbs();
  for (Eigen::Index v = 0; v < vertex_count_; ++v) {
    const Eigen::MatrixXd& V = vertices[static_cast<std::size_t>(v)];
    stacked_vertices_.middleRows(v * n, n) = V;
    // d/dt R^T V R = R^T (V Omega - Omega V) R; each entry of the commutator is two products.
    const Eigen::MatrixXd commutator =
        (V * Omega - Omega * V).cwiseAbs() +
        rounding::gamma(3) * (V.cwiseAbs() * Omega_abs + Omega_abs * V.cwiseAbs());
    lipschitz_ = lipschitz_.cwiseMax(P_ * commutator * P_ * grow);
    magnitude = magnitude.cwiseMax(P_ * V.cwiseAbs() * P_ * grow);
  }
  if (radius_.size() != 0) magnitude += P_ * radius_ * P_ * grow;
  magnitude_rows_ = magnitude.rowwise().sum() * grow;
  // Per pair of blocks, what the turn needs (prepare()), each quantity for every vertex in a
  // row (the loops over the vertices vectorise).
  for (const RotatingBlock& p : frame_.blocks()) {
    for (const RotatingBlock& q : frame_.blocks()) {
      const auto entry = [&](Eigen::Index v, Eigen::Index r, Eigen::Index c) {
        return stacked_vertices_(v * n + p.first + r, q.first + c);
      };
      const auto push = [&](const auto& value) {
        for (Eigen::Index v = 0; v < vertex_count_; ++v) turn_coefficients_.push_back(value(v));
      };
      if (p.size == 2 && q.size == 2) {
        // X = C + A: C = [[alpha, beta], [-beta, alpha]], A = [[gamma, delta], [delta, -gamma]].
        push([&](Eigen::Index v) { return 0.5 * (entry(v, 0, 0) + entry(v, 1, 1)); });
        push([&](Eigen::Index v) { return 0.5 * (entry(v, 0, 1) - entry(v, 1, 0)); });
        push([&](Eigen::Index v) { return 0.5 * (entry(v, 0, 0) - entry(v, 1, 1)); });
        push([&](Eigen::Index v) { return 0.5 * (entry(v, 0, 1) + entry(v, 1, 0)); });
      } else {
        for (Eigen::Index c = 0; c < q.size; ++c)
          for (Eigen::Index r = 0; r < p.size; ++r) push([&](Eigen::Index v) { return entry(v, r, c); });
      }
    }
  }
  stacked_G_.resize(vertex_count_ * n, n);
  model_rows_ = Eigen::VectorXd::Zero(n);
  model_input_ = Eigen::VectorXd::Zero(n);

  const Eigen::Index m = B.cols();
  R_mid_.resize(n, n);
  R_radius_.resize(n, n);
  H_plus_.resize(n, m);
  H_minus_.resize(n, m);
  if (radius_.size() != 0) turned_.resize(n, n);
  d_lower_.resize(m);
  d_upper_.resize(m);
  d_abs_.resize(m);
  centre_.resize(n);
  half_.resize(n);
  state_magnitude_.resize(n);
  magnitude_.resize(n);
  input_radius_.resize(n);
  input_lower_.resize(n);
  input_upper_.resize(n);
  input_magnitude_.resize(n);
  input_block_sums_.resize(n);
  rotated_magnitude_.resize(n);
  interval_pad_.resize(n);
  vertex_lower_.resize(vertex_count_ * n);
  vertex_upper_.resize(vertex_count_ * n);
}

void RotatingPredictor::widen_for_model_error(const Eigen::Ref<const Eigen::VectorXd>& state_rows,
                                              const Eigen::Ref<const Eigen::VectorXd>& input_pad) {
  LPVBOX_DEMAND(state_rows.size() == dimension() && input_pad.size() == dimension());
  LPVBOX_DEMAND((state_rows.array() >= 0.0).all() && (input_pad.array() >= 0.0).all());
  // |(R^T e)_i| <= sum of |e_j| over i's block; ||z||_inf <= 2 ||w||_inf.
  model_rows_ = 2.0 * (P_ * state_rows) * (1.0 + 4.0 * u);
  model_input_ = (P_ * input_pad) * (1.0 + 4.0 * u);
}

Eigen::MatrixXd RotatingPredictor::vertex_magnitude() const {
  const Eigen::Index n = dimension();
  const auto& blocks = frame_.blocks();
  const double grow = 1.0 + 16.0 * u;
  Eigen::MatrixXd magnitude = Eigen::MatrixXd::Zero(n, n);
  for (const RotatingBlock& p : blocks) {
    for (const RotatingBlock& q : blocks) {
      Eigen::MatrixXd largest = Eigen::MatrixXd::Zero(p.size, q.size);
      for (Eigen::Index v = 0; v < vertex_count_; ++v) {
        const Eigen::MatrixXd X = stacked_vertices_.block(v * n + p.first, q.first, p.size, q.size);
        Eigen::MatrixXd bound;
        if (p.size == 2 && q.size == 2) {
          // X = C + A, C = [[a, b], [-b, a]] conformal, A = [[c, d], [d, -c]]: R_p^T C R_q = C
          // R(phi_q - phi_p) and R_p^T A R_q = A R(phi_p + phi_q), so each entry is at most
          // |(a, b)| + |(c, d)|, and C stays as it is when the two frequencies are equal.
          const double a = 0.5 * (X(0, 0) + X(1, 1)), b = 0.5 * (X(0, 1) - X(1, 0));
          const double c = 0.5 * (X(0, 0) - X(1, 1)), d = 0.5 * (X(0, 1) + X(1, 0));
          const double turning = std::hypot(c, d);
          if (p.frequency == q.frequency) {
            bound = Eigen::MatrixXd::Constant(2, 2, turning);
            bound(0, 0) += std::abs(a);
            bound(1, 1) += std::abs(a);
            bound(0, 1) += std::abs(b);
            bound(1, 0) += std::abs(b);
          } else {
            bound = Eigen::MatrixXd::Constant(2, 2, std::hypot(a, b) + turning);
          }
        } else if (p.size == 1 && q.size == 1) {
          bound = X.cwiseAbs();
        } else {
          bound = Eigen::MatrixXd::Constant(p.size, q.size, X.norm());  // a vector turned
        }
        largest = largest.cwiseMax(bound);
      }
      if (radius_.size() != 0) {
        // |R_p|^T radius |R_q| <= ||radius_pq||_2 on the entries: (|cos|, |sin|) is a unit vector.
        const Eigen::MatrixXd r = radius_.block(p.first, q.first, p.size, q.size);
        if (p.size == 1 && q.size == 1) {
          largest += r;
        } else {
          const Eigen::JacobiSVD<Eigen::MatrixXd> svd(r);
          largest.array() += svd.singularValues()(0) * (1.0 + 1e-12);
        }
      }
      magnitude.block(p.first, q.first, p.size, q.size) = largest * grow;
    }
  }
  return magnitude + residue_turned_;
}

Eigen::Index RotatingPredictor::record_width() const {
  const Eigen::Index n = dimension();
  return 2 * n * n + 2 + stacked_G_.size() + 3 * n + (radius_.size() != 0 ? n * n : 0);
}

void RotatingPredictor::save_record(double* record) const {
  const auto put = [&record](const auto& x) {
    std::copy_n(x.data(), x.size(), record);
    record += x.size();
  };
  put(R_mid_);
  put(R_radius_);
  *record++ = half_width_;
  *record++ = rotation_error_;
  put(stacked_G_);
  put(input_lower_);
  put(input_upper_);
  put(input_radius_);
  if (radius_.size() != 0) put(turned_);
}

void RotatingPredictor::load_record(const double* record) const {
  const auto get = [&record](auto& x) {
    std::copy_n(record, x.size(), x.data());
    record += x.size();
  };
  get(R_mid_);
  get(R_radius_);
  half_width_ = *record++;
  rotation_error_ = *record++;
  get(stacked_G_);
  get(input_lower_);
  get(input_upper_);
  get(input_radius_);
  if (radius_.size() != 0) get(turned_);
}

void RotatingPredictor::prepare(double t0, double t1) const {
  if (memo_ != nullptr) {
    if (const double* record = memo_->find(t0, t1)) {  // a function of [t0, t1] and the model
      load_record(record);
      prepared_t0_ = t0;
      prepared_t1_ = t1;
      return;
    }
  }
  const Eigen::Index n = dimension(), m = B_.cols();
  frame_.enclose(t0, t1, R_mid_, R_radius_);
  const double tm = 0.5 * (t0 + t1);  // the midpoint enclose() turned to
  half_width_ = rounding::up(std::max(t1 - tm, tm - t0));
  rotation_error_ = frame_.rounding_radius(tm);
  // G_i(tm) = R^T Delta A_i R for every vertex at once, block pair by block pair: with
  // R_p = R(phi_p), R_p^T C R_q = C R(phi_q - phi_p) and R_p^T A R_q = A R(phi_p + phi_q)
  // (R(phi) = [[cos, sin], [-sin, cos]]), 8 products per 2 x 2 block and vertex.
  {
    // Row i of vertex v is row i * count + v of stacked_G_.
    const Eigen::Index count = vertex_count_, rows = stacked_G_.rows();
    const double* __restrict k = turn_coefficients_.data();
    for (const RotatingBlock& p : frame_.blocks()) {
      const double cp = R_mid_(p.first, p.first), sp = p.size == 2 ? R_mid_(p.first, p.first + 1) : 0.0;
      for (const RotatingBlock& q : frame_.blocks()) {
        const double cq = R_mid_(q.first, q.first), sq = q.size == 2 ? R_mid_(q.first, q.first + 1) : 0.0;
        double* __restrict g0 = stacked_G_.data() + q.first * rows + p.first * count;  // (p, q)
        if (p.size == 2 && q.size == 2) {
          const double c_diff = cq * cp + sq * sp, s_diff = sq * cp - cq * sp;  // phi_q - phi_p
          const double c_sum = cp * cq - sp * sq, s_sum = sp * cq + cp * sq;    // phi_p + phi_q
          const double *alpha = k, *beta = k + count, *gamma = k + 2 * count, *delta = k + 3 * count;
          double* __restrict g1 = g0 + rows;  // column q + 1
          for (Eigen::Index v = 0; v < count; ++v) {
            const double c0 = alpha[v] * c_diff - beta[v] * s_diff, c1 = alpha[v] * s_diff + beta[v] * c_diff;
            const double a0 = gamma[v] * c_sum - delta[v] * s_sum, a1 = gamma[v] * s_sum + delta[v] * c_sum;
            g0[v] = c0 + a0;
            g1[v] = c1 + a1;
            g0[count + v] = a1 - c1;
            g1[count + v] = c0 - a0;
          }
          k += 4 * count;
        } else if (p.size == 2) {  // R_p^T x = (cp x0 - sp x1, sp x0 + cp x1)
          const double *x0 = k, *x1 = k + count;
          for (Eigen::Index v = 0; v < count; ++v) {
            g0[v] = cp * x0[v] - sp * x1[v];
            g0[count + v] = sp * x0[v] + cp * x1[v];
          }
          k += 2 * count;
        } else if (q.size == 2) {  // x^T R_q = (x0 cq - x1 sq, x0 sq + x1 cq)
          const double *x0 = k, *x1 = k + count;
          double* __restrict g1 = g0 + rows;
          for (Eigen::Index v = 0; v < count; ++v) {
            g0[v] = x0[v] * cq - x1[v] * sq;
            g1[v] = x0[v] * sq + x1[v] * cq;
          }
          k += 2 * count;
        } else {
          for (Eigen::Index v = 0; v < count; ++v) g0[v] = k[v];
          k += count;
        }
      }
    }
  }
  // The input term over the step (the same for every guess of the step's tube): Lemma 1 of
  // H(tm) d = R^T B d, and |H(t) - H(tm)| <= R_radius^T |B|.
  // H = R^T B and its parts H+ = max(H, 0), H- = max(-H, 0), in one pass.
  for (Eigen::Index j = 0; j < m; ++j) {
    const double* __restrict b = B_.col(j).data();
    double* __restrict plus = H_plus_.col(j).data();
    double* __restrict minus = H_minus_.col(j).data();
    const auto put = [&](Eigen::Index i, double h) {
      plus[i] = std::max(h, 0.0);
      minus[i] = std::max(-h, 0.0);
    };
    for (const RotatingBlock& block : frame_.blocks()) {
      const Eigen::Index i = block.first;
      if (block.size == 1) {
        put(i, b[i]);
        continue;
      }
      const double c = R_mid_(i, i), s = R_mid_(i, i + 1);
      put(i, c * b[i] - s * b[i + 1]);
      put(i + 1, s * b[i] + c * b[i + 1]);
    }
  }
  if (!input_.is_constant() || !constant_input_ready_) {
    input_.enclose(t0, t1, d_lower_, d_upper_);
    d_abs_ = d_lower_.cwiseAbs().cwiseMax(d_upper_.cwiseAbs());
    multiply(B_abs_, d_abs_.data(), input_magnitude_.data());    // |B| |d|
    multiply(PB_abs_, d_abs_.data(), input_block_sums_.data());  // P |B| |d|
    input_block_sums_ *= rounding::gamma(2 * static_cast<int>(m) + 4);
    constant_input_ready_ = input_.is_constant();
  }
  detail::lemma1_product(H_plus_.data(), H_minus_.data(), n, m, d_lower_.data(), d_upper_.data(),
                         input_lower_, input_upper_);
  // R_radius^T |B| |d| + gamma P |B| |d| (R_radius is block diagonal and symmetric per block).
  multiply(R_radius_, input_magnitude_.data(), input_radius_.data());
  input_radius_ += input_block_sums_;
  if (radius_.size() != 0) turned_ = R_mid_.cwiseAbs() + R_radius_;  // >= |R(t)| on the step
  prepared_t0_ = t0;
  prepared_t1_ = t1;
  if (memo_ != nullptr) {
    if (double* record = memo_->slot_for(t0, t1)) save_record(record);
  }
}

void RotatingPredictor::remainder_bounds(double t0, double t1,
                                         const Eigen::Ref<const Eigen::VectorXd>& lower,
                                         const Eigen::Ref<const Eigen::VectorXd>& upper,
                                         Eigen::Ref<Eigen::VectorXd> remainder_lower,
                                         Eigen::Ref<Eigen::VectorXd> remainder_upper) const {
  const Eigen::Index n = dimension();
  if (t0 != prepared_t0_ || t1 != prepared_t1_) prepare(t0, t1);
  remainder_lower = input_lower_;
  remainder_upper = input_upper_;

  // The box, as centre +- half (the box extended to 0 for `sum` and `max`, the paper's form).
  const bool extend = aggregation_ != Aggregation::max_lemma1;
  double x_norm = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double lo = extend ? std::min(lower(j), 0.0) : lower(j);
    const double hi = extend ? std::max(upper(j), 0.0) : upper(j);
    centre_(j) = 0.5 * (lo + hi);
    half_(j) = rounding::up(std::max(hi - centre_(j), centre_(j) - lo));
    state_magnitude_(j) = std::max(std::abs(lower(j)), std::abs(upper(j)));  // |w_j| bound
    x_norm = std::max(x_norm, state_magnitude_(j));
  }
  // Every vertex's Lemma 1 bound G_i(tm) w over the box: G_i c +- |G_i| h, one pass over the
  // stacked columns (a loop long enough to vectorise).
  {
    const Eigen::Index rows = stacked_G_.rows();
    double* __restrict y = vertex_lower_.data();
    double* __restrict spread = vertex_upper_.data();
    for (Eigen::Index i = 0; i < rows; ++i) y[i] = spread[i] = 0.0;
    const double* __restrict g = stacked_G_.data();
    for (Eigen::Index j = 0; j < n; ++j, g += rows) {
      const double c = centre_(j), h = half_(j);
      for (Eigen::Index i = 0; i < rows; ++i) {
        y[i] += g[i] * c;
        spread[i] += std::abs(g[i]) * h;
      }
    }
  }
  const bool sum = aggregation_ == Aggregation::sum;
  Eigen::VectorXd& wl = centre_;  // (the centre and half are not needed past this point)
  Eigen::VectorXd& wu = half_;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double* __restrict y = vertex_lower_.data() + i * vertex_count_;  // row i's vertices
    const double* __restrict s = vertex_upper_.data() + i * vertex_count_;
    double lo = y[0] - s[0], hi = y[0] + s[0];
    for (Eigen::Index v = 1; v < vertex_count_; ++v) {
      lo = sum ? lo + (y[v] - s[v]) : std::min(lo, y[v] - s[v]);
      hi = sum ? hi + (y[v] + s[v]) : std::max(hi, y[v] + s[v]);
    }
    wl(i) = lo;
    wu(i) = hi;
  }
  // Pads: the time variation over the step (Lipschitz), the interval radius, the rotation's
  // and the products' rounding, E_0 and the model error, the input's radius, and the sums.
  const double count = sum ? static_cast<double>(vertex_count_) : 1.0;
  const double e = rotation_error_;
  const double rotation_pad = (2.0 * e + e * e + rounding::gamma(4 * static_cast<int>(n) + 8)) * count;
  const Eigen::VectorXd& magnitude = state_magnitude_;  // |w_j| <= max(|lower_j|, |upper_j|)
  Eigen::VectorXd& lip = magnitude_;  // (scratch)
  multiply(lipschitz_, magnitude.data(), lip.data());
  lip *= half_width_ * count;
  if (radius_.size() != 0) {
    // The interval radius: |(R^T X R w)_i| <= sum_k |R_ki| sum_l radius_kl |(R w)_l| for
    // |X| <= radius_, with |(R w)_l| <= |R_mid c|_l + (|R_mid| h)_l + (R_radius (|c| + h))_l
    // on the box c +- h (tighter than |R| |w| when R turns c).
    for (Eigen::Index l = 0; l < n; ++l) {
      double turned_centre = 0.0, spread = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        const double c = 0.5 * (lower(j) + upper(j));
        const double h = rounding::up(std::max(upper(j) - c, c - lower(j)));
        turned_centre += R_mid_(l, j) * c;
        spread += std::abs(R_mid_(l, j)) * h + R_radius_(l, j) * (std::abs(c) + h);
      }
      const double scale = 1.0 + rounding::gamma(2 * static_cast<int>(n) + 2);
      rotated_magnitude_(l) = (std::abs(turned_centre) + spread) * scale +
                              rounding::gamma(2 * static_cast<int>(n) + 2) * x_norm;
    }
    multiply(radius_, rotated_magnitude_.data(), interval_pad_.data());
    for (Eigen::Index i = 0; i < n; ++i) {
      double pad = 0.0;
      for (Eigen::Index k = 0; k < n; ++k) pad += turned_(k, i) * interval_pad_(k);
      lip(i) += pad * (1.0 + rounding::gamma(2 * static_cast<int>(n) + 2));
    }
  }
  const double g = rounding::gamma(4), eta = rounding::underflow(4 * static_cast<int>(n) + 8);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double lo = remainder_lower(i) + wl(i);
    const double hi = remainder_upper(i) + wu(i);
    const double pad = lip(i) + (rotation_pad * magnitude_rows_(i) + residue_rows_(i) + model_rows_(i)) * x_norm +
                       input_radius_(i) + model_input_(i) +
                       g * (std::abs(remainder_lower(i)) + std::abs(remainder_upper(i)) +
                            std::abs(wl(i)) + std::abs(wu(i))) + eta;
    remainder_lower(i) = lo - pad * (1.0 + 8.0 * u);
    remainder_upper(i) = hi + pad * (1.0 + 8.0 * u);
  }
}

void RotatingPredictor::derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& lower,
                                   const Eigen::Ref<const Eigen::VectorXd>& upper,
                                   Eigen::Ref<Eigen::VectorXd> lower_rate,
                                   Eigen::Ref<Eigen::VectorXd> upper_rate) const {
  // Euler evaluates at the grid time: the bounds at [t, t] (their pads are rounding-sized).
  remainder_bounds(t, t, lower, upper, lower_rate, upper_rate);
  for (Eigen::Index i = 0; i < dimension(); ++i) {
    lower_rate(i) += D_(i, i) * lower(i);
    upper_rate(i) += D_(i, i) * upper(i);
  }
}

}  // namespace lpvbox
