#pragma once
// Internal to predict_traffic and TrafficPredictor (vehicle_predictor.cpp, traffic_predictor.cpp):
// the traffic's set-up independent of the ego's plan, the ego as a candidate front vehicle, and
// the per-vehicle steps of the prediction (its track, its boxes, the overtaking fixed point).
// Not installed.

#include <lpvbox/highway/prediction/longitudinal_model.hpp>
#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/highway/prediction/vehicle_predictor.hpp>
#include <lpvbox/highway/traffic/traffic_snapshot.hpp>

#include "highway_cache.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace lpvbox::highway::detail {

/// What predict_traffic decides before it predicts, independent of the ego's plan: the horizon
/// in steps, the lane-change decision instants, the lanes each vehicle may target, and the
/// order of the vehicles front to back.
struct TrafficSetup {
  Eigen::Index steps = 0;
  std::vector<double> decisions;
  std::vector<std::vector<int>> lanes;
  std::vector<std::size_t> order;
  /// A lane's candidate fronts without the ego (what candidate_fronts() adds the ego to): the
  /// vehicles ahead that may be in `lane`, nearest first, up to the first that surely stays in
  /// it (`stopped`), as scan_vehicles[begin, end). Made once, as every plan of a decision asks
  /// again: with many vehicles that may change lanes a scan runs over most of the road.
  struct LaneScan {
    int lane = 0;
    std::size_t begin = 0, end = 0;
    bool stopped = false;
  };
  std::vector<LaneScan> scans;           ///< per rank, one per lane of lanes[order[rank]]
  std::vector<std::size_t> scan_starts;  ///< rank r's scans: [scan_starts[r], scan_starts[r + 1])
  std::vector<std::size_t> scan_vehicles;
};

/// From setup.lanes: setup.order (front to back by x, ties in index order) and the lane scans
/// (scans, scan_starts, scan_vehicles). The last part of traffic_setup().
void order_front_to_back(const TrafficSnapshot& snapshot, TrafficSetup& setup);

/// Validates the options and the snapshot (not the ego) and builds the set-up.
/// @throws InputError as predict_traffic.
TrafficSetup traffic_setup(const TrafficSnapshot& snapshot,
                           const HighwayPredictionOptions& options);

/// The ego as a candidate front vehicle: its initial x, its track and the lanes it may target.
struct EgoFront {
  double x0 = 0.0;
  LongitudinalTrack track;
  std::vector<int> lanes;  ///< over the horizon
  /// The lanes on step [t_k, t_k+1] (target and position), k < K.
  std::span<const int> step_lanes(std::size_t k) const {
    return {step_lane_values.data() + step_lane_starts[k],
            step_lane_starts[k + 1] - step_lane_starts[k]};
  }
  std::vector<int> step_lane_values;          ///< every step's lanes, one after the other
  std::vector<std::size_t> step_lane_starts;  ///< K + 1 offsets into step_lane_values
};

/// @throws InputError when the plan is shorter than the horizon (ego_track).
EgoFront ego_front(const TrafficSnapshot& snapshot, const EgoPlan& plan, Eigen::Index steps,
                   const HighwayPredictionOptions& options);

/// The candidate front vehicles of the vehicle of rank `rank` in setup.order, as indices into
/// snapshot.vehicles (snapshot.vehicles.size() stands for the ego), nearest first per lane.
std::vector<std::size_t> candidate_fronts(const TrafficSnapshot& snapshot,
                                          const TrafficSetup& setup, std::size_t rank,
                                          const EgoFront* ego);

/// One vehicle's longitudinal track from its candidate fronts' tracks (it feeds the vehicles
/// behind). `present`: empty, or one mask per front (longitudinal_system()); `lag_rate`: the cos
/// remainder's bound per step (predict_longitudinal_on(); empty: none).
LongitudinalTrack predict_track(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                                std::size_t vehicle_index,
                                std::vector<const LongitudinalTrack*> fronts,
                                const HighwayPredictionOptions& options, HighwayCache& cache,
                                std::vector<std::vector<char>> present = {},
                                const std::vector<double>& lag_rate = {});

/// One vehicle's boxes and its modes (TrafficPrediction: empty with a single hypothesis).
struct VehicleBoxes {
  std::vector<StateBox> boxes;
  std::shared_ptr<const std::vector<PredictedMode>> modes;  ///< null with a single hypothesis
};

