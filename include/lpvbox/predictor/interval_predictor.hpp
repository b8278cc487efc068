#pragma once
/// @file
/// An interval predictor as a differential equation on \f$(\underline{x}, \overline{x})\f$.

#include <Eigen/Core>

#include <string_view>

namespace lpvbox {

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
};

}  // namespace lpvbox
