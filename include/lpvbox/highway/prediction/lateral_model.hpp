#pragma once
/// @file
/// The lateral LPV model of a vehicle tracking a lane, with its speed as an uncertain parameter
/// bounded by the longitudinal prediction (spec/highway.md; docs/highway.md "Lateral").

#include <lpvbox/highway/prediction/longitudinal_model.hpp>
#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/highway/prediction/prediction_workspace.hpp>
#include <lpvbox/interval/box.hpp>
#include <lpvbox/model/lpv_system.hpp>

#include <vector>

namespace lpvbox::highway {

/// The lateral system in the frame of lane L, \f$e = [y - y_L,\ \psi - \psi_L]\f$:
/// \f[ \dot e = \begin{bmatrix} 0 & v \\ -\theta_4\theta_5/v & -\theta_5 \end{bmatrix} e
///     + \begin{bmatrix} \omega_y \\ 0 \end{bmatrix}, \f]
/// affine in the three parameters \f$v \in [\underline v, \overline v]\f$,
/// \f$q = \theta_4\theta_5/v \in [\underline{\theta_4\theta_5}/\overline v,
/// \overline{\theta_4\theta_5}/\underline v]\f$ and \f$\theta_5\f$ (a superset of the exact set,
/// since q and v are taken independent). Requires \f$\underline v > 0\f$.
LpvSystem lateral_system(const Bounds& speed, const Box& e0, const HighwayPredictionOptions& options);

/// The same trajectories in \f$e = [y - y_L,\ w]\f$, \f$w = v\,(\psi - \psi_L)\f$, which the
/// predictor uses when the acceleration is bounded (`max_acceleration` finite):
/// \f$\dot w = \dot v\,\psi + v\dot\psi\f$ gives
/// \f[ \dot e = \begin{bmatrix} 0 & 1 \\ -\theta_4\theta_5 & -(\theta_5 - \rho) \end{bmatrix} e
///     + \begin{bmatrix} \omega_y \\ 0 \end{bmatrix}, \qquad \rho = \dot v / v, \f]
/// affine in \f$\theta_4\theta_5\f$ and \f$c = \theta_5 - \rho\f$ with
/// \f$|\rho| \le a_{max} / \underline v\f$ (\f$\rho = 0\f$ when the speed box is one value: v is
/// then constant). The speed enters only through \f$\rho\f$, small against \f$\theta_5\f$, where
/// the spec's form has v and \f$\theta_4\theta_5/v\f$ as parameters and diverges for a wide speed
/// box. predict_lateral() runs it with the second state divided by a power of two s near the
/// horizon's speed (\f$u = w / s\f$, the same trajectories), so that its centre weighs the states
/// as the spec's form does. Requires \f$\underline v > 0\f$.
LpvSystem lateral_rate_system(const Bounds& speed, const Box& e0, const HighwayPredictionOptions& options);

/// One lane hypothesis of a vehicle: the lanes it follows, `lanes[0]` from t0 and `lanes[j]`
/// from the j-th lane-change decision instant of the horizon on (one entry per instant, the
/// same lane when it keeps it), and the lateral bounds of the trajectories that follow them.
struct LateralMode {
  std::vector<int> lanes;
  std::vector<Bounds> y, heading;  ///< K + 1 rows (road frame)
};

/// Predicted lateral bounds (road frame) at the grid times.
struct LateralTrack {
  std::vector<Bounds> y, heading;  ///< K + 1 rows: the hull of the modes
  /// One per lane hypothesis (at least one): every trajectory of the model lies, at every
  /// step, in the mode whose `lanes` it follows, so in the union of the modes.
  std::vector<LateralMode> modes;
};

/// Predicts y and heading: per lane hypothesis (a followed lane of `vehicle.target_lane`, then,
/// when the vehicle may change lanes, the same lane or a neighbour at every decision instant) a
/// box in the frame of its current lane, run piecewise over sub-horizons (speed bounds refreshed
/// from `own`, the vehicle's longitudinal track), re-anchored into the new lane's frame where the
/// hypothesis switches; the hypotheses share their common prefix. `y` and `heading` are the hull
/// over the modes. `workspace` (made for these options) shares the set-up
/// of the models across calls; the result is the same without it.
LateralTrack predict_lateral(const ObservedVehicle& vehicle, const LongitudinalTrack& own,
                             int lanes, double lane_width, const std::vector<double>& decisions,
                             const HighwayPredictionOptions& options,
                             PredictionWorkspace* workspace = nullptr);

}  // namespace lpvbox::highway
