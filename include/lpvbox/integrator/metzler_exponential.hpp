#pragma once
/// @file
/// Rigorous enclosures of \f$e^{Jh}\f$ and \f$\Phi(h) = \int_0^h e^{J\tau} d\tau\f$ for a
/// Metzler matrix J, rounding included.

#include <Eigen/Core>

namespace lpvbox {

/// Elementwise enclosures, valid for every step length \f$h \in [h_{lo}, h_{hi}]\f$:
/// \f$0 \le\f$ `exp_lower` \f$\le e^{Jh} \le\f$ `exp_upper` and
/// \f$0 \le\f$ `phi_lower` \f$\le \Phi(h) \le\f$ `phi_upper`.
struct MetzlerExponential {
  Eigen::MatrixXd exp_lower, exp_upper;
  Eigen::MatrixXd phi_lower, phi_upper;
};

/// Encloses \f$e^{Jh}\f$ and \f$\Phi(h)\f$ as blocks of \f$e^{Kh}\f$,
/// \f$K = \begin{pmatrix} J & I \\ 0 & 0 \end{pmatrix}\f$ (Van Loan). K is Metzler, so with
/// \f$c = \max_i(-J_{ii}, 0)\f$ the shifted \f$K' = K + cI\f$ is nonnegative and
/// \f$e^{Kh} = e^{-ch} e^{K'h}\f$ is computed with nonnegative terms only: a Taylor series of
/// \f$e^{K'h/2^s}\f$ with a bound on its tail, times an enclosure of \f$e^{-ch/2^s}\f$, then s
/// squarings. Every product of nonnegative matrices is enclosed with Higham's \f$\gamma_m\f$
/// (rounding.hpp), so the result does not depend on the rounding mode or the order of sums.
/// @throws InternalError when J is not a square Metzler matrix or the interval of h is invalid.
/// @throws NumericalError when \f$\|K' h\|\f$ is too large to be represented (overflow).
MetzlerExponential enclose_metzler_exponential(const Eigen::MatrixXd& J, double h_lower,
                                               double h_upper);

}  // namespace lpvbox
