#pragma once
/// @file
/// An interval predictor as a differential equation on \f$(\underline{x}, \overline{x})\f$.

#include <Eigen/Core>

#include <string_view>

namespace lpvbox {

namespace detail {
struct PairStepAccess;  // src/integrator/pair_step.hpp: the 2-state steps (internal)
}  // namespace detail

/// The right-hand side \f$(\dot{\underline{x}}, \dot{\overline{x}}) =
/// F(t, \underline{x}, \overline{x})\f$ of an interval predictor. An integrator (integrator.hpp)
/// advances it in time; predictors never know which integrator runs them.
///
/// Implementations must not allocate in `derivative` and are not thread-safe (they keep scratch
/// vectors): use one instance per thread.
class IntervalPredictor {
 public:
  virtual ~IntervalPredictor() = default;

  virtual Eigen::Index dimension() const = 0;
  /// The equation of the paper it implements, for outputs ("IP_main", "IP_direct").
  virtual std::string_view equation() const = 0;

  /// Writes \f$F(t, \underline{x}, \overline{x})\f$ into `lower_rate`, `upper_rate`
  /// (all vectors of size dimension(); outputs must not alias inputs).
  virtual void derivative(double t, const Eigen::Ref<const Eigen::VectorXd>& lower,
                          const Eigen::Ref<const Eigen::VectorXd>& upper,
                          Eigen::Ref<Eigen::VectorXd> lower_rate,
                          Eigen::Ref<Eigen::VectorXd> upper_rate) const = 0;

  /// \name Cooperative form, for GuaranteedIntegrator (docs/soundness.md)
  /// In \f$y = (\underline{x}, -\overline{x})\f$ the predictor reads
  /// \f$\dot{y} = J y + \varphi(t, y)\f$ with \f$J = \begin{pmatrix} M & N \\ N & M
  /// \end{pmatrix}\f$, \f$M\f$ Metzler, \f$N \ge 0\f$, and \f$\varphi(t, \cdot)\f$
  /// nondecreasing: the lower rate's remainder \f$\varphi_{\underline{x}}\f$ is nondecreasing
  /// in \f$\underline{x}\f$ and nonincreasing in \f$\overline{x}\f$, the upper rate's
  /// remainder \f$-\varphi_{-\overline{x}}\f$ the other way round.
  /// @{
  /// \f$M\f$ (n x n, Metzler).
  virtual const Eigen::MatrixXd& linear_metzler() const = 0;
  /// \f$N\f$ (n x n, nonnegative; zero when \f$A_0\f$ is Metzler).
  virtual const Eigen::MatrixXd& linear_cross() const = 0;
  /// Guaranteed bounds of the remainder over a step: for every \f$t \in [t_0, t_1]\f$ and every
  /// \f$\underline{x}' \ge\f$ `lower`, \f$\overline{x}' \le\f$ `upper`, the lower rate is at
  /// least \f$(M\underline{x}' - N\overline{x}')\f$ + `remainder_lower` and the upper rate at
  /// most \f$(M\overline{x}' - N\underline{x}')\f$ + `remainder_upper`. Floating-point rounding
  /// is accounted for (the bounds are pushed outward by an error bound). No allocation.
  virtual void remainder_bounds(double t0, double t1, const Eigen::Ref<const Eigen::VectorXd>& lower,
                                const Eigen::Ref<const Eigen::VectorXd>& upper,
                                Eigen::Ref<Eigen::VectorXd> remainder_lower,
                                Eigen::Ref<Eigen::VectorXd> remainder_upper) const = 0;
  /// @}

 protected:
  /// remainder_bounds() of a 2-state predictor on arrays of 2 values (GuaranteedIntegrator's
  /// known-size step; the highway models), with the same values. The default wraps the arrays
  /// for remainder_bounds(); a predictor overrides it to skip the dynamic-size views. Internal:
  /// called through detail::PairStepAccess (src/integrator/pair_step.hpp).
  virtual void remainder_bounds_2(double t0, double t1, const double* lower, const double* upper,
                                  double* remainder_lower, double* remainder_upper) const {
    const Eigen::Map<const Eigen::VectorXd> l(lower, 2), u(upper, 2);
    Eigen::Map<Eigen::VectorXd> rl(remainder_lower, 2), ru(remainder_upper, 2);
    remainder_bounds(t0, t1, l, u, rl, ru);
  }

 private:
  friend struct detail::PairStepAccess;
};

}  // namespace lpvbox
