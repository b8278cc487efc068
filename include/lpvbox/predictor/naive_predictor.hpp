#pragma once
/// @file
/// The naive interval predictor, eq. (IP_direct): a baseline that diverges even for stable
/// systems (the paper's motivating example).

#include <lpvbox/interval/interval_matrix.hpp>
#include <lpvbox/predictor/input_term.hpp>
#include <lpvbox/predictor/interval_predictor.hpp>

namespace lpvbox {

/// Eq. (IP_direct): Lemma 1 (eq. Interval2) applied to \f$A x\f$ with
/// \f$\underline{A} \le A(\theta) \le \overline{A}\f$,
/// \f[ \dot{\underline{x}} = \underline{A}^+\underline{x}^+ - \overline{A}^+\underline{x}^-
///     - \underline{A}^-\overline{x}^+ + \overline{A}^-\overline{x}^- + B^+\underline{d}
///     - B^-\overline{d}, \f]
/// and symmetrically for \f$\dot{\overline{x}}\f$.
class NaivePredictor final : public IntervalPredictor {
 public:
  NaivePredictor(const IntervalMatrix& hull, const Eigen::MatrixXd& B, InputBounds input);

  Eigen::Index dimension() const override { return lower_plus_.rows(); }
  std::string_view equation() const override { return "IP_direct"; }
  void derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& lower,
                  const Eigen::Ref<const Eigen::VectorXd>& upper,
                  Eigen::Ref<Eigen::VectorXd> lower_rate,
                  Eigen::Ref<Eigen::VectorXd> upper_rate) const override;

  /// Eq. (IP_direct) is inclusion-monotone as a whole (Lemma 1), so its linear part is taken as
  /// zero and the whole right-hand side is the monotone remainder.
  const Eigen::MatrixXd& linear_metzler() const override { return zero_; }
  const Eigen::MatrixXd& linear_cross() const override { return zero_; }
  void remainder_bounds(double t0, double t1, const Eigen::Ref<const Eigen::VectorXd>& lower,
                        const Eigen::Ref<const Eigen::VectorXd>& upper,
                        Eigen::Ref<Eigen::VectorXd> remainder_lower,
                        Eigen::Ref<Eigen::VectorXd> remainder_upper) const override;

 private:
  /// Adds the state term of eq. (IP_direct) to the rates.
  void add_state_term(const Eigen::Ref<const Eigen::VectorXd>& lower,
                      const Eigen::Ref<const Eigen::VectorXd>& upper,
                      Eigen::Ref<Eigen::VectorXd> lower_rate, Eigen::Ref<Eigen::VectorXd> upper_rate) const;

  Eigen::MatrixXd zero_;
  Eigen::VectorXd row_sums_;  // sum_j max(|A_lo,ij|, |A_hi,ij|), for the rounding bound
  Eigen::MatrixXd lower_plus_, lower_minus_, upper_plus_, upper_minus_;  // A_lo^+, A_lo^-, A_hi^+, A_hi^-
  InputTerm input_term_;
};

}  // namespace lpvbox
