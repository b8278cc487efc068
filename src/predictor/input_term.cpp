#include <lpvbox/errors.hpp>
#include <lpvbox/interval/interval_arithmetic.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/predictor/input_term.hpp>

#include <algorithm>

namespace lpvbox {

InputTerm::InputTerm(const Eigen::MatrixXd& B, InputBounds input)
    : B_plus_(positive_part(B)),
      B_minus_(negative_part(B)),
      input_(std::move(input)),
      d_lower_(B.cols()),
      d_upper_(B.cols()) {
  LPVBOX_DEMAND(input_.dimension() == B.cols());
  B_row_sums_ = B.cwiseAbs().rowwise().sum();
  if (input_.is_constant()) {
    input_.evaluate(0.0, d_lower_, d_upper_);
    constant_lower_ = B_plus_ * d_lower_ - B_minus_ * d_upper_;
    constant_upper_ = B_plus_ * d_upper_ - B_minus_ * d_lower_;
    Eigen::VectorXd lower(B.rows()), upper(B.rows());
    enclose(0.0, 0.0, lower, upper);  // computed while enclosed_lower_ is still empty
    enclosed_lower_ = std::move(lower);
    enclosed_upper_ = std::move(upper);
  }
}

void InputTerm::enclose(double t0, double t1, Eigen::Ref<Eigen::VectorXd> lower,
                        Eigen::Ref<Eigen::VectorXd> upper) const {
  if (input_.is_constant() && enclosed_lower_.size() == lower.size()) {
    lower = enclosed_lower_;
    upper = enclosed_upper_;
    return;
  }
  if (d_lower_.size() == 0) {
    lower.setZero();
    upper.setZero();
    return;
  }
  input_.enclose(t0, t1, d_lower_, d_upper_);
  // eq. (Interval1), each row a sum of 2m products, within gamma(2m) sum_j |B_ij| max|d|.
  const Eigen::Index n = B_plus_.rows(), m_cols = B_plus_.cols();
  if (n >= 2 && m_cols < 128) {
    // Eigen's column-major matrix-vector product (below), written out for these sizes.
    detail::lemma1_product(B_plus_.data(), B_minus_.data(), n, m_cols, d_lower_.data(), d_upper_.data(),
                           lower, upper);
  } else {
    lower.noalias() = B_plus_ * d_lower_;
    lower.noalias() -= B_minus_ * d_upper_;
    upper.noalias() = B_plus_ * d_upper_;
    upper.noalias() -= B_minus_ * d_lower_;
  }
  const int m = static_cast<int>(d_lower_.size());
  const double d_norm = std::max(d_lower_.cwiseAbs().maxCoeff(), d_upper_.cwiseAbs().maxCoeff());
  const double g = rounding::gamma(2 * m + 1) * d_norm, eta = rounding::underflow(2 * m);
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    const double pad = g * B_row_sums_(i) + eta;
    lower(i) -= pad;
    upper(i) += pad;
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
