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

  /// Forgets what was kept from earlier steps (a new run starts). Integrators that keep state
  /// between steps must be reset before they run another predictor or another initial box.
  virtual void reset() {}

  /// Whether step_enclosed is available: the integrator also bounds the whole step.
  virtual bool encloses_steps() const { return false; }
  /// As step, and writes into `tube_lower`, `tube_upper` bounds that hold on all of [t, t + dt].
  /// Only when encloses_steps().
  virtual void step_enclosed(const IntervalPredictor& predictor, double t, double dt,
                             Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper,
                             Eigen::Ref<Eigen::VectorXd> tube_lower,
                             Eigen::Ref<Eigen::VectorXd> tube_upper);
};

}  // namespace lpvbox
