// The highway's model runs (src/highway/prediction/model_run.hpp) and the core's fixed-size
// 2-state runs they use (src/two_state/, internal). The lateral model's pieces, built in place,
// are the predictors that the general path builds for the same dynamics in the runner's
// coordinates; the longitudinal model's runner gives run_model()'s rows.
#include "highway/prediction/model_run.hpp"
#include "highway/prediction/rounded_intervals.hpp"
#include "prediction_detail.hpp"
#include "two_state/affine_model_runner.hpp"
#include "two_state/fixed_basis_runner.hpp"

#include <lpvbox/interval/interval_arithmetic.hpp>
#include <lpvbox/interval/rounding.hpp>
#include <lpvbox/transform/metzler_transform.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

namespace lpvbox::highway::detail {
namespace {

using Eigen::Matrix2d;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using lpvbox::detail::AffineModelRunner;
using lpvbox::detail::AffineTerm2;
using lpvbox::detail::FixedBasisPiece;
using lpvbox::detail::FixedSizePolytope;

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
    const auto kept = std::make_shared<const MetzlerTransform>(choose_metzler_transform(A0));
    const MetzlerTransform& transform = *kept;
    const auto aggregation = trial % 3 == 0 ? Aggregation::max : Aggregation::max_lemma1;
    for (const int count : {8, 4}) {
      const FixedSizePolytope set = random_set(A0 + 0.1 * Matrix2d::Random(), count);
      FixedBasisPiece& storage = count == 8 ? eight : four;
      const PolytopicPredictor& built =
          storage.build(kept, A0, set, input, aggregation, IntegratorKind::guaranteed, "");
      EXPECT_EQ(outputs(built), outputs(general_piece(transform, A0, set, input, aggregation)))
          << trial << " " << count;
    }
  }
}

/// The exact bits of a run's rows.
std::vector<std::uint64_t> bits_of(const ModelRun& run) {
  std::vector<std::uint64_t> out;
  for (const TimeSeries* rows : {&run.lower, &run.upper, &run.tube_lower, &run.tube_upper}) {
    out.push_back(static_cast<std::uint64_t>(rows->rows()));
    const std::size_t begin = out.size();
    out.resize(begin + static_cast<std::size_t>(rows->size()));
    std::memcpy(out.data() + begin, rows->data(),
                static_cast<std::size_t>(rows->size()) * sizeof(double));
  }
  return out;
}

