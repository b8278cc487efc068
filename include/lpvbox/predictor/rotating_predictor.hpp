#pragma once
/// @file
/// The polytopic predictor in rotating coordinates (issue 18): eq. (IP_main) with known
/// time-varying vertex and input matrices, for centres with lightly damped pairs.

#include <lpvbox/model/uncertain_dynamics.hpp>
#include <lpvbox/predictor/aggregation.hpp>
#include <lpvbox/predictor/input_term.hpp>
#include <lpvbox/predictor/interval_predictor.hpp>
#include <lpvbox/transform/rotating_frame.hpp>

#include <Eigen/Core>

#include <vector>

namespace lpvbox {

namespace detail {
struct RotatingStepAccess;  // src/predictor/rotating/step_access.hpp: the step's R (internal)
class StepMemo;             // src/numerics/step_memo.hpp: prepared steps kept by a cache
}

/// In \f$z = S^{-1}(x - x_c)\f$ the dynamics are \f$\dot z = (D + \Omega) z + (E_0 + \Delta
/// A(\theta)) z + B d\f$ (RotatingFrame); in \f$w = R(t)^T z\f$ they become
/// \f[ \dot w = D w + G(t, \theta)\, w + H(t)\, d, \qquad G = R^T (E_0 + \Delta A) R,\quad
///     H = R^T B, \f]
/// with D diagonal (Metzler) and as stable as A0. The predictor is eq. (IP_main) with \f$A_0 =
/// D\f$ and the vertices \f$G_i(t) = R(t)^T \Delta A_i R(t)\f$: for each vertex the Lemma 1
/// bound of \f$G_i(t) w\f$ over the box, aggregated over the vertices as Aggregation says
/// (`sum`: their sum on the box extended to 0; `max`: the largest on that box; `max_lemma1`:
/// the largest on the box itself), and Lemma 1 for \f$H(t) d\f$.
///
/// Over a step \f$[t_0, t_1]\f$ the matrices are enclosed around the midpoint \f$t_m\f$:
/// \f$|G_i(t) - G_i(t_m)| \le |t - t_m|\, P |\Delta A_i \Omega - \Omega \Delta A_i| P\f$ (the
/// derivative of \f$R^T \Delta A_i R\f$ is \f$R^T [\Delta A_i, \Omega] R\f$ and \f$|R| \le P\f$,
/// the block ones), and \f$H\f$ with RotatingFrame::enclose. \f$E_0\f$, the interval form's
/// radius and the model error enter as nonnegative pads (docs/soundness.md, section 7).
/// The interval form is the vertex at its centre with a radius that turns with \f$|R|\f$.
class RotatingPredictor final : public IntervalPredictor {
 public:
  /// `dynamics` and `B` in the coordinates z (MetzlerTransform::apply, S^-1 B); `centre` is
  /// the computed \f$S^{-1} A_0 S\f$ (= dynamics.A0()).
  RotatingPredictor(const UncertainDynamics& dynamics, const Eigen::MatrixXd& B, InputBounds input,
                    RotatingFrame frame, Aggregation aggregation = Aggregation::max_lemma1);

  Eigen::Index dimension() const override { return D_.rows(); }
  std::string_view equation() const override { return "IP_main (rotating)"; }
  void derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& lower,
                  const Eigen::Ref<const Eigen::VectorXd>& upper,
                  Eigen::Ref<Eigen::VectorXd> lower_rate,
                  Eigen::Ref<Eigen::VectorXd> upper_rate) const override;
  const Eigen::MatrixXd& linear_metzler() const override { return D_; }
  const Eigen::MatrixXd& linear_cross() const override { return zero_; }
  void remainder_bounds(double t0, double t1, const Eigen::Ref<const Eigen::VectorXd>& lower,
                        const Eigen::Ref<const Eigen::VectorXd>& upper,
                        Eigen::Ref<Eigen::VectorXd> remainder_lower,
                        Eigen::Ref<Eigen::VectorXd> remainder_upper) const override;

