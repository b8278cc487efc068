#pragma once
/// @file
/// An a-priori bound of the lateral tracking error from a quadratic Lyapunov function common to
/// every admissible parameter of the lateral rate form (docs/highway.md, "Lateral: the Lyapunov
/// bound"). The interval predictor of the rate form diverges when the speed is low and its box
/// wide (the parameter \f$\rho = \dot v / v\f$ then spans a wide range); the truth does not,
/// and this bound says by how much it can move.

#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/interval/box.hpp>

#include <Eigen/Core>

namespace lpvbox::highway {

/// A quadratic form \f$V(e) = e^\top P e\f$, \f$P = P^\top \succ 0\f$, for the lateral rate form
/// (lateral_rate_system)
/// \f[ \dot e = A(k, c)\, e + b\,\omega_y, \quad A(k, c) = \begin{bmatrix} 0 & 1 \\ -k & -c
///     \end{bmatrix},\ b = \begin{bmatrix} 1 \\ 0 \end{bmatrix},\quad
///     k = \theta_4\theta_5,\ c = \theta_5 - \rho. \f]
/// With \f$W = \sqrt{V}\f$ the state lies in the ellipse \f$\{e^\top P e \le W^2\}\f$, so
/// \f$|e_j| \le W \sqrt{(P^{-1})_{jj}}\f$.
struct LateralLyapunov {
  Eigen::Matrix2d P;        ///< exactly the matrix the certificates check
  double input_gain = 0.0;  ///< upper bound of \f$\sqrt{b^\top P b} = \sqrt{P_{11}}\f$
  Eigen::Vector2d radius;   ///< upper bounds of \f$\sqrt{(P^{-1})_{jj}}\f$
};

/// The form chosen for \f$|\rho| \le\f$ `rho_design` and the box \f$\Pi\f$ of `theta`: P
/// minimises the steady-state bound of \f$|e_1|\f$ (below) over a grid of
/// \f$P = \begin{bmatrix} 1 & p \\ p & q \end{bmatrix}\f$. Deterministic; memoised per
/// (theta, rho_design) for the process (thread-safe). Only the choice of P depends on this
/// search; the soundness comes from certified_decay().
const LateralLyapunov& lateral_lyapunov(const ThetaBox& theta, double rho_design);

/// A decay rate \f$\alpha\f$, certified in outward-rounded interval arithmetic, such that
/// \f[ A(k, c)^\top P + P A(k, c) + \alpha P \preceq 0 \quad \text{for every } k \in [k],\ c \in
/// [c] \f] (checked at the four vertices: the left side is affine in (k, c)). Then along every
/// trajectory with parameters in the box, whatever their variation in time,
/// \f$\dot V \le -\alpha V + 2 W \sqrt{b^\top P b}\,|\omega_y|\f$ (Cauchy-Schwarz in P's inner
/// product). \f$\alpha\f$ may be negative (growth, still a bound); -infinity when nothing can be
/// certified.
double certified_decay(const LateralLyapunov& form, const Bounds& k, const Bounds& c);

/// An upper bound of \f$W(t)\f$ given \f$W(0) \le w_0\f$, \f$\dot W \le -\tfrac{\alpha}{2} W + g\f$
/// with \f$g = \sqrt{P_{11}}\,\overline{\omega_y}\f$ (the comparison lemma):
/// \f[ W(t) \le w_0 e^{-\alpha t / 2} + g \int_0^t e^{-\alpha s / 2}\, ds, \f]
/// evaluated at every time of \f$[t]\f$'s two ends and rounded up. +infinity if an argument is.
double level_after(double w0, double alpha, double gain, const Bounds& t);

/// An upper bound of \f$\max_{e \in \text{box}} \sqrt{e^\top P e}\f$ (convex: the maximum is at
/// a vertex), rounded up.
double level_of(const LateralLyapunov& form, const Box& box);

}  // namespace lpvbox::highway
