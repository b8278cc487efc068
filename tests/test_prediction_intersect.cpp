// The novel method in several bases at once (src/prediction_intersect.cpp, issue 23): the
// random static families against exact trajectories (over a thousand validate runs, extremal
// runs included), never wider than the chosen basis alone, a closed form, which bases run, and
// Euler in one basis.

#include <lpvbox/errors.hpp>
#include <lpvbox/examples.hpp>
#include <lpvbox/io/model_reader.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/validation/random_systems.hpp>
#include <lpvbox/validation/validate.hpp>

#include "prediction_detail.hpp"  // the cache's run memos (internal)
#include "support/same_bits.hpp"
#include "support/step_memo_access.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace lpvbox {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// The measurement's family (validation::generic_system, bench/measure_generic.cpp) on other
/// seeds: Metzler, real and complex eigenvalues, every form, n = 2..8, constant and time-varying
/// inputs, horizon 3 s (`first_seed` 23000: the measurement's own systems).
LpvSystem family_member(int s, std::uint64_t first_seed = 2300) {
  return validation::generic_system(static_cast<std::size_t>(s), first_seed);
}

/// The initial box [0.9, 1.1] x [-0.1, 0.1] of the closed-form tests.
Box closed_form_box() {
  return Box(VectorXd((VectorXd(2) << 0.9, -0.1).finished()), VectorXd((VectorXd(2) << 1.1, 0.1).finished()));
}

/// x' = [[-2, -1], [-1, -2]] x has the eigenvectors (1, 1) for -3 and (1, -1) for -1, so from
/// x(0) = c, x(t) = (c_1 + c_2)/2 e^{-3t} (1, 1) + (c_1 - c_2)/2 e^{-t} (1, -1) (by hand): linear
/// in c, so the box hull at t of x(0) in closed_form_box() is spanned by its four corners.
/// Checks that row k of `p` contains them (up to the closed form's own rounding, a few ulps) and
/// is at most twice the hull wide: in the eigenvector basis the run is exact but for the step's
/// error, and mapped back it is |V| e^{Dt} |V^-1| r against the hull's |V e^{Dt} V^-1| r, whose
/// ratio is 1 + e^{-2t} <= 2 for r = (0.1, 0.1) (by hand).
void expect_closed_form_row(const Prediction& p, Eigen::Index k) {
  const double t = p.t(k);
  double hull_lo[2] = {INFINITY, INFINITY}, hull_hi[2] = {-INFINITY, -INFINITY};
  for (const double c1 : {0.9, 1.1}) {
    for (const double c2 : {-0.1, 0.1}) {
      const double slow = 0.5 * (c1 - c2) * std::exp(-t), fast = 0.5 * (c1 + c2) * std::exp(-3.0 * t);
      const double x[2] = {fast + slow, fast - slow};
      for (int i = 0; i < 2; ++i) {
        EXPECT_LE(p.lower(k, i), x[i] + 1e-15) << "t " << t;
        EXPECT_GE(p.upper(k, i), x[i] - 1e-15) << "t " << t;
        hull_lo[i] = std::min(hull_lo[i], x[i]);
        hull_hi[i] = std::max(hull_hi[i], x[i]);
      }
    }
  }
  for (int i = 0; i < 2; ++i) {
    EXPECT_LE(p.upper(k, i) - p.lower(k, i), 2.0 * (hull_hi[i] - hull_lo[i]) + 1e-6) << "t " << t;
  }
}

