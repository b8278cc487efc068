#pragma once
/// @file
/// The per-vehicle interval predictor run many times at one decision time, for candidate ego
/// plans that all start from the same ego state (the robust planner of issue 6): what does not
/// depend on the ego's plan is computed once.

#include <lpvbox/highway/prediction/longitudinal_model.hpp>
#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/highway/traffic/traffic_snapshot.hpp>

#include <cmath>
#include <cstddef>
#include <memory>
#include <vector>

namespace lpvbox::highway {

class DeferredPrediction;

/// predict_traffic() for one snapshot and many ego plans.
///
/// A vehicle's prediction depends on the ego's plan only when the ego is one of its candidate
/// front vehicles, directly or through a vehicle ahead of it: ahead of the ego at t0, that is
/// when the plan may overtake it (its x tube reaches the vehicle's lower bound, in one of its
/// lanes). Every vehicle is predicted once without the ego, at construction; per plan, only
/// the vehicles that depend on it are predicted again.
///
/// Contract: predict(plan) returns exactly (bit for bit) what
/// predict_traffic(snapshot with ego = plan, options) returns.
class TrafficPredictor {
 public:
  /// `snapshot.ego` gives the ego's id and its state at t0 (states.front()); its other plan
  /// states are ignored.
  /// @throws InputError as predict_traffic() for bad options or an inconsistent snapshot,
  ///   when snapshot.ego has no state, and for a `bicycle_period` (not with the remainders
  ///   off: a caller makes the two predictors itself, as RobustPlanner does).
  TrafficPredictor(TrafficSnapshot snapshot, HighwayPredictionOptions options);
  ~TrafficPredictor();
  TrafficPredictor(TrafficPredictor&&) noexcept;
  TrafficPredictor& operator=(TrafficPredictor&&) noexcept;

  /// The prediction of every other vehicle when the ego follows `plan` (states for k = 0..K,
  /// K the options' horizon in steps; states.front() the snapshot's ego state).
  ///
  /// With a finite `lateral_reach` [m], a vehicle whose x box is, at every step k = 0..K, more
  /// than lateral_reach away from the plan's x (ahead or behind) is not predicted laterally:
  /// its y is [-inf, inf], its heading [-pi, pi], it has no modes (sound, and enough for a
  /// caller that only asks whether the ego may come within that distance of it: the robust
  /// planner). Its x and v, and every other vehicle's boxes, are those of predict_traffic().
  /// @throws InputError when the plan is too short or does not start at the snapshot's state.
  [[nodiscard]] TrafficPrediction predict(const EgoPlan& plan,
                                          double lateral_reach = INFINITY) const;

  /// The part of predict(plan, lateral_reach) that does not depend on the plan: the boxes and
  /// modes of the vehicles whose prediction is the one without the ego (neither the ego nor a
  /// vehicle depending on the plan is a candidate front, and the plan cannot overtake them),
  /// bit for bit those of predict(); the other vehicles have no box (empty rows). Cheaper: no
  /// vehicle is predicted again.
  [[nodiscard]] TrafficPrediction predict_independent(const EgoPlan& plan,
                                                      double lateral_reach = INFINITY) const;

  /// predict(plan, lateral_reach) with the lateral prediction of the vehicles predicted again
  /// for the plan left to DeferredPrediction::complete() (with `bicycle_remainders` none is
  /// deferred: their lateral prediction lags their tracks, which their followers see). The
  /// same cost as predict() once every vehicle is completed; the robust planner completes a
  /// vehicle only when its x box may reach the plan at a step before the first overlap.
  /// @throws InputError as predict().
  [[nodiscard]] DeferredPrediction predict_deferred(const EgoPlan& plan,
                                                    double lateral_reach = INFINITY) const;

  [[nodiscard]] const TrafficSnapshot& snapshot() const;
  [[nodiscard]] const HighwayPredictionOptions& options() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
  friend class DeferredPrediction;
  enum class Scope { every_vehicle, independent_only, deferred_lateral };
  /// predict(), predict_independent() or predict_deferred() by `scope`; `deferred` receives the
  /// pending vehicles of deferred_lateral.
  TrafficPrediction predict_vehicles(const EgoPlan& plan, double lateral_reach, Scope scope,
                                     DeferredPrediction* deferred = nullptr) const;
  /// The lateral rows of vehicle `vehicle` for its final `track` (the LPV form).
  static void complete_lateral(State& state, std::size_t vehicle, const LongitudinalTrack& track,
                               TrafficPrediction& prediction);
};

/// TrafficPredictor::predict_deferred()'s result: predict()'s prediction in which the lateral
/// rows of the vehicles predicted again for the plan are made on demand.
///
/// Until complete(i), a pending vehicle's boxes are its x and v with
/// \f$y \in [-\infty, \infty]\f$, \f$\psi \in [-\pi, \pi]\f$ and no modes: sound, and each
/// contains the box predict() gives it, so a caller looking for the first box near the ego's
/// plan needs to complete only the vehicles whose x comes near it. A vehicle out of
/// `lateral_reach` of the plan at every step (to which predict() gives such boxes for good) is
/// pending too, with no rows at all until completed: it cannot come within that distance.
/// complete(i) makes vehicle i's boxes and modes exactly predict()'s. Refers to its predictor's
/// state, which must outlive it (the predictor may be moved); not for concurrent use (each
/// plan's result belongs to one caller).
class DeferredPrediction {
 public:
  /// The boxes so far (pending vehicles as above).
  [[nodiscard]] const TrafficPrediction& prediction() const { return prediction_; }
  /// Whether vehicle `vehicle`'s (an index of prediction().ids) lateral rows are still to make.
  [[nodiscard]] bool pending(std::size_t vehicle) const {
    return vehicle < pending_.size() && pending_[vehicle] != 0;
  }
  /// Makes the lateral rows of `vehicle` when pending (the same as predict()'s).
  void complete(std::size_t vehicle);
  /// Completes every pending vehicle: the result is then predict(plan, lateral_reach).
  [[nodiscard]] TrafficPrediction complete_all() &&;

 private:
  friend class TrafficPredictor;
  static constexpr char lateral = 1, far = 2;  ///< what a pending vehicle lacks
  TrafficPredictor::State* state_ = nullptr;
  TrafficPrediction prediction_;
  std::vector<char> pending_;              ///< 0, lateral or far
  std::vector<LongitudinalTrack> tracks_;  ///< a pending vehicle's final track (others empty)
  /// A far vehicle's track when it is the predictor's own (not copied into tracks_).
  std::vector<const LongitudinalTrack*> far_base_;
};

}  // namespace lpvbox::highway
