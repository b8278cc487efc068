#pragma once
/// @file
/// Explicit Euler, the discretisation of the paper's scripts and of highway-env.

#include <lpvbox/integrator/integrator.hpp>

namespace lpvbox {

/// \f$X_{k+1} = X_k + dt\, F(t_k, X_k)\f$ (spec/cli.md). Not sound for the continuous-time
/// system: it ignores the discretisation error.
class EulerIntegrator final : public Integrator {
 public:
  explicit EulerIntegrator(Eigen::Index dimension);
  std::string_view name() const override { return "euler"; }
  void step(const IntervalPredictor& predictor, double t, double dt,
            Eigen::Ref<Eigen::VectorXd> lower, Eigen::Ref<Eigen::VectorXd> upper) override;

 private:
  Eigen::VectorXd lower_rate_, upper_rate_;
};

}  // namespace lpvbox
