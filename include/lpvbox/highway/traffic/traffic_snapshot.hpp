#pragma once
/// @file
/// What the ego vehicle knows at a decision time, and what the highway predictor returns: the
/// interface between the traffic simulation (highway/simulation) and the per-vehicle interval
/// predictor (highway/vehicle_predictor), following ../shared/spec/highway.md.

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lpvbox::highway {

/// A vehicle's state z = [x, y, v, psi] (SI units, radians; spec/highway.md "Vehicles").
struct VehicleState {
  double x = 0.0;        ///< longitudinal position of the centre [m]
  double y = 0.0;        ///< lateral position [m], lane i centred at y = 4 i, growing to the right
  double v = 0.0;        ///< speed [m/s]
  double heading = 0.0;  ///< psi [rad]
};

/// How the predictor chooses the lanes a vehicle may follow (spec/highway.md "Followed lanes").
enum class LaneModel {
  model,  ///< the lane the vehicle targets
  right,  ///< that lane or the one on its right (right-hand traffic)
  all,    ///< that lane or either neighbour
};

/// One other vehicle (or the ego) as the ego sees it at the decision time.
struct ObservedVehicle {
  int id = 0;
  VehicleState state;
  int target_lane = 0;     ///< the lane its lateral controller tracks now
  double desired_speed = 0.0;  ///< v0 [m/s], known to the ego (it enters Z_c and d)
  bool lane_changes = false;   ///< whether it may change lanes (MOBIL) during the horizon
  /// Half-widths of the observation error: the true state at t0 lies in state +- this
  /// (componentwise, all >= 0; default: exact observation).
  VehicleState observation_error{};
};

/// The ego's own motion over the horizon, known exactly because the ego decides it: the state
/// at t0 + k dt for k = 0..K. The other vehicles react to it (it can be their front vehicle).
struct EgoPlan {
  int id = 0;
  std::vector<VehicleState> states;
  std::vector<int> target_lanes;  ///< per step
};

/// Everything the per-vehicle predictor needs at one decision time.
struct TrafficSnapshot {
  double t0 = 0.0;
  int lanes = 3;
  double lane_width = 4.0;
  std::vector<ObservedVehicle> vehicles;  ///< the others (not the ego)
  EgoPlan ego;
  /// The lane changes of a decision instant at t0 are already in the vehicles' target_lane
  /// (the simulation takes its snapshot after them): no vehicle switches at t0. False: one may
  /// (the planner's snapshot, before the others react to the ego's action).
  bool lanes_decided = false;
};

/// An axis-aligned box of a vehicle's state in the road frame (Lemma 1 mapped back).
struct StateBox {
  std::array<double, 2> x{}, y{}, v{}, heading{};  ///< [lower, upper] each
};

/// One lane hypothesis of a vehicle (spec/highway.md, `modes` of trajectories.json): the lanes
/// it follows, `lanes[0]` from t0 and `lanes[j]` from the j-th lane-change decision instant of
/// the horizon on, and the boxes (k = 0..K) of the trajectories that follow them.
struct PredictedMode {
  std::vector<int> lanes;
  std::vector<StateBox> boxes;
};

/// Predicted boxes of every other vehicle: boxes[i][k] at t0 + k dt, k = 0..K, vehicle order
/// as in TrafficSnapshot::vehicles.
struct TrafficPrediction {
  double t0 = 0.0;
  double dt = 0.0;
  std::vector<int> ids;
  std::vector<std::vector<StateBox>> boxes;
  /// Per vehicle, its lane hypotheses when there are several (its followed lane uncertain;
  /// null otherwise): every trajectory lies at every step in the union of their boxes, and
  /// boxes[i][k] is their hull. Shared: the predictions of many ego plans reuse the modes of
  /// the vehicles that do not depend on the plan (TrafficPredictor). Read with modes_of().
  std::vector<std::shared_ptr<const std::vector<PredictedMode>>> modes;
};

/// The modes of vehicle `i` of `prediction`: empty when it has a single hypothesis (or when
/// `prediction.modes` does not reach i).
inline const std::vector<PredictedMode>& modes_of(const TrafficPrediction& prediction,
                                                  std::size_t i) {
  static const std::vector<PredictedMode> none;
  return i < prediction.modes.size() && prediction.modes[i] ? *prediction.modes[i] : none;
}

}  // namespace lpvbox::highway
