#pragma once
/// @file
/// Options of the per-vehicle interval predictor of the highway application
/// (../shared/spec/highway.md, "LPV form for prediction"; docs/highway.md).

#include <lpvbox/highway/traffic/traffic_snapshot.hpp>
#include <lpvbox/prediction.hpp>

#include <array>

namespace lpvbox::highway {

/// A closed interval [lower, upper].
using Bounds = std::array<double, 2>;

/// The admissible box \f$\Pi\f$ of the drivers' parameters (spec defaults: \f$\theta_{1..3}\f$ in
/// [0.5, 1.5] times the nominal [0.3, 0.3, 2.0], \f$\theta_5 \in [4.93, 5.07]\f$,
/// \f$\theta_4\theta_5 \in [6.83, 9.83]\f$).
struct ThetaBox {
  Bounds theta1{0.15, 0.45};         ///< speed tracking gain
  Bounds theta2{0.15, 0.45};         ///< gain of \f$\min(v_f - v, 0)\f$
  Bounds theta3{1.0, 3.0};           ///< gain of \f$\min(x_f - x - d_0 - vT, 0)\f$
  Bounds theta5{4.93, 5.07};         ///< heading gain
  Bounds theta4_theta5{6.83, 9.83};  ///< product of the position and heading gains
};

/// How predict_traffic runs.
struct HighwayPredictionOptions {
  Method method = Method::novel;  ///< novel (IP_main), naive (IP_direct) or subdivision
  IntegratorKind integrator = IntegratorKind::guaranteed;
  Aggregation aggregation = Aggregation::max_lemma1;
  double horizon = 2.0;       ///< [s]
  double dt = 1.0 / 15.0;     ///< [s]
  LaneModel lane_model = LaneModel::model;
  ThetaBox theta;
  double omega_x = 1.0;       ///< \f$|\omega_x| \le\f$ this, on the longitudinal position rate [m/s]
  double omega_y = 0.5;       ///< \f$|\omega_y| \le\f$ this, on the lateral position rate [m/s]
  /// Each driver's \f$\theta\f$ is constant in time (required by Method::subdivision).
  bool theta_constant = false;
  /// Boxes for the nonlinear bicycle, not only its LPV form (issue 20, docs/highway.md "The
  /// remainders of the nonlinear bicycle"): the linearisation remainders bounded over a-priori
  /// tubes, as inputs and wider parameter boxes, by fixed points per vehicle. Off by default
  /// for now: the x lag it finds in lane changes widens the boxes enough to move the robust
  /// planner's decisions.
  bool bicycle_remainders = false;
  /// With `bicycle_remainders` off, a time [s] (0: none, at most the horizon): the boxes of
  /// \f$[t_0, t_0 + \mathrm{bicycle\_period}]\f$ are those of a prediction over that time with
  /// the remainders, so they contain the nonlinear bicycle; the later ones are the LPV form's
  /// (docs/highway.md, "The first decision period with the remainders"). The robust planner
  /// uses it for the steps it executes before it decides again.
  double bicycle_period = 0.0;
  int split = 2;              ///< subdivision: cells per parameter dimension
  double jam_distance = 10.0; ///< \f$d_0\f$ [m]
  double time_gap = 2.5;      ///< \f$T\f$ [s]
  /// Lane changes (MOBIL) are decided at the simulation times that are integer multiples of
  /// this period [s]; a vehicle with `lane_changes` may switch to a neighbouring lane there.
  double decision_period = 1.0;
  /// The lateral model's speed bounds are refreshed every this many steps.
  int lateral_refresh_steps = 5;
  /// Bound on the ego's |acceleration| between two plan samples [m/s^2] (spec: 6).
  double ego_max_acceleration = 6.0;
  /// Saturation of the other vehicles' controller [m/s^2] (spec "Vehicles": the true
  /// controller clips \f$|a| \le a_{max} = 6\f$): the truth is
  /// \f$\dot v = \mathrm{clip}(u, -a_{max}, a_{max})\f$ with u the linear controller.
  /// The predictor then lowers the bound of \f$\theta_1\f$ to 0 where the saturation may act
  /// (\f$\mathrm{clip}(u) = \gamma u\f$, \f$\gamma \in (0, 1]\f$) and intersects the boxes
  /// with \f$|\dot v| \le a_{max}\f$ (docs/highway.md). Must be > 0; +infinity: no saturation
  /// (the unsaturated LPV truth).
  double max_acceleration = 6.0;
  /// Below this predicted speed [m/s] the lateral LPV model (which divides by v) is replaced by
  /// the kinematic bound \f$|\dot y| \le \overline{v} + \omega_y\f$, heading in \f$[-\pi, \pi]\f$.
  double lateral_min_speed = 1.0;
};

/// Checks the options. @throws InputError naming the field.
void validate(const HighwayPredictionOptions& options);

}  // namespace lpvbox::highway
