#pragma once
/// @file
/// Exact trajectories of the true system of eq. (LPV_syst) for a piecewise-constant parameter and
/// an input that follows the (piecewise-linear) input bounds: the reference `validate` checks a
/// prediction against.

#include <lpvbox/model/lpv_system.hpp>
#include <lpvbox/prediction.hpp>

#include <Eigen/Core>

#include <vector>

namespace lpvbox::validation {

/// One piece of a switching signal: the state matrix \f$A(\theta)\f$ held on the piece, and where
/// the input sits between its bounds, \f$d(t) = (1 - w) \odot \underline{d}(t) + w \odot
/// \overline{d}(t)\f$ with \f$w \in [0, 1]^m\f$ (w = 0: lower bound, w = 1: upper bound).
/// d follows the bound functions in time, so it is admissible whatever they do.
struct Mode {
  Eigen::MatrixXd A;             ///< n x n, an element of the admissible set
  Eigen::VectorXd input_weight;  ///< w, m entries in [0, 1]
};

/// A piecewise-constant choice of \f$\theta\f$ and of the input's place between its bounds:
/// `modes[j]` holds on \f$[s_{j-1}, s_j)\f$, with \f$s_{-1} = 0\f$ and \f$s_j\f$ =
/// `switch_times[j]`; the last mode holds after the last switch.
struct SwitchingScenario {
  std::vector<double> switch_times;  ///< strictly increasing, > 0
  std::vector<Mode> modes;           ///< switch_times.size() + 1 modes
};

/// \f$y(a + h)\f$ for \f$\dot y = A y + B\,(d_0 + d_1 (t - a))\f$, \f$y(a) = y_a\f$, exactly up
/// to rounding: with \f$z = (y, 1, t - a)\f$,
/// \f[ \dot z = \begin{pmatrix} A & B d_0 & B d_1 \\ 0 & 0 & 0 \\ 0 & 1 & 0 \end{pmatrix} z,
///     \qquad z(a + h) = e^{\mathcal{M} h} z(a), \f]
/// the matrix exponential of the augmented matrix (Eigen's MatrixFunctions: scaling and squaring
/// with a Pade approximant, accurate to a few ulps of \f$\|\mathcal{M} h\|\f$), not a small-step
/// integrator.
/// @pre sizes agree, h >= 0.
Eigen::VectorXd exact_affine_input_step(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                        const Eigen::VectorXd& y_a, const Eigen::VectorXd& d0,
                                        const Eigen::VectorXd& d1, double h);

/// The exact solution \f$x(t)\f$ of \f$\dot x = A(\theta(t))(x - x_c) + B d(t)\f$ from
/// \f$x(0)\f$ = `x0`, with \f$A(\theta(t))\f$ and \f$d(t)\f$ given by `scenario` and the input
/// bounds of `system`, at every time of `times` (row r is \f$x(\text{times}[r])\f$).
///
/// The time axis is cut at the switching times, at the samples of the input bounds (between two
/// samples the bounds, hence d, are affine in t) and at the query times; each piece is one
/// exact_affine_input_step. The system's own dynamics are not used: `scenario` says which
/// element of the admissible set holds (the caller picks it from the system).
/// @pre `times` nondecreasing and >= 0; `scenario` well formed for the system's sizes
///   (LPVBOX_DEMAND).
TimeSeries exact_trajectory(const LpvSystem& system, const SwitchingScenario& scenario,
                            const Eigen::VectorXd& x0, const std::vector<double>& times);

}  // namespace lpvbox::validation
