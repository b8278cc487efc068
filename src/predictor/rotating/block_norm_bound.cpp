#include "block_norm_bound.hpp"

#include "../../numerics/grid_time_enclosure.hpp"

#include <lpvbox/errors.hpp>
#include <lpvbox/interval/rounding.hpp>

#include <algorithm>
#include <cmath>

namespace lpvbox::detail {
namespace {

constexpr double u = rounding::unit;
constexpr double round_up = 1.0 + 16.0 * u;  // the few roundings of a closed form

/// The spectral norm of a block of 1x1, 1x2, 2x1 or 2x2, rounded up. For [[a, b], [c, d]],
/// sigma_max = (hypot(a + d, b - c) + hypot(a - d, b + c)) / 2.
double spectral_norm(const Eigen::Ref<const Eigen::MatrixXd>& X) {
  if (X.rows() == 2 && X.cols() == 2) {
    const double a = X(0, 0), b = X(0, 1), c = X(1, 0), d = X(1, 1);
    return 0.5 * (std::hypot(a + d, b - c) + std::hypot(a - d, b + c)) * round_up;
  }
  return X.norm() * round_up;  // a vector (or a number): its Euclidean norm
}

}  // namespace

BlockNormBound::BlockNormBound(const UncertainDynamics& dynamics, const Eigen::MatrixXd& B,
                               InputBounds input, const RotatingFrame& frame)
    : frame_(frame), input_term_(B, std::move(input)) {
  const Eigen::Index n = dynamics.dimension();
  const auto& blocks = frame_.blocks();
  const auto m = static_cast<Eigen::Index>(blocks.size());
  LPVBOX_DEMAND(frame_.dimension() == n && B.rows() == n);
  const Eigen::MatrixXd residue = dynamics.A0() - frame_.real_parts() - frame_.generator();
  std::vector<Eigen::MatrixXd> vertices;
  Eigen::MatrixXd radius;
  if (dynamics.form() == DynamicsForm::interval) {
    // ||X|| <= || |centre| + radius || over the box (the norm is monotone on nonnegative matrices).
    radius = 0.5 * (dynamics.delta_plus() + dynamics.delta_minus());
    vertices.push_back((0.5 * (dynamics.delta_plus() - dynamics.delta_minus())).cwiseAbs() +
                       radius * (1.0 + 4.0 * u));
  } else {
    vertices = dynamics.vertices();
  }
  coupling_ = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index p = 0; p < m; ++p) {
    const RotatingBlock& bp = blocks[static_cast<std::size_t>(p)];
    for (Eigen::Index q = 0; q < m; ++q) {
      const RotatingBlock& bq = blocks[static_cast<std::size_t>(q)];
      double largest = 0.0;
      for (const Eigen::MatrixXd& V : vertices) {
        largest = std::max(largest, spectral_norm(V.block(bp.first, bq.first, bp.size, bq.size)));
      }
      // E_0's part: its Frobenius norm (E_0 is rounding-sized), (1 + 4u) for its subtraction.
      const double e0 = residue.block(bp.first, bq.first, bp.size, bq.size).norm() * (1.0 + 4.0 * u);
      coupling_(p, q) = (largest + e0) * round_up;
    }
  }
  linear_ = coupling_;
  for (Eigen::Index p = 0; p < m; ++p) linear_(p, p) += blocks[static_cast<std::size_t>(p)].real_part;
  input_pad_ = Eigen::VectorXd::Zero(m);
  input_lower_.resize(n);
  input_upper_.resize(n);
  forcing_.resize(m);
  rate_.resize(m);
  end_.resize(m);
}

