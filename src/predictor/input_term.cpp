#include <lpvbox/errors.hpp>
#include <lpvbox/interval/interval_arithmetic.hpp>
#include <lpvbox/predictor/input_term.hpp>

namespace lpvbox {

InputTerm::InputTerm(const Eigen::MatrixXd& B, InputBounds input)
    : B_plus_(positive_part(B)),
      B_minus_(negative_part(B)),
      input_(std::move(input)),
      d_lower_(B.cols()),
      d_upper_(B.cols()) {
  LPVBOX_DEMAND(input_.dimension() == B.cols());
  if (input_.is_constant()) {
    input_.evaluate(0.0, d_lower_, d_upper_);
    constant_lower_ = B_plus_ * d_lower_ - B_minus_ * d_upper_;
    constant_upper_ = B_plus_ * d_upper_ - B_minus_ * d_lower_;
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
