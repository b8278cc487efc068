#pragma once
/// @file
/// The straight multi-lane road of spec/highway.md ("Road"): lanes along x, 4 m wide, lane 0 the
/// leftmost, centred at y = 0, lane i at \f$y = 4 i\f$ (y grows to the right).

namespace lpvbox::highway {

/// Width of every lane [m] (spec/highway.md "Road").
inline constexpr double kLaneWidth = 4.0;

/// A straight road along x with `lanes` lanes numbered from the left.
struct Road {
  int lanes = 3;

  /// Whether `lane` is one of the road's lanes (0 <= lane < lanes).
  [[nodiscard]] bool has_lane(int lane) const { return lane >= 0 && lane < lanes; }

  /// Lateral position of the centre of `lane`, \f$y_L = 4 L\f$ [m].
  [[nodiscard]] static double lane_center(int lane) { return kLaneWidth * lane; }

  /// The lane a lateral position lies in: the nearest centre, \f$\mathrm{round}(y / 4)\f$,
  /// clamped to the road (a vehicle beyond the outer marking counts in the outer lane).
  /// A position on a marking (y = 4 i + 2) counts in the lane on its right.
  [[nodiscard]] int lane_of(double y) const;
};

}  // namespace lpvbox::highway
