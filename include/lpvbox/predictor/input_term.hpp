#pragma once
/// @file
/// The input term shared by both predictors.

#include <lpvbox/model/input_bounds.hpp>

#include <Eigen/Core>

namespace lpvbox {

namespace detail {
struct InputMemoAccess;  // src/predictor/input_memo_access.hpp: a cache's memo (internal)
class StepMemo;          // src/numerics/step_memo.hpp
}  // namespace detail

/// Bounds of \f$B d(t)\f$ by eq. (Interval1):
/// \f$B^+\underline{d}(t) - B^-\overline{d}(t) \le B d(t) \le B^+\overline{d}(t) - B^-\underline{d}(t)\f$.
/// Constant input bounds are evaluated once; time-varying ones at each call, without allocation.
/// Not thread-safe (it keeps scratch vectors); use one per thread.
class InputTerm {
 public:
  InputTerm(const Eigen::MatrixXd& B, InputBounds input);
  /// Becomes InputTerm(B, input) in this object's storage: no allocation when B has the size of
  /// the last one.
  void assign(const Eigen::MatrixXd& B, const InputBounds& input);

  /// Writes the lower and upper bounds of B d(t) into `lower` and `upper` (size n).
  void evaluate(double t, Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper) const {
    if (input_.is_constant()) {  // the common case, inline: two copies of n numbers
      lower = constant_lower_;
      upper = constant_upper_;
    } else {
      evaluate_varying(t, lower, upper);
    }
  }

  /// Guaranteed bounds of B d(t) for every t in [t0, t1] and every admissible d(t), the
  /// rounding of the products included (for GuaranteedIntegrator; no allocation).
  void enclose(double t0, double t1, Eigen::Ref<Eigen::VectorXd> lower,
               Eigen::Ref<Eigen::VectorXd> upper) const;
  /// enclose() into arrays of n values (the same values). (Inline: every step of the
  /// guaranteed integrator asks, and most inputs are constant.)
  void enclose_into(double t0, double t1, double* lower, double* upper) const {
    if (input_.is_constant()) {
      const Eigen::Index n = enclosed_lower_.size();
      for (Eigen::Index i = 0; i < n; ++i) {
        lower[i] = enclosed_lower_.data()[i];
        upper[i] = enclosed_upper_.data()[i];
      }
      return;
    }
    enclose_varying_into(t0, t1, lower, upper);
  }

  const InputBounds& input() const { return input_; }
  const Eigen::MatrixXd& B_plus() const { return B_plus_; }
  const Eigen::MatrixXd& B_minus() const { return B_minus_; }

 private:
  void evaluate_varying(double t, Eigen::Ref<Eigen::VectorXd> lower,
                        Eigen::Ref<Eigen::VectorXd> upper) const;
  /// The constructor's work for `B` and input_, in place.
  void fill(const Eigen::MatrixXd& B);
  /// enclose() computed from the input (what enclose() returns is these for a constant input).
  void enclose_varying_into(double t0, double t1, double* lower, double* upper) const;
  void compute_enclosure(double t0, double t1, Eigen::Ref<Eigen::VectorXd> lower,
                         Eigen::Ref<Eigen::VectorXd> upper) const;

  Eigen::MatrixXd B_plus_;
  Eigen::MatrixXd B_minus_;
  InputBounds input_;
  Eigen::VectorXd constant_lower_;
  Eigen::VectorXd constant_upper_;
  Eigen::VectorXd enclosed_lower_, enclosed_upper_;  // constant input: enclose() is these
  Eigen::VectorXd B_row_sums_;                       // sum_j |B_ij|, for the rounding bound
  mutable Eigen::VectorXd d_lower_;
  mutable Eigen::VectorXd d_upper_;
  // A time-varying input's enclosures kept across predictions (a PredictionCache's; null: none).
  detail::StepMemo* memo_ = nullptr;
  friend struct detail::InputMemoAccess;
};

}  // namespace lpvbox