  /// The error of the z-coordinate dynamics themselves (as PolytopicPredictor's, in z):
  /// \f$|e_j| \le\f$ `state_rows`\f$_j \|z\|_\infty\f$ + `input_pad`\f$_j\f$; seen in w through
  /// \f$R^T\f$ (a block's rows add) with \f$\|z\|_\infty \le 2 \|w\|_\infty\f$.
  void widen_for_model_error(const Eigen::Ref<const Eigen::VectorXd>& state_rows,
                             const Eigen::Ref<const Eigen::VectorXd>& input_pad);

  const RotatingFrame& frame() const { return frame_; }
  /// The constant matrices that bound the vertex term at every time: \f$|G(t, \theta)| \le\f$
  /// this, entrywise (\f$P(|\Delta A_i| + |E_0|)P\f$, the interval radius included, maximised
  /// over the vertices). The dominating predictor of the certificate uses it (docs/soundness.md).
  Eigen::MatrixXd vertex_magnitude() const;
  Aggregation aggregation() const { return aggregation_; }

 private:
  friend struct detail::RotatingStepAccess;
  /// Gc_i = R(tm)^T Delta A_i R(tm) for every vertex, H(tm), and the radii, for [t0, t1].
  void prepare(double t0, double t1) const;

  RotatingFrame frame_;
  Aggregation aggregation_;
  Eigen::Index vertex_count_ = 0;
  Eigen::MatrixXd D_, zero_;
  Eigen::MatrixXd stacked_vertices_;  // Delta A_i (z), rows i n .. i n + n - 1
  // Per pair of blocks (p, q) and vertex: alpha, beta, gamma, delta of a 2 x 2 block (its
  // conformal and anti-conformal parts), else the block's entries in column order.
  std::vector<double> turn_coefficients_;
  Eigen::MatrixXd radius_;            // the interval form's radius (empty for a polytope)
  Eigen::MatrixXd B_, B_abs_, PB_abs_;  // in z; |B|, P |B|
  Eigen::MatrixXd P_;                 // block ones
  Eigen::MatrixXd lipschitz_;         // max_i P |Delta A_i Omega - Omega Delta A_i| P
  Eigen::VectorXd magnitude_rows_;    // row sums of max_i P |Delta A_i| P (+ radius)
  Eigen::MatrixXd residue_turned_;    // P |E_0| P, rounded up
  Eigen::VectorXd residue_rows_;      // its row sums
  Eigen::VectorXd model_rows_, model_input_;  // in w
  InputBounds input_;
  // The step the matrices were prepared for, and them.
  mutable double prepared_t0_ = 1.0, prepared_t1_ = 0.0;  // an empty interval: none yet
  mutable double half_width_ = 0.0, rotation_error_ = 0.0;
  mutable Eigen::MatrixXd R_mid_, R_radius_, stacked_G_, H_plus_, H_minus_;
  mutable Eigen::MatrixXd turned_;  // |R_mid| + R_radius (interval form)
  mutable Eigen::VectorXd rotated_magnitude_, interval_pad_;  // |R w| bounds, radius_ |R w|
  mutable Eigen::VectorXd d_lower_, d_upper_, d_abs_;
  mutable Eigen::VectorXd centre_, half_, state_magnitude_, magnitude_;
  mutable Eigen::VectorXd vertex_lower_, vertex_upper_;
  mutable Eigen::VectorXd input_lower_, input_upper_, input_radius_;  // the step's input term
  mutable Eigen::VectorXd input_magnitude_, input_block_sums_;  // |B| |d|, gamma P |B| |d|
  mutable bool constant_input_ready_ = false;  // a constant input's d and sums are computed
  // Prepared steps kept across predictions (a PredictionCache's; null: none).
  detail::StepMemo* memo_ = nullptr;
  /// The numbers of a prepared step that remainder_bounds() reads, to and from a memo record.
  Eigen::Index record_width() const;
  void save_record(double* record) const;
  void load_record(const double* record) const;
};

}  // namespace lpvbox