TEST(HighwayIntervalHelpers, PointTimesIntervalIsTheFourProductForm) {
  // multiply(a, b) is multiply({a, a}, b) bit for bit: signed zeros, infinities, NaN,
  // subnormals and random values, on either side of each bound.
  const double special[] = {0.0,    -0.0,     1.0,       -1.0, 0x1p-1070, -0x1p-1070, 1e308,
                            -1e308, INFINITY, -INFINITY, NAN,  3.0,       -2.5};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-10.0, 10.0);
  std::vector<double> values(std::begin(special), std::end(special));
  for (int i = 0; i < 40; ++i) values.push_back(unit(rng));
  const auto bits = [](const Bounds& b) {
    std::array<std::uint64_t, 2> out{};
    std::memcpy(out.data(), b.data(), sizeof out);
    return out;
  };
  int compared = 0;
  for (const double a : values) {
    for (const double lo : values) {
      for (const double hi : {lo, 0.0, -0.0, 7.0, double(INFINITY), double(NAN)}) {
        const Bounds b{lo, hi};
        ASSERT_EQ(bits(multiply(a, b)), bits(multiply(Bounds{a, a}, b)))
            << a << " [" << lo << ", " << hi << "]";
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 10000);
}

TEST(AffineModelRunner, GivesTheRowsOfTheGeneralPath) {
  // Longitudinal-like models (one term: a Metzler centre, no change of coordinates; two terms:
  // a non-Metzler centre, changed coordinates) and random ones, constant and time-varying
  // inputs, every aggregation, both integrators, horizons whose row mappings take Eigen's
  // small and large product paths, a -0 in the initial box; one runner for every trial (its
  // storage reused). Each run must give run_model()'s bits on the LpvSystem of the same model.
  std::mt19937 rng(1214);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  AffineModelRunner runner;
  PredictionCache runner_cache;
  const Aggregation aggregations[] = {Aggregation::sum, Aggregation::max, Aggregation::max_lemma1};
  int changed = 0;
  for (int trial = 0; trial < 72; ++trial) {
    Matrix2d A, M_c, M_3;
    A << 0.0, 1.0, 0.0, 0.0;
    M_c << 0.0, 0.0, 0.0, -1.0;
    const double T = 1.0 + unit(rng);
    M_3 << 0.0, 0.0, -1.0, -T;
    std::vector<AffineTerm2> terms{{"theta1+eta2", 0.1 + 0.5 * unit(rng), 1.0 + unit(rng), M_c}};
    if (trial % 3 != 0) terms.push_back({"eta3", 0.0, 0.2 + unit(rng), M_3});
    if (trial % 6 == 5) {  // a random model
      A = Matrix2d::Random() - 2.0 * Matrix2d::Identity();
      terms[1].matrix = 0.3 * Matrix2d::Random();
    }
    const Eigen::Index steps = trial % 2 == 0 ? 30 : 8;
    const double dt = 1.0 / 15.0;
    InputBounds input =
        InputBounds::constant(Eigen::Vector2d(-0.5, 0.0), Eigen::Vector2d(0.5, 0.0));
    if (trial % 4 != 0) {
      std::vector<double> times;
      MatrixXd lower(2, steps + 1), upper(2, steps + 1);
      for (Eigen::Index k = 0; k <= steps; ++k) {
        times.push_back(static_cast<double>(k) * dt);
        const double e = -3.0 * unit(rng);
        lower.col(k) << -0.5 - 0.1 * unit(rng), e - unit(rng);
        upper.col(k) << 0.5 + 0.1 * unit(rng), e + unit(rng);
      }
      input = InputBounds::piecewise_linear_columns(std::move(times), std::move(lower),
                                                    std::move(upper));
    }
    Box x0(Eigen::Vector2d(-1.0 - unit(rng), -2.0 * unit(rng)),
           Eigen::Vector2d(1.0 + unit(rng), -0.0));
    HighwayPredictionOptions options;
    options.aggregation = aggregations[trial % 3];
    options.integrator = trial % 8 == 7 ? IntegratorKind::euler : IntegratorKind::guaranteed;
    const ModelRun* run = runner.run(A, terms, input, x0, options.aggregation, options.integrator,
                                     dt, steps, runner_cache);
    ASSERT_NE(run, nullptr);

    std::vector<AffineTerm> general_terms;
    for (const AffineTerm2& t : terms)
      general_terms.push_back({t.name, t.lower, t.upper, t.matrix});
    const UncertainDynamics dynamics = UncertainDynamics::affine(A, general_terms);
    changed += choose_metzler_transform(dynamics.A0()).changes_coordinates() ? 1 : 0;
    const LpvSystem system(dynamics, MatrixXd::Identity(2, 2), input, x0);
    PredictionCache cache;
    const ModelRun general = run_model(system, options, false, dt, steps, &cache);
    EXPECT_EQ(bits_of(*run), bits_of(general)) << "trial " << trial;
    EXPECT_EQ(run->method, general.method);
  }
  EXPECT_GT(changed, 20);  // both branches are compared
  EXPECT_LT(changed, 60);
}

TEST(AffineModelRunner, LeavesANonFiniteModelToTheGeneralPath) {
  AffineModelRunner runner;
  PredictionCache cache;
  Matrix2d A;
  A << 0.0, 1.0, 0.0, 0.0;
  const InputBounds input =
      InputBounds::constant(Eigen::Vector2d(-0.5, 0.0), Eigen::Vector2d(0.5, 0.0));
  const Box x0(Eigen::Vector2d(-1.0, -1.0), Eigen::Vector2d(1.0, 1.0));
  const HighwayPredictionOptions options;
  const std::vector<AffineTerm2> infinite_range{{"c", 0.0, INFINITY, Matrix2d::Identity()}};
  EXPECT_EQ(runner.run(A, infinite_range, input, x0, options.aggregation, options.integrator, 0.1,
                       5, cache),
            nullptr);
  Matrix2d nan_matrix = Matrix2d::Identity();
  nan_matrix(1, 0) = NAN;
  const std::vector<AffineTerm2> nan_term{{"c", 0.0, 1.0, nan_matrix}};
  EXPECT_EQ(
      runner.run(A, nan_term, input, x0, options.aggregation, options.integrator, 0.1, 5, cache),
      nullptr);
  const std::vector<AffineTerm2> finite{{"c", 0.0, 1.0, -Matrix2d::Identity()}};
  EXPECT_NE(
      runner.run(A, finite, input, x0, options.aggregation, options.integrator, 0.1, 5, cache),
      nullptr);
}

}  // namespace
}  // namespace lpvbox::highway::detail
