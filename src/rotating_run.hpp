#pragma once
// Internal to the library: the novel method's run in rotating coordinates (issue 18) one grid
// step at a time, so that predict() can run it alone (integrate_rotating) or beside static
// bases and narrow it by their intersection (issue 23). Not installed.

#include <lpvbox/integrator/integrator.hpp>
#include <lpvbox/predictor/rotating_predictor.hpp>

#include "numerics/step_memo.hpp"
#include "prediction_detail.hpp"
#include "predictor/rotating/block_norm_bound.hpp"

namespace lpvbox::detail {

/// The box of \f$w = R(t)^T z\f$ (RotatingPredictor) and the block norms (BlockNormBound),
/// advanced together and intersected after every (sub)step; step() returns the boxes of
/// \f$z = R(t) w\f$.
class RotatingRun {
 public:
  /// `dynamics`, `B` and `z0` are in z; `error` (guaranteed only) is the coordinate error of z.
  /// `box_integrator` is reset and must outlive the run, as must `memos` (a cache's; null: none),
  /// which keep what the run computes from the times alone for the next run of the same model.
  RotatingRun(const MetzlerTransform& transform, const UncertainDynamics& dynamics,
              const Eigen::MatrixXd& B, const InputBounds& input, Aggregation aggregation,
              const CoordinateError* error, Integrator& box_integrator, const Box& z0, double dt,
              Eigen::Index steps, RunMemos* memos = nullptr);
  RotatingRun(const RotatingRun&) = delete;  // the predictor is bound to frame_
  RotatingRun& operator=(const RotatingRun&) = delete;

  /// From t_k to t_{k+1}: the box of z at t_{k+1} and (with a guaranteed integrator; null
  /// otherwise) the box of z over the step.
  void step(Eigen::Index k, Eigen::VectorXd& z_lower, Eigen::VectorXd& z_upper,
            Eigen::VectorXd* tube_lower, Eigen::VectorXd* tube_upper);
  /// Intersects the state at t_k with a box that holds z(t_k) for every admissible trajectory:
  /// the norms are cut to the box's, and the box of w to its image by R(t_k)^T.
  void narrow(Eigen::Index k, const Eigen::VectorXd& z_lower, const Eigen::VectorXd& z_upper);

 private:
  /// mid_, radius_ = R(t_k) (RotatingFrame::enclose at the grid time's rounding), from the
  /// memo when it has it.
  void enclose_grid_time(Eigen::Index k);

  RotatingFrame frame_;
  RotatingPredictor predictor_;
  BlockNormBound norms_;
  Integrator& integrator_;
  double dt_ = 0.0, h_ = 0.0;
  int substeps_ = 1;
  bool tubes_ = false;
  Eigen::VectorXd lo_, hi_, tube_lo_, tube_hi_, sub_lo_, sub_hi_;
  Eigen::VectorXd rho_hi_, rho_tube_hi_, rho_sub_hi_, scratch_;
  Eigen::MatrixXd mid_, radius_;   // R over the last enclosed times
  Eigen::Index enclosed_at_ = -1;  // mid_, radius_ hold R(t_k) at this k (-1: an interval)
  StepMemo* points_ = nullptr;     // R(t_k) kept across runs (null: none)
};

}  // namespace lpvbox::detail