/// One vehicle's boxes (k = 0..K) from its final longitudinal track and lateral prediction: the
/// track's x and v with the lateral y and heading, per mode and their hull. `mode_x` (null, or
/// one row set per mode): the modes' own x bounds (within the track's), in place of its x.
VehicleBoxes vehicle_boxes(const TrafficSetup& setup, const LongitudinalTrack& track,
                           const LateralTrack& lateral,
                           const std::vector<std::vector<Bounds>>* mode_x = nullptr);

/// The track's heading-rate fixed point for the nonlinear bicycle (issue 20; docs/highway.md,
/// "The remainders of the nonlinear bicycle"): the lateral prediction with the remainders of the
/// LPV form as inputs, widened until the remainders over its own a-priori tubes are within
/// them; a mode they cannot cover takes the nonlinear interval sweep, else the kinematic bound;
/// and the cos remainder's lag per step and mode over those tubes.
struct BicycleLateral {
  LateralTrack lateral;
  std::vector<double> lag_rate;
  std::vector<std::vector<double>> mode_lag_rate;  ///< per mode (lag_rate: their maximum)
};
BicycleLateral bicycle_lateral(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                               std::size_t vehicle_index, const LongitudinalTrack& track,
                               const HighwayPredictionOptions& options, HighwayCache& cache);

/// One vehicle's track from its candidate `fronts`: predict_track(), then, with an
/// `overtaking_ego` (null: the ego cannot overtake the vehicle, ego_may_overtake()), the
/// overtaking fixed point; `lag_rate` as predict_track(). `without_ego`: that vehicle's
/// predict_track() result from `fronts` for lag 0, already at hand (null: computed here).
LongitudinalTrack vehicle_track(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                                std::size_t vehicle_index,
                                const std::vector<const LongitudinalTrack*>& fronts,
                                const EgoFront* overtaking_ego,
                                const HighwayPredictionOptions& options, HighwayCache& cache,
                                const std::vector<double>& lag_rate = {},
                                const LongitudinalTrack* without_ego = nullptr);

/// The boxes of the LPV form from a vehicle's final track: its lateral prediction with the
/// track's speeds (vehicle_boxes()).
VehicleBoxes lpv_boxes(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                       std::size_t vehicle_index, const LongitudinalTrack& track,
                       const HighwayPredictionOptions& options, HighwayCache& cache);

/// One vehicle's final track and boxes: `track` is vehicle_track()'s for lag 0 (in) and the
/// final track (out). Without `bicycle_remainders`, lpv_boxes(). With it, the fixed point on the
/// lag of the cos remainder: the lag is applied after the fact when the track has no position
/// feedback and the lagged track leaves `overtaking_ego` behind on every step, else the track is
/// computed again with it (vehicle_track() from the same fronts) and its lateral prediction
/// again, until the lateral tubes' lag is within the lag used; after a few rounds, the a-priori
/// lag (|psi| <= max(|psi(0)|, pi/2)) and no fixed point.
VehicleBoxes bicycle_vehicle(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                             std::size_t vehicle_index,
                             const std::vector<const LongitudinalTrack*>& fronts,
                             const EgoFront* overtaking_ego, LongitudinalTrack& track,
                             const HighwayPredictionOptions& options, HighwayCache& cache);

/// Whether the ego, behind the vehicle at t0 (so not among candidate_fronts()), may become its
/// front vehicle by overtaking it: it may target one of the vehicle's lanes within the horizon.
bool ego_may_overtake(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                      std::size_t vehicle_index, const EgoFront& ego);

/// Adds to `present` (one entry per step) the steps k where the ego may be ahead of the
/// vehicle of `track` in one of its `lanes`: ego x_tube[k] upper >= track.x_tube[k] lower and
/// ego.step_lanes(k) meets `lanes`. Returns whether any was added.
bool grow_ego_presence(const EgoFront& ego, const std::vector<int>& lanes,
                       const LongitudinalTrack& track, std::vector<char>& present);

/// The fixed point for an ego that may overtake the vehicle (ego_may_overtake()): `track` holds
/// the vehicle's track from `fronts` without the ego; it is replaced by the track predicted with
/// the ego as a candidate front on the steps where it may be ahead, until those steps stop
/// growing (docs/highway.md, "What is guaranteed"); unchanged when the ego cannot get ahead of
/// the first track's lower bound. The caller then computes the vehicle's boxes from the final
/// track (vehicle_boxes()).
void overtaking_fixed_point(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                            std::size_t vehicle_index,
                            const std::vector<const LongitudinalTrack*>& fronts,
                            const EgoFront& ego, const HighwayPredictionOptions& options,
                            HighwayCache& cache, LongitudinalTrack& track,
                            const std::vector<double>& lag_rate = {});
}  // namespace lpvbox::highway::detail
