#pragma once
/// @file
/// The per-vehicle interval predictor of the highway application: every other vehicle's state
/// box over the horizon, from the paper's LPV formulation (Section "Prediction for a self-driving
/// vehicle"; spec/highway.md; docs/highway.md).

#include <lpvbox/highway/prediction/lane_frames.hpp>
#include <lpvbox/highway/prediction/lateral_model.hpp>
#include <lpvbox/highway/prediction/longitudinal_model.hpp>
#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/highway/traffic/traffic_snapshot.hpp>

namespace lpvbox::highway {

/// Predicts a box \f$[\underline z_i(t_k), \overline z_i(t_k)]\f$ of \f$z_i = [x, y, v, \psi]\f$
/// for every vehicle of `snapshot.vehicles` and every \f$t_k = t_0 + k\,dt\f$, k = 0..K,
/// \f$K = \lceil H/dt \rceil\f$.
///
/// Vehicles are processed front to back: a vehicle's candidate front vehicles (the nearest
/// vehicles ahead that may be in a lane it may follow, the ego included, exact from its plan)
/// are predicted first, and their tubes enter its longitudinal model as a bounded input. The
/// longitudinal model runs eq. (IP_main) after the change of coordinates of lemmas 2-3 (novel),
/// eq. (IP_direct) (naive), or the subdivision of \f$\Pi\f$; the lateral model likewise, per
/// followed lane, with the speed bounded by the longitudinal prediction; boxes are mapped back
/// to the road frame by Lemma 1 (eq. Interval1).
///
/// An ego behind a vehicle at t0 that may pass it is its candidate front on the steps where
/// its plan may be ahead of the vehicle's lower bound, found by a fixed point per vehicle.
///
/// The bounds hold for every trajectory of the LPV model of docs/highway.md, saturated
/// (\f$|\dot v| \le\f$ `max_acceleration`), with admissible \f$\theta(t) \in \Pi\f$
/// (time-varying unless `theta_constant`), \f$|\omega_x| \le\f$ `omega_x`,
/// \f$|\omega_y| \le\f$ `omega_y`, provided the order of the other vehicles along the road does
/// not change within the horizon and none of them gets ahead of the ego (the ego may overtake).
/// @throws InputError for bad options or an inconsistent snapshot.
TrafficPrediction predict_traffic(const TrafficSnapshot& snapshot,
                                  const HighwayPredictionOptions& options = {});

}  // namespace lpvbox::highway