TEST(IntersectedPrediction, RandomFamilyHasNoViolationInOverAThousandRuns) {
  // 63 systems x (16 random runs + 2 extremal runs per state) exact trajectories, grid and
  // tubes checked; most of the non-Metzler ones run in two bases or more.
  long long runs = 0, violations = 0;
  int intersected = 0;
  for (int s = 0; s < 63; ++s) {
    const LpvSystem system = family_member(s);
    SCOPED_TRACE(system.name);
    const Prediction p = predict(system);
    if (!p.intersected_with.empty()) ++intersected;
    validation::ValidationOptions options;
    options.runs = 16;
    options.seed = static_cast<std::uint64_t>(s) + 3;
    options.extremal_runs = true;
    const validation::ValidationReport report = validation::check_prediction(system, p, options);
    EXPECT_EQ(report.violations, 0);
    EXPECT_EQ(report.extremal_runs, 2 * system.state_dimension());
    runs += report.runs;
    violations += report.violations;
  }
  EXPECT_GE(runs, 1000);
  EXPECT_EQ(violations, 0);
  EXPECT_GE(intersected, 30);  // of the 42 non-Metzler centres
}

TEST(IntersectedPrediction, NeverWiderThanTheChosenBasisAlone) {
  // The chosen basis runs in both, and the intersection only narrows its boxes; the
  // guaranteed step from a smaller box gives a smaller box (up to its own tube search, whose
  // rounding is far below this tolerance).
  for (int s = 0; s < 42; ++s) {
    const LpvSystem system = family_member(s);
    SCOPED_TRACE(system.name);
    PredictionOptions single;
    single.coordinates = Coordinates::single;
    const Prediction alone = predict(system, single);
    const Prediction both = predict(system);
    ASSERT_EQ(alone.transform->method, both.transform->method);
    for (Eigen::Index k = 0; k <= alone.steps(); k += 10) {
      for (Eigen::Index i = 0; i < system.state_dimension(); ++i) {
        const double slack = 1e-9 * (1.0 + std::abs(alone.upper(k, i)) + std::abs(alone.lower(k, i)));
        EXPECT_GE(both.lower(k, i), alone.lower(k, i) - slack) << "k " << k << " state " << i;
        EXPECT_LE(both.upper(k, i), alone.upper(k, i) + slack) << "k " << k << " state " << i;
      }
    }
  }
}

TEST(IntersectedPrediction, ContainsTheClosedFormOfANonMetzlerSystem) {
  // A0 = [[-2, -1], [-1, -2]] (not Metzler), no uncertainty, no input (expect_closed_form_row).
  MatrixXd A0(2, 2);
  A0 << -2.0, -1.0, -1.0, -2.0;
  LpvSystem system(UncertainDynamics::polytope(A0, {MatrixXd::Zero(2, 2)}), MatrixXd::Zero(2, 1),
                   InputBounds::zero(1), closed_form_box());
  PredictionOptions options;
  options.horizon = 2.0;
  options.dt = 0.01;
  const Prediction p = predict(system, options);
  EXPECT_FALSE(p.intersected_with.empty());
  for (Eigen::Index k = 0; k <= p.steps(); k += 20) expect_closed_form_row(p, k);
}

TEST(IntersectedPrediction, ReportsWhichBasesRan) {
  const LpvSystem complex =
      io::read_model_file(LPVBOX_SOURCE_DIR "/examples/models/complex-eigenvalues.json");
  const Prediction p = predict(complex);
  EXPECT_EQ(p.transform->method, TransformMethod::real_jordan);
  ASSERT_EQ(p.intersected_with.size(), 1u);
  EXPECT_EQ(p.intersected_with[0], TransformMethod::rotating);
  // The motivating example is Metzler and its A0 a vertex: the identity on the model's A0 and,
  // about the centroid, the identity again (never wider than the one basis).
  PredictionOptions single;
  single.coordinates = Coordinates::single;
  const Prediction metzler = predict(examples::motivating_example());
  const Prediction metzler_alone = predict(examples::motivating_example(), single);
  EXPECT_TRUE(metzler.recentred);
  EXPECT_EQ(metzler.intersected_with, (std::vector<TransformMethod>{TransformMethod::identity}));
  EXPECT_TRUE((metzler.upper.array() <= metzler_alone.upper.array() + 1e-12).all());
  EXPECT_TRUE((metzler.lower.array() >= metzler_alone.lower.array() - 1e-12).all());
  const Prediction complex_alone = predict(complex, single);
  EXPECT_TRUE(complex_alone.intersected_with.empty());
  EXPECT_FALSE(complex_alone.recentred);
}

