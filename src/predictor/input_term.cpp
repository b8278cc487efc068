#include <lpvbox/errors.hpp>
#include <lpvbox/interval/interval_arithmetic.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/predictor/input_term.hpp>

#include "../numerics/step_memo.hpp"

#include <algorithm>
#include <cmath>

namespace lpvbox {

InputTerm::InputTerm(const Eigen::MatrixXd& B, InputBounds input) : input_(std::move(input)) {
  fill(B);
}

void InputTerm::assign(const Eigen::MatrixXd& B, const InputBounds& input) {
  memo_ = nullptr;  // lent for the term it was
  input_ = input;
  fill(B);
}

void InputTerm::fill(const Eigen::MatrixXd& B) {
  LPVBOX_DEMAND(input_.dimension() == B.cols());
  B_plus_ = positive_part(B);
  B_minus_ = negative_part(B);
  d_lower_.resize(B.cols());
  d_upper_.resize(B.cols());
  B_row_sums_ = B.cwiseAbs().rowwise().sum();
  if (!input_.is_constant()) return;
  input_.evaluate(0.0, d_lower_, d_upper_);
  const Eigen::Index n = B.rows(), m = B.cols();
  if (n >= 2 && m < 128) {
    // B+ d_lo - B- d_hi with the operations of Eigen's matrix-vector products (and no
    // temporaries: a refilled term allocates nothing).
    constant_lower_.resize(n);
    constant_upper_.resize(n);
    detail::lemma1_product(B_plus_.data(), B_minus_.data(), n, m, d_lower_.data(), d_upper_.data(),
                           constant_lower_, constant_upper_);
  } else {
    constant_lower_ = B_plus_ * d_lower_ - B_minus_ * d_upper_;
    constant_upper_ = B_plus_ * d_upper_ - B_minus_ * d_lower_;
  }
  enclosed_lower_.resize(n);
  enclosed_upper_.resize(n);
  compute_enclosure(0.0, 0.0, enclosed_lower_, enclosed_upper_);
}

void InputTerm::enclose(double t0, double t1, Eigen::Ref<Eigen::VectorXd> lower,
                        Eigen::Ref<Eigen::VectorXd> upper) const {
  if (input_.is_constant()) {
    lower = enclosed_lower_;
    upper = enclosed_upper_;
    return;
  }
  compute_enclosure(t0, t1, lower, upper);
}

void InputTerm::enclose_varying_into(double t0, double t1, double* lower, double* upper) const {
  const Eigen::Index n = B_plus_.rows();
  if (n == 2 && B_plus_.cols() == 2) {
    // compute_enclosure's operations for 2 states and 2 inputs (the longitudinal model), on
    // local arrays: the same values.
    double dl[2], du[2];
    Eigen::Map<Eigen::VectorXd> d_lower(dl, 2), d_upper(du, 2);
    input_.enclose(t0, t1, d_lower, d_upper);
    Eigen::Map<Eigen::Vector2d> l(lower), u(upper);
    detail::lemma1_product(B_plus_.data(), B_minus_.data(), 2, 2, dl, du, l, u);
    const double d_norm = std::max(std::max(std::abs(dl[0]), std::abs(dl[1])),
                                   std::max(std::abs(du[0]), std::abs(du[1])));
    const double g = rounding::gamma(2 * 2 + 1) * d_norm, eta = rounding::underflow(2 * 2);
    for (Eigen::Index i = 0; i < 2; ++i) {
      const double pad = g * B_row_sums_(i) + eta;
      lower[i] -= pad;
      upper[i] += pad;
    }
    return;
  }
  Eigen::Map<Eigen::VectorXd> l(lower, n), u(upper, n);
  compute_enclosure(t0, t1, l, u);
}

void InputTerm::compute_enclosure(double t0, double t1, Eigen::Ref<Eigen::VectorXd> lower,
                                  Eigen::Ref<Eigen::VectorXd> upper) const {
  if (d_lower_.size() == 0) {
    lower.setZero();
    upper.setZero();
    return;
  }
  if (memo_ != nullptr) {
    if (const double* record = memo_->find(t0, t1)) {  // a function of [t0, t1], B and the input
      const Eigen::Index n = lower.size();
      for (Eigen::Index i = 0; i < n; ++i) {
        lower(i) = record[i];
        upper(i) = record[n + i];
      }
      return;
    }
  }
  input_.enclose(t0, t1, d_lower_, d_upper_);
  // eq. (Interval1), each row a sum of 2m products, within gamma(2m) sum_j |B_ij| max|d|.
  const Eigen::Index n = B_plus_.rows(), m_cols = B_plus_.cols();
  if (n >= 2 && m_cols < 128) {
    // Eigen's column-major matrix-vector product (below), written out for these sizes.
    detail::lemma1_product(B_plus_.data(), B_minus_.data(), n, m_cols, d_lower_.data(),
                           d_upper_.data(), lower, upper);
  } else {
    lower.noalias() = B_plus_ * d_lower_;
    lower.noalias() -= B_minus_ * d_upper_;
    upper.noalias() = B_plus_ * d_upper_;
    upper.noalias() -= B_minus_ * d_lower_;
  }
  const int m = static_cast<int>(d_lower_.size());
  // max |d| as a plain loop (Eigen's reductions cost more than the product at these sizes).
  double d_norm = 0.0;
  for (int j = 0; j < m; ++j)
    d_norm = std::max(d_norm, std::max(std::abs(d_lower_(j)), std::abs(d_upper_(j))));
  const double g = rounding::gamma(2 * m + 1) * d_norm, eta = rounding::underflow(2 * m);
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    const double pad = g * B_row_sums_(i) + eta;
    lower(i) -= pad;
    upper(i) += pad;
  }
  if (memo_ != nullptr) {
    if (double* record = memo_->slot_for(t0, t1)) {
      for (Eigen::Index i = 0; i < n; ++i) {
        record[i] = lower(i);
        record[n + i] = upper(i);
      }
    }
  }
}

void InputTerm::evaluate_varying(double t, Eigen::Ref<Eigen::VectorXd> lower,
                                 Eigen::Ref<Eigen::VectorXd> upper) const {
  input_.evaluate(t, d_lower_, d_upper_);
  // eq. (Interval1) for B d(t).
  lower.noalias() = B_plus_ * d_lower_;
  lower.noalias() -= B_minus_ * d_upper_;
  upper.noalias() = B_plus_ * d_upper_;
  upper.noalias() -= B_minus_ * d_lower_;
}

}  // namespace lpvbox
