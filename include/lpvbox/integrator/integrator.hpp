#pragma once
/// @file
/// Time integration of an interval predictor, independent of which predictor it runs.

#include <lpvbox/predictor/interval_predictor.hpp>

#include <Eigen/Core>

#include <string_view>

namespace lpvbox {

/// Advances \f$(\underline{x}, \overline{x})\f$ of an IntervalPredictor by one step.
class Integrator {
 public:
  virtual ~Integrator() = default;
  /// The name used in outputs ("euler", ...).
  virtual std::string_view name() const = 0;
  /// From (lower, upper) at t to the values at t + dt, in place. Must not allocate once the
  /// integrator has been built for the predictor's dimension.
  virtual void step(const IntervalPredictor& predictor, double t, double dt,
                    Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper) = 0;
};

}  // namespace lpvbox
