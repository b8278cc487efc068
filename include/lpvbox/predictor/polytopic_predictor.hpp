#pragma once
/// @file
/// The polytopic interval predictor of Theorem 1, eq. (IP_main).

#include <lpvbox/model/uncertain_dynamics.hpp>
#include <lpvbox/predictor/input_term.hpp>
#include <lpvbox/predictor/interval_predictor.hpp>
#include <lpvbox/transform/metzler_split.hpp>

namespace lpvbox {

/// Eq. (IP_main) with the centre split \f$A_0 = M - N\f$ (\f$M\f$ Metzler, \f$N \ge 0\f$):
/// \f[ \dot{\underline{x}} = M\underline{x} - N\overline{x} - \Delta A_+\underline{x}^-
///     - \Delta A_-\overline{x}^+ + B^+\underline{d} - B^-\overline{d}, \f]
/// \f[ \dot{\overline{x}} = M\overline{x} - N\underline{x} + \Delta A_+\overline{x}^+
///     + \Delta A_-\underline{x}^- + B^+\overline{d} - B^-\underline{d}. \f]
/// For a Metzler \f$A_0\f$, \f$N = 0\f$ and this is exactly eq. (IP_main). The crosswise
/// \f$-N\overline{x}\f$ term keeps the error dynamics cooperative when \f$A_0\f$ is not Metzler
/// (see MetzlerTransform), so the predictor is sound for any \f$A_0\f$; it is stable when the
/// conditions of Theorem 1 hold for its linear part.
class PolytopicPredictor final : public IntervalPredictor {
 public:
  /// `dynamics` must already be in the coordinates the predictor runs in.
  PolytopicPredictor(const UncertainDynamics& dynamics, const Eigen::MatrixXd& B,
                     InputBounds input);

  Eigen::Index dimension() const override { return split_.metzler_part.rows(); }
  std::string_view equation() const override { return "IP_main"; }
  void derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& lower,
                  const Eigen::Ref<const Eigen::VectorXd>& upper,
                  Eigen::Ref<Eigen::VectorXd> lower_rate,
                  Eigen::Ref<Eigen::VectorXd> upper_rate) const override;

  const Eigen::MatrixXd& metzler_part() const { return split_.metzler_part; }
  const Eigen::MatrixXd& remainder() const { return split_.remainder; }

 private:
  MetzlerSplit split_;
  Eigen::MatrixXd delta_plus_, delta_minus_;
  bool has_remainder_ = false;
  InputTerm input_term_;
};

}  // namespace lpvbox
