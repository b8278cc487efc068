// The lateral model's pieces (src/highway/run_model.hpp, internal): built in place, a piece is
// the predictor that the general path builds for the same dynamics in the runner's coordinates.
#include "highway/run_model.hpp"
#include "prediction_detail.hpp"

#include <lpvbox/interval/interval_arithmetic.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

namespace lpvbox::highway::detail {
namespace {

using Eigen::Matrix2d;
using Eigen::MatrixXd;
using Eigen::VectorXd;

/// A lateral-like centre [[0, v], [-q, -c]] and a set of `count` vertices around `centre`.
FixedSizePolytope random_set(const Matrix2d& centre, int count) {
  FixedSizePolytope set;
  set.centre = centre;
  for (int v = 0; v < count; ++v) set.vertices.push_back(0.3 * Matrix2d::Random());
  return set;
}

/// The piece by the general path: UncertainDynamics::polytope around A0, transform.apply,
/// PolytopicPredictor, and the model error of lpvbox::detail::coordinate_error (|A| doubled for
/// the rounding of V_i = centre + d_i and V_i - A0) plus the vertices' own rounding,
/// 4u |S^-1| |V_i - A0| |S| per row.
PolytopicPredictor general_piece(const MetzlerTransform& transform, const Matrix2d& A0,
                                 const FixedSizePolytope& set, const InputBounds& input,
                                 Aggregation aggregation) {
  std::vector<MatrixXd> deltas;
  Matrix2d abs_max = A0.cwiseAbs();
  for (const Matrix2d& d : set.vertices) {
    const Matrix2d V = set.centre + d;
    deltas.emplace_back(V - A0);
    abs_max = abs_max.cwiseMax(V.cwiseAbs());
  }
  const UncertainDynamics z = transform.apply(UncertainDynamics::polytope(A0, deltas));
  const MatrixXd B =
      transform.changes_coordinates() ? transform.S_inverse : MatrixXd::Identity(2, 2);
  PolytopicPredictor piece(z, B, input, aggregation);
  VectorXd d_lower(2), d_upper(2);
  input.evaluate(0.0, d_lower, d_upper);
  const double d_max = std::max(d_lower.cwiseAbs().maxCoeff(), d_upper.cwiseAbs().maxCoeff());
  const auto error =
      lpvbox::detail::coordinate_error(transform, lpvbox::detail::transform_error(transform, ""),
                                       2.0 * MatrixXd(abs_max), MatrixXd::Identity(2, 2), d_max);
  Eigen::Vector2d rows = Eigen::Vector2d::Zero();
  for (const MatrixXd& d : deltas) {
    const MatrixXd product = transform.S_inverse.cwiseAbs() * d.cwiseAbs() * transform.S.cwiseAbs();
    rows = rows.cwiseMax(product.rowwise().sum());
  }
  piece.widen_for_model_error(error.state_rows + 4.0 * rounding::unit * VectorXd(rows),
                              error.input_pad);
  return piece;
}

/// The linear part and remainder bounds at a few boxes, as exact bits.
std::vector<double> outputs(const PolytopicPredictor& p) {
  std::vector<double> out(p.linear_metzler().data(), p.linear_metzler().data() + 4);
  out.insert(out.end(), p.linear_cross().data(), p.linear_cross().data() + 4);
  std::srand(13);
  for (int box = 0; box < 6; ++box) {
    const VectorXd lo = VectorXd::Random(2), hi = lo + VectorXd::Random(2).cwiseAbs();
    VectorXd l(2), u(2);
    p.remainder_bounds(0.0, 0.1, lo, hi, l, u);
    out.insert(out.end(), {l(0), l(1), u(0), u(1)});
  }
  return out;
}

TEST(FixedBasisPiece, BuiltInPlaceIsThePieceOfTheGeneralPath) {
  // One storage per vertex count (as the lateral model keeps one per form), rebuilt for new sets,
  // centres (new changes of coordinates) and aggregations: each build gives the bits of the
  // general path's piece for that set.
  const InputBounds input =
      InputBounds::constant(Eigen::Vector2d(-0.2, 0.0), Eigen::Vector2d(0.2, 0.0));
  FixedBasisPiece eight, four;
  std::srand(21);
  for (int trial = 0; trial < 40; ++trial) {
    Matrix2d A0;
    A0 << 0.0, 15.0 + trial % 5 * 3.0, -(0.05 + 0.02 * (trial % 4)), -(0.5 + 0.1 * (trial % 3));
    const MetzlerTransform transform = choose_metzler_transform(A0);
    const auto aggregation = trial % 3 == 0 ? Aggregation::max : Aggregation::max_lemma1;
    for (const int count : {8, 4}) {
      const FixedSizePolytope set = random_set(A0 + 0.1 * Matrix2d::Random(), count);
      FixedBasisPiece& storage = count == 8 ? eight : four;
      const PolytopicPredictor& built = storage.build(transform, A0, set, input, aggregation, true);
      EXPECT_EQ(outputs(built), outputs(general_piece(transform, A0, set, input, aggregation)))
          << trial << " " << count;
    }
  }
}

}  // namespace
}  // namespace lpvbox::highway::detail
