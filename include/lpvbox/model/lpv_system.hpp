#pragma once
/// @file
/// An uncertain LPV system and what to predict (spec/model-format.md).

#include <lpvbox/interval/box.hpp>
#include <lpvbox/model/input_bounds.hpp>
#include <lpvbox/model/uncertain_dynamics.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace lpvbox {

/// \f[ \dot x(t) = A(\theta(t))\,(x(t) - x_c) + B\,d(t),\quad \theta(t) \in \Pi,\quad
///     d(t) \in [\underline{d}(t), \overline{d}(t)],\quad x(0) \in [\underline{x}_0,
///     \overline{x}_0], \f]
/// eq. (LPV_syst) of the paper, with the centre \f$x_c\f$ of its vehicle example (\f$Z_c\f$).
class LpvSystem {
 public:
  /// Builds and checks a system. `B` may be empty (then the n x n identity);
  /// `center` may be empty (then 0).
  /// @throws InputError naming the mismatched quantity with expected-versus-got sizes.
  LpvSystem(UncertainDynamics dynamics, Eigen::MatrixXd B, InputBounds input, Box x0,
            Eigen::VectorXd center = {});

  Eigen::Index state_dimension() const { return dynamics_.dimension(); }
  Eigen::Index input_dimension() const { return B_.cols(); }
  const UncertainDynamics& dynamics() const { return dynamics_; }
  const Eigen::MatrixXd& B() const { return B_; }
  const InputBounds& input() const { return input_; }
  const Box& x0() const { return x0_; }
  const Eigen::VectorXd& center() const { return center_; }

  /// Display metadata (defaults: "lpv-system", x1..xn, d1..dm).
  std::string name = "lpv-system";
  std::vector<std::string> state_names;
  std::vector<std::string> input_names;
  /// Defaults of the prediction (seconds); options may override them.
  double horizon = 10.0;
  double dt = 0.01;

 private:
  UncertainDynamics dynamics_;
  Eigen::MatrixXd B_;
  InputBounds input_;
  Box x0_;
  Eigen::VectorXd center_;
};

}  // namespace lpvbox