TEST(IntersectedPrediction, TheCentroidsBasesThatPayRun) {
  // Systems 9 and 135 of measure_generic have a Metzler A0 and a centroid with a complex pair:
  // its rotating basis ran beside them (split, rotating) and moved neither width at 3 s (to the
  // three digits of docs/benchmarks.md, "The bases that pay"); a model with a
  // complex pair (system 44, chosen real-Jordan) keeps the centroid's rotating basis, without
  // the centroid's static real-Jordan one (real-Jordan, split, rotating before).
  for (const int s : {9, 135}) {
    const LpvSystem system = family_member(s, 23000);
    const Prediction p = predict(system);
    EXPECT_EQ(p.transform->method, TransformMethod::identity) << s;
    EXPECT_TRUE(p.recentred) << s;
    EXPECT_FALSE(p.intersected_with.empty()) << s;
    EXPECT_EQ(
        std::count(p.intersected_with.begin(), p.intersected_with.end(), TransformMethod::rotating),
        0)
        << s;
    validation::ValidationOptions vo;
    vo.runs = 20;
    vo.extremal_runs = true;
    EXPECT_EQ(validation::check_prediction(system, p, vo).violations, 0) << s;
  }
  const Prediction complex = predict(family_member(44, 23000));
  EXPECT_EQ(complex.transform->method, TransformMethod::real_jordan);
  EXPECT_EQ(complex.intersected_with,
            (std::vector<TransformMethod>{TransformMethod::split, TransformMethod::rotating}));
}

TEST(IntersectedPrediction, AnAffineCentreIsNotRecentredButTheSamePolytopeFromAVertexIs) {
  // A(theta) = A + theta_1 M_1 + theta_2 M_2, theta in [0, 1]^2, A not Metzler: the affine form
  // stores A0 = A(theta_mean), the centroid of its four corners up to the rounding of the mean
  // (a shift below 1e-9 of the largest entry), so no second decomposition runs. The same four
  // corners as a polytope about the corner A are recentred.
  MatrixXd A(2, 2), M1(2, 2), M2(2, 2);
  A << -2.0, -1.0, -0.5, -3.0;
  M1 << 0.3, 0.1, 0.0, 0.0;
  M2 << 0.0, 0.0, 0.2, -0.3;
  const UncertainDynamics affine =
      UncertainDynamics::affine(A, {{"a", 0.0, 1.0, M1}, {"b", 0.0, 1.0, M2}});
  const LpvSystem affine_system(affine, MatrixXd::Identity(2, 1), InputBounds::zero(1),
                                closed_form_box());
  const Prediction p = predict(affine_system);
  EXPECT_FALSE(p.intersected_with.empty());  // the intersection ran (A0 is not Metzler)
  EXPECT_FALSE(p.recentred);
  const UncertainDynamics from_corner = UncertainDynamics::polytope(
      A, {MatrixXd::Zero(2, 2), M1, M2, MatrixXd(M1 + M2)});
  const LpvSystem corner_system(from_corner, MatrixXd::Identity(2, 1), InputBounds::zero(1),
                                closed_form_box());
  const Prediction q = predict(corner_system);
  EXPECT_TRUE(q.recentred);
  validation::ValidationOptions vo;
  vo.runs = 40;
  vo.extremal_runs = true;
  EXPECT_EQ(validation::check_prediction(affine_system, p, vo).violations, 0);
  EXPECT_EQ(validation::check_prediction(corner_system, q, vo).violations, 0);
}

