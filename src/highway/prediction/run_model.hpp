#pragma once
// Internal to the highway predictor: runs one LPV model through lpvbox::predict() with the
// method of the options, and a few outward-rounded interval helpers. Not installed.

#include <lpvbox/highway/prediction/longitudinal_model.hpp>
#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/highway/traffic/traffic_snapshot.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/model/lpv_system.hpp>
#include <lpvbox/prediction.hpp>

#include <Eigen/Core>

#include <algorithm>

namespace lpvbox::highway::detail {

/// Grid rows (steps + 1) and step tubes (steps rows) of one run, in the model's coordinates.
struct ModelRun {
  TimeSeries lower, upper;
  TimeSeries tube_lower, tube_upper;
  Method method = Method::novel;  ///< the method that ran
};

/// Runs `system` over `steps` steps of `dt`. `time_invariant_parameters` says whether the
/// model's parameters are constant in time along every true trajectory: subdivision is only
/// sound then, otherwise the novel predictor runs instead. Without a tube (Euler integrator) the
/// tube rows are the hull of the two grid rows (not guaranteed, as Euler itself).
/// With `cache`, predict() shares its changes of coordinates and integrators (the same result).
ModelRun run_model(const LpvSystem& system, const HighwayPredictionOptions& options,
                   bool time_invariant_parameters, double dt, Eigen::Index steps,
                   PredictionCache* cache = nullptr);

/// [a + b] rounded outward. (Inline: the models call these thousands of times per prediction.)
inline Bounds add(const Bounds& a, const Bounds& b) {
  return {rounding::down(a[0] + b[0]), rounding::up(a[1] + b[1])};
}
/// [a] + c rounded outward.
inline Bounds add(const Bounds& a, double c) { return {rounding::down(a[0] + c), rounding::up(a[1] + c)}; }
/// The interval product [a][b] rounded outward.
inline Bounds multiply(const Bounds& a, const Bounds& b) {
  const double p[4] = {a[0] * b[0], a[0] * b[1], a[1] * b[0], a[1] * b[1]};
  return {rounding::down(*std::min_element(p, p + 4)), rounding::up(*std::max_element(p, p + 4))};
}
/// The interval product [a, a][b] rounded outward: multiply({a, a}, b) with the same bits (its
/// four products are a b_lo and a b_hi, each twice: the first smallest and the first largest of
/// the four are std::min and std::max of the two).
inline Bounds multiply(double a, const Bounds& b) {
  const double lo = a * b[0], hi = a * b[1];
  return {rounding::down(std::min(lo, hi)), rounding::up(std::max(lo, hi))};
}
/// The hull of two intervals.
inline Bounds hull(const Bounds& a, const Bounds& b) {
  return {a[0] < b[0] ? a[0] : b[0], a[1] > b[1] ? a[1] : b[1]};
}
/// \f$[k\,dt]\f$: the real time of grid point k, enclosed.
inline Bounds grid_time(Eigen::Index k, double dt) {
  const double t = static_cast<double>(k) * dt;
  if (k == 0) return {0.0, 0.0};
  return {rounding::down(t), rounding::up(t)};
}

}  // namespace lpvbox::highway::detail

#include "../../prediction_detail.hpp"

#include <lpvbox/integrator/guaranteed_integrator.hpp>
#include <lpvbox/integrator/integrator.hpp>
#include <lpvbox/interval/box.hpp>
#include <lpvbox/model/uncertain_dynamics.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

