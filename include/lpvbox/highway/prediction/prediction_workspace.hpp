#pragma once
/// @file
/// Storage that the highway's model predictions share from call to call (the model/data split:
/// the options describe the model, the workspace holds what a prediction computes and may keep).

#include <memory>

namespace lpvbox::highway {

/// What predict_longitudinal() and predict_lateral() can share across calls made with one set
/// of HighwayPredictionOptions: the changes of coordinates, the integrators with their
/// enclosures of \f$\Phi(h)\f$, the lateral model's pieces and the runs' buffers. Pure
/// memoisation: a prediction gives the same bits with a workspace, with another one, or without
/// one; a workspace only saves the work (and the allocations) of setting the models up again.
///
/// Made for one options set: a call with options other than those of the calls before it (any
/// field, by its exact bits) empties the workspace first, so that nothing built for other
/// options is reused; alternating between options sets works but saves nothing.
/// Not thread-safe: one workspace per thread, or calls serialised by the caller. Movable (a
/// moved-from workspace may only be assigned to or destroyed), not copyable.
///
/// \code
/// lpvbox::highway::PredictionWorkspace workspace;
/// for (const auto& vehicle : vehicles) {
///   const auto track = lpvbox::highway::predict_longitudinal(vehicle, fronts, steps, options,
///                                                            &workspace);
///   // ...
/// }
/// \endcode
class PredictionWorkspace {
 public:
  /// An empty workspace. With `keep_lateral_pieces`, every lateral piece built is kept for
  /// later calls that see the same speed interval again (callers that predict the same traffic
  /// repeatedly, as TrafficPredictor does for every plan; bounded at a few thousand pieces);
  /// without, each piece is built in place in scratch storage (fewer allocations for calls whose
  /// intervals are mostly new).
  explicit PredictionWorkspace(bool keep_lateral_pieces = false);
  ~PredictionWorkspace();
  PredictionWorkspace(PredictionWorkspace&&) noexcept;
  PredictionWorkspace& operator=(PredictionWorkspace&&) noexcept;
  PredictionWorkspace(const PredictionWorkspace&) = delete;
  PredictionWorkspace& operator=(const PredictionWorkspace&) = delete;

 private:
  struct Impl;  // src/highway/prediction/highway_cache.hpp
  std::unique_ptr<Impl> impl_;
  friend struct PredictionWorkspaceAccess;
};

}  // namespace lpvbox::highway
