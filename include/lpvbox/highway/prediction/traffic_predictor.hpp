#pragma once
/// @file
/// The per-vehicle interval predictor run many times at one decision time, for candidate ego
/// plans that all start from the same ego state (the robust planner of issue 6): what does not
/// depend on the ego's plan is computed once.

#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/highway/traffic/traffic_snapshot.hpp>

#include <cmath>
#include <memory>

namespace lpvbox::highway {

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
  /// @throws InputError as predict_traffic() for bad options or an inconsistent snapshot, and
  ///   when snapshot.ego has no state.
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

  [[nodiscard]] const TrafficSnapshot& snapshot() const;
  [[nodiscard]] const HighwayPredictionOptions& options() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
  /// predict() (every vehicle) or predict_independent() (`independent_only`).
  TrafficPrediction predict_vehicles(const EgoPlan& plan, double lateral_reach,
                                     bool independent_only) const;
};

}  // namespace lpvbox::highway