namespace lpvbox::highway::detail {

/// lpvbox::detail::transform_error (src/prediction.cpp, docs/soundness.md section 5), which
/// depends on S and S^-1 only, remembered per thread for the last few transforms (the lanes,
/// decisions and pieces of a vehicle use the same one), keyed by the exact bits of S and S^-1:
/// the same values as computing them afresh. `hint` ends the message when it throws.
const lpvbox::detail::TransformError& remembered_rows(const MetzlerTransform& transform,
                                                      const char* hint);

/// lpvbox::detail::coordinate_error's state_rows and input_pad for 2 states and B = I, its
/// operations written out for 2 x 2 (Eigen's small dynamic products are coefficient-based, with
/// a scalar factor applied to the sum): the same values, without heap temporaries. (`A_abs`
/// bounds |A| over the admissible set, `d_max` the input.)
struct PieceError {
  Eigen::Vector2d state_rows, input_pad;
};
PieceError coordinate_error_2(const MetzlerTransform& transform,
                              const lpvbox::detail::TransformError& own,
                              const Eigen::Matrix2d& A_abs, double d_max);

/// A 2-state polytopic admissible set as UncertainDynamics::polytope holds it: the centre and
/// the vertices \f$V_i\f$ minus the centre.
struct FixedSizePolytope {
  Eigen::Matrix2d centre;
  std::vector<Eigen::Matrix2d> vertices;
};

/// One piece of the fixed-basis lateral run: eq. (IP_main) in the runner's coordinates z for
/// one admissible set (its vertices re-expressed around the runner's centre A0), B = I and a
/// constant input box, widened for the rounding of the coordinates and of the vertices
/// (docs/soundness.md section 5). A function of (transform, A0, set, input, aggregation,
/// integrator kind) only. The lateral run goes through one set per sub-horizon, all of one
/// size: each is built in the storage of the one before (PolytopicPredictor::assign_vertices),
/// with no allocation.
class FixedBasisPiece {
 public:
  /// The piece for `set` (`input` constant, of dimension 2), valid until the next build.
  const PolytopicPredictor& build(const std::shared_ptr<const MetzlerTransform>& transform,
                                  const Eigen::Matrix2d& A0, const FixedSizePolytope& set,
                                  const InputBounds& input, Aggregation aggregation,
                                  bool guaranteed);
  /// The last build's piece.
  const PolytopicPredictor& piece() const { return *piece_; }

 private:
  std::unique_ptr<PolytopicPredictor> piece_;
  std::vector<Eigen::Matrix2d> vertices_, z_vertices_;  // V_i - A0, and in z
  Eigen::MatrixXd centre_;                              // A0 in z
  // The input term of the last build: B, the input and aggregation.
  Eigen::MatrixXd B_;
  Eigen::Vector2d d_lower_ = Eigen::Vector2d::Zero(), d_upper_ = Eigen::Vector2d::Zero();
  Aggregation aggregation_ = Aggregation::sum;
  // The transform of the last build (kept alive, so compared by identity) and its |Q - S| bound.
  std::shared_ptr<const MetzlerTransform> transform_;
  double transform_delta_ = 0.0;
};

/// Eq. (IP_main) run piecewise in one fixed basis \f$z = S^{-1}x\f$ over successive sub-horizons
/// whose admissible sets differ (the lateral model's speed bounds are refreshed): the z-box is
/// carried from one piece to the next, so the box is not wrapped (mapped to x and back by
/// Lemma 1) at every refresh. Every piece keeps the centre \f$A_0\f$ given at construction
/// (the polytope form does not need \f$A_0\f$ inside the set), so M, N and the change of
/// coordinates are the same on every piece. Rounding is accounted for as in lpvbox::predict()
/// (docs/soundness.md section 5): the model error of the coordinates, the mapping of the
/// initial box and of every output row.
/// The lateral models are 2-state: the runner's vectors and matrices are fixed-size.
class FixedBasisRunner {
 public:
  /// `transform` is choose_metzler_transform(A0) of the runner's 2x2 centre A0 (the pieces'
  /// FixedBasisPiece::build takes A0 itself); `integrator` (of `kind`, dimension 2) is borrowed
  /// and reset at every piece.
  FixedBasisRunner(std::shared_ptr<const MetzlerTransform> transform, const Box& x0,
                   Integrator& integrator, IntegratorKind kind);
  /// Advances `steps` steps of `dt` with `piece` (FixedBasisPiece::build with this runner's
  /// transform and A0). Writes the x-boxes at the ends of the steps into rows 0..steps-1 of
  /// lower / upper.
  void advance(const PolytopicPredictor& piece, double dt, Eigen::Index steps, TimeSeries& lower,
               TimeSeries& upper);

