#pragma once
// Internal to the highway predictor: the lateral model's fixed-basis pieces, kept or built in
// scratch storage. Not installed.

#include <lpvbox/highway/prediction/prediction_options.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>

#include "../../two_state/fixed_basis_runner.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <utility>

namespace lpvbox::highway::detail {

/// The lateral pieces of a cache's life. With `keep`, every piece is kept, keyed by the exact
/// bits of the runner's centre (2x2), of the speed interval, the form and the input box's two
/// half-widths, the bounds of theta5 and theta4 theta5 and the sinc factor (the remainders of
/// issue 20 vary them per vehicle; the rest of a piece's inputs are
/// the options, fixed for the cache's life), so that later lookups with the same
/// interval share it: a TrafficPredictor's cache sees the same pieces again for every plan.
/// Bounded: starts afresh past a few thousand pieces. Without `keep` (one predict_traffic call,
/// whose intervals are mostly seen once), each piece is built in its form's scratch storage,
/// with no allocation.
class LateralPieceCache {
 public:
  using Piece = lpvbox::detail::FixedBasisPiece;
  explicit LateralPieceCache(bool keep) : keep_(keep) {}
  /// What varies a piece's model within one options set besides (A0, speed, form): the input's
  /// half-width, the bounds of theta5 and theta4 theta5 and the sinc factor (issue 20).
  using ModelBounds = std::array<double, 6>;
  /// The piece for (A0, speed, form, model), from `build(Piece&)`; valid until the next get().
  template <typename Build>
  const PolytopicPredictor& get(const Eigen::Matrix2d& A0, const Bounds& speed, bool rate_form,
                                const ModelBounds& model, Build&& build) {
    if (!keep_) return build(scratch_[rate_form ? 1 : 0]);
    const Key key = make_key(A0, speed, rate_form, model);
    if (const auto found = kept_.find(key); found != kept_.end()) return found->second->piece();
    if (kept_.size() == max_entries) kept_.clear();
    auto piece = std::make_unique<Piece>();
    build(*piece);
    return kept_.emplace(key, std::move(piece)).first->second->piece();
  }

 private:
  using Key = std::array<std::uint64_t, 13>;
  struct KeyHash {
    std::size_t operator()(const Key& key) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ULL;
      for (const std::uint64_t word : key) h = (h ^ word) * 0x100000001b3ULL;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };
  static Key make_key(const Eigen::Matrix2d& A0, const Bounds& speed, bool rate_form,
                      const ModelBounds& model);
  static constexpr std::size_t max_entries = 4096;
  bool keep_;
  std::unordered_map<Key, std::unique_ptr<Piece>, KeyHash> kept_;
  std::array<Piece, 2> scratch_;  // the spec's form, the rate form
};

}  // namespace lpvbox::highway::detail
