#pragma once
// Internal to the highway predictor: what its models share within one options set (the body of
// the public PredictionWorkspace). Not installed.

#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/highway/prediction/prediction_workspace.hpp>
#include <lpvbox/interval/box.hpp>
#include <lpvbox/model/input_bounds.hpp>
#include <lpvbox/prediction.hpp>

#include "../../two_state/affine_model_runner.hpp"
#include "../../two_state/fixed_basis_runner.hpp"
#include "lateral_piece_cache.hpp"

#include <Eigen/Core>

#include <array>
#include <cstring>
#include <optional>
#include <type_traits>
#include <vector>

namespace lpvbox::highway::detail {

/// The buffers of one lateral run (predict_lateral in one form), kept from run to run.
struct LateralScratch {
  std::vector<double> breaks, decays;
  TimeSeries lo, hi;                      // one piece's rows
  lpvbox::detail::FixedSizePolytope set;  // a piece's admissible set
  Box rate_box;                           // e with w = v psi
  Eigen::MatrixXd A0;                     // the runners' centre, for the transform lookup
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
  lpvbox::detail::AffineModelRunner longitudinal;  // the longitudinal models' storage
  LateralScratch lateral_scratch;
  /// The lateral models' input box, \f$[-r, r] \times \{0\}\f$ (r: omega_y, plus the sin
  /// remainder of the bicycle in the rate form), rebuilt only for a new r. Two are kept: with the
  /// bicycle's remainders the two forms of each vehicle take two values of r, in turn. The
  /// reference stays valid until the next call.
  const InputBounds& lateral_input(double half_width) {
    for (LateralInput& kept : lateral_inputs_) {
      if (kept.box && std::memcmp(&kept.half_width, &half_width, sizeof half_width) == 0)
        return *kept.box;
    }
    LateralInput& slot = lateral_inputs_[next_lateral_input_];
    next_lateral_input_ = 1 - next_lateral_input_;  // the older one goes
    slot.box =
        InputBounds::constant(Eigen::Vector2d(-half_width, 0.0), Eigen::Vector2d(half_width, 0.0));
    slot.half_width = half_width;
    return *slot.box;
  }

 private:
  struct LateralInput {
    std::optional<InputBounds> box;
    double half_width = 0.0;
  };
  std::array<LateralInput, 2> lateral_inputs_;
  std::size_t next_lateral_input_ = 0;
};

}  // namespace lpvbox::highway::detail

namespace lpvbox::highway {

/// The body of a PredictionWorkspace: the cache and the options it was filled with.
struct PredictionWorkspace::Impl {
  explicit Impl(bool keep_lateral_pieces) : keep(keep_lateral_pieces) { cache.emplace(keep); }
  bool keep;
  std::optional<detail::HighwayCache> cache;
  std::optional<HighwayPredictionOptions> options;  // of the predictions that filled the cache
};

/// The cache inside a PredictionWorkspace (the models' entry points, predictions_on_cache.hpp),
/// for a prediction with `options`. The kept lateral pieces are keyed by what varies between
/// calls of one options set (the speed interval, the centre), not by the options, so a call with
/// other options starts from an empty cache: a piece built for other bounds of theta or of the
/// input would not be sound for these.
struct PredictionWorkspaceAccess {
  static detail::HighwayCache& cache(PredictionWorkspace& workspace,
                                     const HighwayPredictionOptions& options) {
    PredictionWorkspace::Impl& impl = *workspace.impl_;
    if (!impl.options || !same_bits(*impl.options, options)) {
      if (impl.options) impl.cache.emplace(impl.keep);
      impl.options = options;
    }
    return *impl.cache;
  }

 private:
  /// Every field by its exact bits.
  static bool same_bits(const HighwayPredictionOptions& a, const HighwayPredictionOptions& b) {
    static_assert(sizeof(HighwayPredictionOptions) == 216,
                  "HighwayPredictionOptions changed: compare its new fields here");
    const auto same = [](const auto& x, const auto& y) {
      static_assert(std::is_trivially_copyable_v<std::decay_t<decltype(x)>>);
      return std::memcmp(&x, &y, sizeof x) == 0;
    };
    const auto same_theta = [&](const ThetaBox& x, const ThetaBox& y) {
      return same(x.theta1, y.theta1) && same(x.theta2, y.theta2) && same(x.theta3, y.theta3) &&
             same(x.theta5, y.theta5) && same(x.theta4_theta5, y.theta4_theta5);
    };
    return same(a.method, b.method) && same(a.integrator, b.integrator) &&
           same(a.aggregation, b.aggregation) && same(a.horizon, b.horizon) && same(a.dt, b.dt) &&
           same(a.lane_model, b.lane_model) && same_theta(a.theta, b.theta) &&
           same(a.omega_x, b.omega_x) && same(a.omega_y, b.omega_y) &&
           same(a.theta_constant, b.theta_constant) &&
           same(a.bicycle_remainders, b.bicycle_remainders) &&
           same(a.bicycle_period, b.bicycle_period) && same(a.split, b.split) &&
           same(a.jam_distance, b.jam_distance) && same(a.time_gap, b.time_gap) &&
           same(a.decision_period, b.decision_period) &&
           same(a.lateral_refresh_steps, b.lateral_refresh_steps) &&
           same(a.ego_max_acceleration, b.ego_max_acceleration) &&
           same(a.max_acceleration, b.max_acceleration) &&
           same(a.lateral_min_speed, b.lateral_min_speed);
  }
};

}  // namespace lpvbox::highway