 private:
  std::shared_ptr<const MetzlerTransform> transform_;
  Integrator* integrator_;
  GuaranteedIntegrator* guaranteed_integrator_;  // integrator_ when it is one (its 2-state steps)
  bool guaranteed_;
  Eigen::Matrix2d S_plus_, S_minus_;
  Eigen::Vector2d back_rows_ = Eigen::Vector2d::Zero();  // coordinate error of x = S z per ||z|| (guaranteed only)
  Eigen::Vector2d z_lower_, z_upper_;
  Eigen::Vector2d tube_lower_, tube_upper_;  // scratch of advance()
  double t_ = 0.0;
};

/// The lateral pieces of a cache's life. With `keep`, every piece is kept, keyed by the exact
/// bits of the runner's centre (2x2), of the speed interval and the form (the rest of a piece's
/// inputs are the options, fixed for the cache's life), so that later lookups with the same
/// interval share it: a TrafficPredictor's cache sees the same pieces again for every plan.
/// Bounded: starts afresh past a few thousand pieces. Without `keep` (one predict_traffic call,
/// whose intervals are mostly seen once), each piece is built in its form's scratch storage,
/// with no allocation.
class LateralPieceCache {
 public:
  explicit LateralPieceCache(bool keep) : keep_(keep) {}
  /// The piece for (A0, speed, form), from `build(FixedBasisPiece&)`; valid until the next get().
  template <typename Build>
  const PolytopicPredictor& get(const Eigen::Matrix2d& A0, const Bounds& speed, bool rate_form,
                                Build&& build) {
    if (!keep_) return build(scratch_[rate_form ? 1 : 0]);
    const Key key = make_key(A0, speed, rate_form);
    if (const auto found = kept_.find(key); found != kept_.end()) return found->second->piece();
    if (kept_.size() == max_entries) kept_.clear();
    auto piece = std::make_unique<FixedBasisPiece>();
    build(*piece);
    return kept_.emplace(key, std::move(piece)).first->second->piece();
  }

 private:
  using Key = std::array<std::uint64_t, 7>;
  struct KeyHash {
    std::size_t operator()(const Key& key) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ULL;
      for (const std::uint64_t word : key) h = (h ^ word) * 0x100000001b3ULL;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };
  static Key make_key(const Eigen::Matrix2d& A0, const Bounds& speed, bool rate_form);
  static constexpr std::size_t max_entries = 4096;
  bool keep_;
  std::unordered_map<Key, std::unique_ptr<FixedBasisPiece>, KeyHash> kept_;
  std::array<FixedBasisPiece, 2> scratch_;  // the spec's form, the rate form
};

/// One parameter of a 2-state affine model: p in [lower, upper] multiplies `matrix`.
struct AffineTerm2 {
  const char* name;
  double lower, upper;
  Eigen::Matrix2d matrix;
};

/// lpvbox::predict() with the novel method for a 2-state affine model with B = I (the
/// longitudinal model), without building the LpvSystem: \f$\dot x = (A + \sum_j p_j M_j) x +
/// d(t)\f$, \f$p_j \in [\underline{p}_j, \overline{p}_j]\f$, from x0. Its rows are those of
/// run_model() for that system (the same operations: UncertainDynamics::affine's vertices,
/// the cached change of coordinates of A0, eq. (IP_main) with the model error of the
/// coordinates, Lemma 1 back), in storage kept from run to run.
class AffineModelRunner {
 public:
  /// The run over `steps` steps of `dt` with the options' aggregation and integrator, valid
  /// until the next run; nullptr when the model has a non-finite entry (run_model() on the
  /// LpvSystem then throws the InputError that names it).
  /// @throws NumericalError as predict() (ill-conditioned coordinates, bounds overflowing).
  const ModelRun* run(const Eigen::Matrix2d& A, const std::vector<AffineTerm2>& terms,
                      const InputBounds& input, const Box& x0,
                      const HighwayPredictionOptions& options, double dt, Eigen::Index steps,
                      PredictionCache& cache);

 private:
  std::vector<Eigen::Matrix2d> vertices_, z_vertices_;
  Eigen::MatrixXd centre_, B_;  // of the predictor (z coordinates when they change)
  std::unique_ptr<PolytopicPredictor> predictor_;
  Eigen::VectorXd lower_, upper_, tube_lower_, tube_upper_;  // one step's
  TimeSeries z_lower_, z_upper_, z_tube_lower_, z_tube_upper_;
  ModelRun run_;
};

/// The buffers of one lateral run (predict_lateral in one form), kept from run to run.
struct LateralScratch {
  std::vector<double> breaks, level, decays;
  TimeSeries lo, hi;      // one piece's rows
  FixedSizePolytope set;  // a piece's admissible set
  Box rate_box;           // e with w = v psi
  Eigen::MatrixXd A0;     // the runners' centre, for the transform lookup
  // Per lane, for one form at a time (their storage kept between vehicles):
  std::vector<std::optional<Box>> boxes;                 // e of the trajectories tracking it
  std::vector<std::optional<FixedBasisRunner>> runners;  // its novel run
};

/// Everything predict_traffic's models can share within one options set: changes of coordinates,
/// integrators with their Phi(h), lateral pieces (kept with `keep_pieces`: for callers that
/// predict the same traffic again, LateralPieceCache). Pure memoisation (the same results as
/// without). Not thread-safe: one per call or per object that serialises its calls.
class HighwayCache {
 public:
  explicit HighwayCache(bool keep_pieces = false) : lateral(keep_pieces) {}
  PredictionCache prediction;
  LateralPieceCache lateral;
  AffineModelRunner longitudinal;  // the longitudinal models' storage
  LateralScratch lateral_scratch;
  /// The lateral models' input box, \f$[-\omega_y, \omega_y] \times \{0\}\f$, built once.
  const InputBounds& lateral_input(double omega_y) {
    if (!lateral_input_ || std::memcmp(&lateral_omega_y_, &omega_y, sizeof omega_y) != 0) {
      lateral_input_ =
          InputBounds::constant(Eigen::Vector2d(-omega_y, 0.0), Eigen::Vector2d(omega_y, 0.0));
      lateral_omega_y_ = omega_y;
    }
    return *lateral_input_;
  }