void BlockNormBound::widen_for_model_error(const Eigen::Ref<const Eigen::VectorXd>& state_rows,
                                           const Eigen::Ref<const Eigen::VectorXd>& input_pad) {
  const auto& blocks = frame_.blocks();
  const auto m = static_cast<Eigen::Index>(blocks.size());
  // ||e_p|| <= sum_{j in p} |e_j| <= sum_{j in p} state_rows_j ||z||_inf + input_pad_j, and
  // ||z||_inf <= max_q rho_q <= sum_q rho_q.
  linear_ = coupling_;
  phi_step_ = 0.0;  // Phi is of the new linear part
  for (Eigen::Index p = 0; p < m; ++p) {
    const RotatingBlock& b = blocks[static_cast<std::size_t>(p)];
    const double rows = state_rows.segment(b.first, b.size).sum() * round_up;
    linear_.row(p).array() += rows;
    linear_(p, p) += b.real_part;
    input_pad_(p) = input_pad.segment(b.first, b.size).sum() * round_up;
  }
}

void BlockNormBound::norms_of_box(const Eigen::Ref<const Eigen::VectorXd>& lower,
                                  const Eigen::Ref<const Eigen::VectorXd>& upper,
                                  Eigen::Ref<Eigen::VectorXd> out) const {
  const auto& blocks = frame_.blocks();
  LPVBOX_DEMAND(out.size() == static_cast<Eigen::Index>(blocks.size()));
  for (std::size_t p = 0; p < blocks.size(); ++p) {
    const RotatingBlock& b = blocks[p];
    double square = 0.0;
    for (Eigen::Index j = b.first; j < b.first + b.size; ++j) {
      const double a = std::max(std::abs(lower(j)), std::abs(upper(j)));
      square += a * a;
    }
    out(static_cast<Eigen::Index>(p)) = std::sqrt(square) * round_up;
  }
}

void BlockNormBound::advance(double t0, double h, Eigen::Ref<Eigen::VectorXd> rho,
                             Eigen::Ref<Eigen::VectorXd> tube) {
  const Eigen::Index m = dimension();
  LPVBOX_DEMAND(rho.size() == m && tube.size() == m && h > 0.0);
  if (phi_step_ != h) {
    phi_ = enclose_metzler_exponential(linear_, h, h);
    phi_step_ = h;
  }
  // The real step is [t0, t0 + h] with t0 = k dt + j h exactly; the computed times widened.
  const double t_begin = time_below(t0), t_end = time_above(t0 + h);
  // g: the largest ||(B d)_p|| over the step, from the box of B d (rounding included).
  input_term_.enclose(t_begin, t_end, input_lower_, input_upper_);
  norms_of_box(input_lower_, input_upper_, forcing_);
  forcing_ += input_pad_;
  // rate = M rho + g, each row within e of the computed value.
  const int terms = 2 * static_cast<int>(m) + 2;
  const double g = rounding::gamma(terms), eta = rounding::underflow(terms);
  double rate_error = 0.0, rho_norm = 0.0, rate_norm = 0.0;
  for (Eigen::Index i = 0; i < m; ++i) {
    double r = forcing_(i), magnitude = forcing_(i);
    for (Eigen::Index j = 0; j < m; ++j) {
      r += linear_(i, j) * rho(j);
      magnitude += std::abs(linear_(i, j)) * rho(j);
    }
    rate_(i) = r;
    rate_error = std::max(rate_error, g * magnitude + eta);
    rho_norm = std::max(rho_norm, std::abs(rho(i)));
    rate_norm = std::max(rate_norm, std::abs(r));
  }
  // rho(t0 + s) = rho + Phi(s) rate with 0 <= Phi(s) <= Phi(h) = [phi_lower, phi_upper]:
  // the end with both bounds of Phi, the tube with Phi(h) on the positive part of the rate.
  Eigen::VectorXd& end = end_;
  for (Eigen::Index i = 0; i < m; ++i) {
    double e = rho(i), t = rho(i), rows = 0.0;
    for (Eigen::Index j = 0; j < m; ++j) {
      const double plus = std::max(rate_(j) + rate_error, 0.0), minus = std::max(rate_error - rate_(j), 0.0);
      e += phi_.phi_upper(i, j) * plus - phi_.phi_lower(i, j) * minus;
      t += phi_.phi_upper(i, j) * plus;
      rows += phi_.phi_upper(i, j);
    }
    const double slack = g * (rho_norm + rows * (rate_norm + rate_error)) + eta;
    end(i) = e + slack;
    tube(i) = t + slack;
  }
  rho = end;
}

}  // namespace lpvbox::detail
