#pragma once
// Internal: the comparison system for the Euclidean norms of the rotating blocks (issue 18,
// docs/soundness.md section 7). Not installed.

#include <lpvbox/integrator/metzler_exponential.hpp>
#include <lpvbox/model/uncertain_dynamics.hpp>
#include <lpvbox/predictor/input_term.hpp>
#include <lpvbox/transform/rotating_frame.hpp>

#include <Eigen/Core>

namespace lpvbox::detail {

/// \f$\rho_p \ge \|z_p\|_2\f$ for each block p of the frame (\f$\|z_p\| = \|w_p\|\f$: R(t) is
/// orthogonal). On block p, \f$\dot z_p = (a_p I + \Omega_p) z_p + r_p\f$ with \f$\Omega_p\f$
/// skew, so \f$D^+\|z_p\| \le a_p \|z_p\| + \|r_p\|\f$, and \f$\|r_p\| \le \sum_q \Gamma_{pq}
/// \|z_q\| + g_p(t)\f$ with \f$\Gamma_{pq} = \max_i \|(\Delta A_i + E_0)_{pq}\|_2\f$ (no
/// wrapping: the spectral norm does not see the rotation) and \f$g_p\f$ the largest
/// \f$\|(B d)_p\|\f$. The system \f$\dot\rho = (D_b + \Gamma)\rho + g\f$ is cooperative, so by
/// comparison its solution from \f$\rho(0) \ge \|z_p(0)\|\f$ bounds the norms. It is linear with
/// a forcing that does not depend on the state, so a step is closed form:
/// \f$\rho(t_0 + s) = \rho + \Phi(s)(M\rho + g)\f$ with \f$M = D_b + \Gamma\f$ and
/// \f$0 \le \Phi(s) \le \Phi(h)\f$ for \f$s \le h\f$ (MetzlerExponential, rounding included).
class BlockNormBound {
 public:
  BlockNormBound(const UncertainDynamics& dynamics, const Eigen::MatrixXd& B, InputBounds input,
                 const RotatingFrame& frame);

  /// As RotatingPredictor::widen_for_model_error (z coordinates).
  void widen_for_model_error(const Eigen::Ref<const Eigen::VectorXd>& state_rows,
                             const Eigen::Ref<const Eigen::VectorXd>& input_pad);

  /// Upper bounds of the block norms of a box of z (or w): the norm of its farthest corner.
  void norms_of_box(const Eigen::Ref<const Eigen::VectorXd>& lower,
                    const Eigen::Ref<const Eigen::VectorXd>& upper, Eigen::Ref<Eigen::VectorXd> norms) const;

  Eigen::Index dimension() const { return linear_.rows(); }

  /// One step [t0, t0 + h] of the comparison system: `rho` (upper bounds of the norms at t0)
  /// becomes upper bounds at t0 + h, and `tube` bounds them on the whole step. Sound for the
  /// real times k dt that the computed t0 stands for, rounding included. Allocates only when h
  /// changes (the enclosure of Phi(h)).
  void advance(double t0, double h, Eigen::Ref<Eigen::VectorXd> rho, Eigen::Ref<Eigen::VectorXd> tube);

  /// \f$D_b + \Gamma\f$ (Metzler).
  const Eigen::MatrixXd& linear() const { return linear_; }

 private:
  RotatingFrame frame_;
  Eigen::MatrixXd coupling_;  // Gamma without the model error
  Eigen::MatrixXd linear_;
  InputTerm input_term_;
  Eigen::VectorXd input_pad_;  // per block
  Eigen::VectorXd input_lower_, input_upper_, forcing_, rate_, end_;
  double phi_step_ = 0.0;  // the h of phi_ (0: none yet)
  MetzlerExponential phi_;
};

}  // namespace lpvbox::detail