TEST(IntersectedPrediction, AOneVertexPolytopeIsPredictedAsItsOneMatrix) {
  // A0 = -2 I (Metzler) and the one vertex Delta A = [[0, -1], [-1, 0]]: lambda = 1 always, so
  // the system is x' = [[-2, -1], [-1, -2]] x exactly (expect_closed_form_row). About its
  // centroid the vertex term vanishes (up to the recentring's rounding) and the eigenbasis of
  // that matrix runs, within the same 2x of the hull.
  const MatrixXd A0 = -2.0 * MatrixXd::Identity(2, 2);
  MatrixXd dA(2, 2);
  dA << 0.0, -1.0, -1.0, 0.0;
  LpvSystem system(UncertainDynamics::polytope(A0, {dA}), MatrixXd::Zero(2, 1), InputBounds::zero(1),
                   closed_form_box());
  PredictionOptions options;
  options.horizon = 2.0;
  options.dt = 0.01;
  const Prediction p = predict(system, options);
  EXPECT_TRUE(p.recentred);
  EXPECT_EQ(p.transform->method, TransformMethod::identity);
  expect_closed_form_row(p, p.steps());
  validation::ValidationOptions vo;
  vo.runs = 40;
  vo.extremal_runs = true;
  EXPECT_EQ(validation::check_prediction(system, p, vo).violations, 0);
}

TEST(IntersectedPrediction, EulerRunsInOneBasis) {
  // Euler's boxes are not sound, so they need not meet: intersect falls back to one basis.
  const LpvSystem complex =
      io::read_model_file(LPVBOX_SOURCE_DIR "/examples/models/complex-eigenvalues.json");
  PredictionOptions euler;
  euler.integrator = IntegratorKind::euler;
  PredictionOptions euler_single = euler;
  euler_single.coordinates = Coordinates::single;
  const Prediction a = predict(complex, euler), b = predict(complex, euler_single);
  EXPECT_TRUE(a.intersected_with.empty());
  EXPECT_EQ(a.lower, b.lower);
  EXPECT_EQ(a.upper, b.upper);
}

using test_support::same_bits;

TEST(IntersectedPrediction, CachedPredictionsWithATimeVaryingInputGiveTheBitsOfFreshOnes) {
  // A cache keeps the static bases' enclosures of a time-varying input over each step for the
  // next prediction of the same model: each cached prediction equals the fresh one, for the
  // family's time-varying members (n = 2..8, every family and form) predicted in turn, twice.
  PredictionCache cache;
  int varying = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (int s = 0; s < 42; ++s) {
      const LpvSystem system = family_member(s);
      if (system.input().is_constant()) continue;
      varying += pass == 0;
      SCOPED_TRACE(system.name);
      EXPECT_TRUE(same_bits(predict(system, {}, cache), predict(system)));
      EXPECT_TRUE(same_bits(predict(system, {}, cache), predict(system)));  // from the memo
    }
  }
  EXPECT_GE(varying, 10);
}

TEST(IntersectedPrediction, ACachedPredictionReadsTheKeptInputEnclosures) {
  // That the comparison above can fail: one kept enclosure of the input spoiled changes the
  // next cached prediction of the same model.
  LpvSystem system = family_member(0);
  for (int s = 0; system.input().is_constant(); ++s) system = family_member(s);
  PredictionCache cache;
  const Prediction fresh = predict(system);
  ASSERT_TRUE(same_bits(predict(system, {}, cache), fresh));
  double* record = detail::StepMemoTestAccess::stored_record(
      detail::PredictionCacheAccess::run_memos(cache, 0).input, 5);
  ASSERT_NE(record, nullptr);
  record[0] -= 1.0;  // a lower bound of B d over step 5, one lower
  EXPECT_FALSE(same_bits(predict(system, {}, cache), fresh));
}

TEST(IntersectedPrediction, CoordinatesParseAndNameTheField) {
  EXPECT_EQ(parse_coordinates("intersect"), Coordinates::intersect);
  EXPECT_EQ(parse_coordinates("single"), Coordinates::single);
  try {
    parse_coordinates("both", "--coordinates");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--coordinates: expected one of intersect, single, got 'both'");
  }
}

}  // namespace
}  // namespace lpvbox