 private:
  std::optional<InputBounds> lateral_input_;
  double lateral_omega_y_ = 0.0;
};

/// \name Internal to predict_traffic and TrafficPredictor (src/highway/vehicle_predictor.cpp)
/// @{

/// What predict_traffic decides before it predicts, independent of the ego's plan: the horizon
/// in steps, the lane-change decision instants, the lanes each vehicle may target, and the
/// order of the vehicles front to back.
struct TrafficSetup {
  Eigen::Index steps = 0;
  std::vector<double> decisions;
  std::vector<std::vector<int>> lanes;
  std::vector<std::size_t> order;
};

/// Validates the options and the snapshot (not the ego) and builds the set-up.
/// @throws InputError as predict_traffic.
TrafficSetup traffic_setup(const TrafficSnapshot& snapshot, const HighwayPredictionOptions& options);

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
std::vector<std::size_t> candidate_fronts(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                                          std::size_t rank, const EgoFront* ego);

/// One vehicle's longitudinal track from its candidate fronts' tracks (it feeds the vehicles
/// behind). `present`: empty, or one mask per front (longitudinal_system()).
LongitudinalTrack predict_track(const TrafficSnapshot& snapshot, const TrafficSetup& setup, std::size_t vehicle_index,
                                std::vector<const LongitudinalTrack*> fronts, const HighwayPredictionOptions& options,
                                HighwayCache& cache, std::vector<std::vector<char>> present = {});

/// One vehicle's boxes (k = 0..K) from its final longitudinal track: its lateral prediction
/// (bounded by the track's speeds) with the track's x and v.
std::vector<StateBox> vehicle_boxes(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                                    std::size_t vehicle_index, const LongitudinalTrack& track,
                                    const HighwayPredictionOptions& options, HighwayCache& cache);

/// Whether the ego, behind the vehicle at t0 (so not among candidate_fronts()), may become its
/// front vehicle by overtaking it: it may target one of the vehicle's lanes within the horizon.
bool ego_may_overtake(const TrafficSnapshot& snapshot, const TrafficSetup& setup, std::size_t vehicle_index,
                      const EgoFront& ego);

/// Adds to `present` (one entry per step) the steps k where the ego may be ahead of the
/// vehicle of `track` in one of its `lanes`: ego x_tube[k] upper >= track.x_tube[k] lower and
/// ego.step_lanes(k) meets `lanes`. Returns whether any was added.
bool grow_ego_presence(const EgoFront& ego, const std::vector<int>& lanes, const LongitudinalTrack& track,
                       std::vector<char>& present);

/// The fixed point for an ego that may overtake the vehicle (ego_may_overtake()): `track` holds
/// the vehicle's track from `fronts` without the ego; it is replaced by the track predicted with
/// the ego as a candidate front on the steps where it may be ahead, until those steps stop
/// growing (docs/highway.md, "What is guaranteed"); unchanged when the ego cannot get ahead of
/// the first track's lower bound. The caller then computes the vehicle's boxes from the final
/// track (vehicle_boxes()).
void overtaking_fixed_point(const TrafficSnapshot& snapshot, const TrafficSetup& setup, std::size_t vehicle_index,
                            const std::vector<const LongitudinalTrack*>& fronts, const EgoFront& ego,
                            const HighwayPredictionOptions& options, HighwayCache& cache, LongitudinalTrack& track);
/// @}

}  // namespace lpvbox::highway::detail
