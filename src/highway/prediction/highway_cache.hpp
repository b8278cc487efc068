#pragma once
// Internal to the highway predictor: what its models share within one options set (the body of
// the public PredictionWorkspace). Not installed.

#include <lpvbox/highway/prediction/prediction_workspace.hpp>
#include <lpvbox/interval/box.hpp>
#include <lpvbox/model/input_bounds.hpp>
#include <lpvbox/prediction.hpp>

#include "../../two_state/affine_model_runner.hpp"
#include "../../two_state/fixed_basis_runner.hpp"
#include "lateral_piece_cache.hpp"

#include <Eigen/Core>

#include <cstring>
#include <optional>
#include <vector>

namespace lpvbox::highway::detail {

/// The buffers of one lateral run (predict_lateral in one form), kept from run to run.
struct LateralScratch {
  std::vector<double> breaks, level, decays;
  TimeSeries lo, hi;                      // one piece's rows
  lpvbox::detail::FixedSizePolytope set;  // a piece's admissible set
  Box rate_box;                           // e with w = v psi
  Eigen::MatrixXd A0;                     // the runners' centre, for the transform lookup
  // Per lane, for one form at a time (their storage kept between vehicles):
  std::vector<std::optional<Box>> boxes;  // e of the trajectories tracking it
  std::vector<std::optional<lpvbox::detail::FixedBasisRunner>> runners;  // its novel run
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

}  // namespace lpvbox::highway::detail

namespace lpvbox::highway {

/// The body of a PredictionWorkspace.
struct PredictionWorkspace::Impl {
  explicit Impl(bool keep_lateral_pieces) : cache(keep_lateral_pieces) {}
  detail::HighwayCache cache;
};

/// The cache inside a PredictionWorkspace (the models' entry points, predictions_on_cache.hpp).
struct PredictionWorkspaceAccess {
  static detail::HighwayCache& cache(PredictionWorkspace& workspace) {
    return workspace.impl_->cache;
  }
};

}  // namespace lpvbox::highway
