#pragma once
// Internal to the highway predictor (issue 20): the remainders between the nonlinear bicycle with
// its drivers' controllers and the LPV forms the predictor runs, bounded over a-priori tubes of
// the predicted boxes, and the fixed points that make the boxes contain the nonlinear truth
// (docs/highway.md, "The remainders of the nonlinear bicycle"; docs/soundness.md §8). Not
// installed.

#include <lpvbox/highway/prediction/lateral_model.hpp>
#include <lpvbox/highway/prediction/longitudinal_model.hpp>
#include <lpvbox/highway/prediction/prediction_options.hpp>

#include <optional>
#include <vector>

namespace lpvbox::highway::detail {

/// Bounds, constant over a horizon, of how the nonlinear bicycle departs from the LPV forms
/// (zero: the LPV form). Most are sector bounds, factors on the forms' parameters, which scale
/// with the state as the remainders do:
/// - y' = v sin psi = (v sinc psi) psi with sinc psi >= 1 - `sinc_deficit` (the spec's form: v's
///   lower bound); the rate form, whose state is w = v psi, takes |w (1 - sinc psi)| <= `y_rate`
///   on y' instead, and so does the Lyapunov bound in both forms;
/// - asin(clip(u)) = g u with g in [1 - `gain_deficit`, 1 + `gain_excess`]: theta4 theta5 times g;
/// - the steering bound: the heading rate is gamma times the command, gamma in
///   [1 - `cut_deficit`, 1]: theta5 and theta4 theta5 times gamma.
struct LateralRemainder {
  double y_rate = 0.0;  ///< [m/s]
  double sinc_deficit = 0.0;
  double gain_excess = 0.0;
  double gain_deficit = 0.0;
  double cut_deficit = 0.0;
  /// Whether every bound of `need` is within this one's.
  [[nodiscard]] bool covers(const LateralRemainder& need) const {
    return need.y_rate <= y_rate && need.sinc_deficit <= sinc_deficit &&
           need.gain_excess <= gain_excess && need.gain_deficit <= gain_deficit &&
           need.cut_deficit <= cut_deficit;
  }
  /// The larger of each bound.
  [[nodiscard]] LateralRemainder max(const LateralRemainder& o) const {
    const auto m = [](double a, double b) { return a > b ? a : b; };
    return {m(y_rate, o.y_rate), m(sinc_deficit, o.sinc_deficit), m(gain_excess, o.gain_excess),
            m(gain_deficit, o.gain_deficit), m(cut_deficit, o.cut_deficit)};
  }
  [[nodiscard]] bool zero() const {
    return y_rate == 0.0 && sinc_deficit == 0.0 && gain_excess == 0.0 && gain_deficit == 0.0 &&
           cut_deficit == 0.0;
  }
};

/// `options` with the box of theta widened by the factors of `remainder` (theta5 by gamma,
/// theta4 theta5 by gamma g), upper bounds also by 1 + 1e-14 for the rounding of the truth's
/// tan(atan(.)); `options` itself when the remainder is zero.
HighwayPredictionOptions widened(const HighwayPredictionOptions& options,
                                 const LateralRemainder& remainder);

/// What the boxes of one vehicle imply about its remainders, per mode (a mode's trajectories
/// have its headings).
struct RemainderBounds {
  std::vector<LateralRemainder> mode_need;  ///< the largest over the mode's steps
  /// Per step k: \f$v(1 - \cos\psi) \le\f$ mode_lag_rate[m][k] on \f$\dot x\f$.
  std::vector<std::vector<double>> mode_lag_rate;
};

/// The remainders over the a-priori tubes of `lateral`'s rows: per mode and step k, a tube of
/// (y, psi) over [t_k, t_{k+1}] of the nonlinear lateral dynamics (the truth's, with the noise
/// |omega_y|, theta in Pi, the lanes the mode follows on that step) from the box at t_k, found by
/// the Picard test X_k + [0, dt] F(T) within T; the speed on the step within v(t_k) +- a_max dt
/// (the longitudinal tube when a_max is infinite). Infinite where no tube is found or the speed
/// may reach 0 (the caller then falls back to the kinematic bound).
/// The sweep also refines each mode's heading rows (and their hull) in place by the comparison
/// bound: psi' = gamma theta5 (asin(clip(u)) - psi), gamma >= 0, keeps psi over a step within
/// the hull of psi(t_k) and the step's asin(clip(u)) (sound, often much tighter in lane changes).
/// `run` is the remainder the lateral run was made with: a step whose needs over its tested box
/// are within it keeps those (upper bounds of its own), without an enclosure over the tube itself.
RemainderBounds bicycle_remainders(LateralTrack& lateral, const LongitudinalTrack& own,
                                   const ObservedVehicle& vehicle, double lane_width,
                                   const std::vector<double>& decisions,
                                   const HighwayPredictionOptions& options,
                                   const LateralRemainder& run);

/// The smallest value of the ladder {0} U {2^(j/4)} that is >= x (+infinity above 2^64): the
/// fixed points try few distinct input boxes, so that the lateral pieces are shared.
double ladder_up(double x);

/// `track` with the lag of the cos remainder applied after the fact, for a vehicle whose own
/// position does not enter its speed (no distance term may act, track.position_feedback false):
/// its speed is then the LPV truth's, and x_truth >= x_LPV - L(t), L(t_k) = sum_{j<k} lag_rate[j]
/// dt.
void apply_lag(LongitudinalTrack& track, const std::vector<double>& lag_rate, double dt);

/// The kinematic bound of a vehicle's lateral motion, whatever the model: |y'| <= v + omega_y
/// with v the track's top speed on each step, |psi| <= max(|psi(0)|, pi/2) (the controller turns
/// back beyond pi/2), so the cos lag is at most that top speed (2 v beyond pi/2).
struct KinematicRows {
  std::vector<Bounds> y, heading;  ///< K + 1 rows
  std::vector<double> lag_rate;    ///< K steps
};
KinematicRows kinematic_rows(const LongitudinalTrack& own, const ObservedVehicle& vehicle,
                             const HighwayPredictionOptions& options);

/// A mode's rows without the LPV form: the Picard tubes of the nonlinear lateral dynamics step
/// after step from the initial box (the naive interval method on the truth's own dynamics, with
/// the comparison bound on the heading): z(t_k+1) in z(t_k) + dt F(tube). Sound for the
/// trajectories that follow `lanes`; wider than the LPV form where both hold, far narrower than
/// the kinematic bound. nullopt when a step finds no tube.
std::optional<KinematicRows> nonlinear_sweep(const std::vector<int>& lanes,
                                             const LongitudinalTrack& own,
                                             const ObservedVehicle& vehicle, double lane_width,
                                             const std::vector<double>& decisions,
                                             const HighwayPredictionOptions& options);

}  // namespace lpvbox::highway::detail
