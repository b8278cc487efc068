#pragma once
/// @file
/// The longitudinal LPV model of a vehicle and its front vehicle, with the front vehicle's
/// predicted interval as a bounded input (spec/highway.md "LPV form for prediction";
/// docs/highway.md "Longitudinal").

#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/highway/prediction/prediction_workspace.hpp>
#include <lpvbox/highway/traffic/traffic_snapshot.hpp>
#include <lpvbox/model/lpv_system.hpp>

#include <Eigen/Core>

#include <vector>

namespace lpvbox::highway {

/// A vehicle's predicted (or known) longitudinal motion: bounds at the grid times
/// \f$t_k = k\,dt\f$ (k = 0..K, relative to t0) and on every step \f$[t_k, t_{k+1}]\f$.
struct LongitudinalTrack {
  std::vector<Bounds> x, v;            ///< K + 1 rows
  std::vector<Bounds> x_tube, v_tube;  ///< K rows: valid for every t in [t_k, t_{k+1}]
  /// Method that actually ran (subdivision falls back to novel where theta varies in time).
  Method method = Method::novel;
  /// The vehicle's own position may enter its speed (a distance term may act): a change of
  /// its x bounds then changes its v bounds.
  bool position_feedback = false;
};

/// The ego's track from its plan (exact at the samples). Between samples, x is monotone
/// (forward driving, |psi| < pi/2) so it lies in the hull of the two samples, and
/// \f$|\dot v| \le a_{max}\f$ keeps v within \f$a_{max}\,dt/2\f$ of the hull of the samples.
/// @throws InputError when the plan has fewer than K + 1 states.
LongitudinalTrack ego_track(const EgoPlan& plan, Eigen::Index steps, double dt, double max_acceleration);

/// Which interaction terms of the true controller may be active over the horizon, and how.
struct InteractionTerms {
  bool speed = false;     ///< \f$\theta_2\min(v_f - v, 0)\f$ may be nonzero
  bool distance = false;  ///< \f$\theta_3\min(x_f - x - d_0 - vT, 0)\f$ may be nonzero
};

/// The longitudinal LPV system of vehicle i in moving-frame coordinates
/// \f$X = [x_i - p(t),\ v_i - v_0]\f$, \f$p(t) = p_0 + \hat v t\f$:
/// \f[ \dot X = \begin{bmatrix} 0 & 1 \\ -\eta_3 & -(\theta_1 + \eta_2 + \eta_3 T)\end{bmatrix} X
///     + \begin{bmatrix} \omega_x + v_0 - \hat v \\ e(t) \end{bmatrix}, \f]
/// \f$\eta_2 \in [0, \overline\theta_2]\f$, \f$\eta_3 \in [0, \overline\theta_3]\f$ (time-varying:
/// \f$\theta\min(s, 0) = \eta s\f$ with \f$\eta = \theta\,\mathbb{1}[s < 0]\f$), and the bounded
/// input \f$e = \eta_2 (v_f - v_0) + \eta_3 (x_f - p(t) - d_0 - v_0 T)\f$ built from the front
/// vehicles' tubes (docs/highway.md gives the derivation and the soundness argument).
struct LongitudinalSystem {
  LpvSystem system;
  double p0 = 0.0;     ///< p(0)
  double p_rate = 0.0; ///< \f$\hat v\f$
  double v0 = 0.0;     ///< the vehicle's desired speed (centre of the speed state)
  InteractionTerms terms;
  /// The acceleration clip may act (\f$\gamma(t) < 1\f$): \f$\theta_1\f$'s lower bound is 0.
  bool saturation = false;
};

/// Builds the system of `vehicle` with the candidate front vehicles `fronts` (any of them may be
/// its front vehicle at any time; empty: no front vehicle). `present` (empty, or one mask per
/// front; an empty mask: every step): present[f][k] != 0 where fronts[f] may be the front
/// vehicle on step k, so that its terms are dropped on the other steps (the ego overtaking the
/// vehicle, docs/highway.md).
/// With a finite `options.max_acceleration` the model contains the saturated controller:
/// the lower bound of \f$\theta_1 + \eta_2\f$ is 0 where the saturation may act.
LongitudinalSystem longitudinal_system(const ObservedVehicle& vehicle,
                                       const std::vector<const LongitudinalTrack*>& fronts,
                                       Eigen::Index steps, const HighwayPredictionOptions& options,
                                       const std::vector<std::vector<char>>& present = {});

/// Predicts the vehicle's longitudinal track (road frame) with the library's predictor chosen
/// by options.method, intersected with the a-priori bounds of the truth: \f$v \le v_{max}\f$,
/// \f$x \le x(0) + (v_{max} + \omega_x)t\f$ and, with a finite `max_acceleration` a,
/// \f$v \in [\underline v(0) - a t, \overline v(0) + a t]\f$,
/// \f$x \in [\underline x(0) + (\underline v(0) - \omega_x) t - a t^2/2,
/// \overline x(0) + (\overline v(0) + \omega_x) t + a t^2/2]\f$. `present` as in
/// longitudinal_system(). `workspace` (made for these options) shares the set-up of the models
/// across calls; the result is the same without it.
LongitudinalTrack predict_longitudinal(const ObservedVehicle& vehicle,
                                       const std::vector<const LongitudinalTrack*>& fronts,
                                       Eigen::Index steps, const HighwayPredictionOptions& options,
                                       PredictionWorkspace* workspace = nullptr,
                                       const std::vector<std::vector<char>>& present = {});

}  // namespace lpvbox::highway
