// The novel method in rotating coordinates (src/prediction_rotating.cpp, issue 18): a closed
// form, the oscillatory example against exact trajectories, the oscillatory random family
// (over a thousand validate runs), Euler for comparison, and the static choices unchanged.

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
#include <utility>
#include <vector>

namespace lpvbox {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

LpvSystem oscillatory_example() {
  return io::read_model_file(LPVBOX_SOURCE_DIR "/examples/models/oscillatory.json");
}

TEST(RotatingPrediction, ClosedFormOfAnUncertainFreeOscillator) {
  // x' = [[a, b], [-b, a]] x, no uncertainty, no input, x(0) = (1, 0.5): x(t) = e^{at} R(t)^T
  // ... = e^{at} (cos bt + 0.5 sin bt, -sin bt + 0.5 cos bt) (by hand). a = -0.2, b = 5: the
  // static predictors diverge (a + |b| > 0).
  const double a = -0.2, b = 5.0;
  MatrixXd A0(2, 2);
  A0 << a, b, -b, a;
  const VectorXd x0 = (VectorXd(2) << 1.0, 0.5).finished();
  LpvSystem system(UncertainDynamics::polytope(A0, {MatrixXd::Zero(2, 2)}), MatrixXd::Zero(2, 1),
                   InputBounds::zero(1), Box(x0, x0));
  PredictionOptions options;
  options.horizon = 10.0;
  options.dt = 0.01;
  const Prediction p = predict(system, options);
  ASSERT_TRUE(p.transform.has_value());
  EXPECT_EQ(p.transform->method, TransformMethod::rotating);
  for (Eigen::Index k = 0; k <= p.steps(); k += 50) {
    const double t = p.t(k), decay = std::exp(a * t);
    const double x1 = decay * (std::cos(b * t) + 0.5 * std::sin(b * t));
    const double x2 = decay * (-std::sin(b * t) + 0.5 * std::cos(b * t));
    EXPECT_LE(p.lower(k, 0), x1);
    EXPECT_GE(p.upper(k, 0), x1);
    EXPECT_LE(p.lower(k, 1), x2);
    EXPECT_GE(p.upper(k, 1), x2);
    // Tight: only the step's first-order error and rounding separate the bounds.
    EXPECT_LT(p.upper(k, 0) - p.lower(k, 0), 1e-6) << "t = " << t;
  }
}

TEST(RotatingPrediction, OscillatoryExampleIsBoundedAndContainsTheTruth) {
  // examples/models/oscillatory.json (issue 18): 300 exact trajectories switching among the
  // extremes every 0.05 s span 0.13-0.14 at 10 s (the measurement); the target is
  // within 8 times that, so below 8 x 0.135 = 1.08 per state.
  const LpvSystem system = oscillatory_example();
  const Prediction p = predict(system);
  ASSERT_EQ(p.transform->method, TransformMethod::rotating);
  const Eigen::Index last = p.steps();
  for (Eigen::Index i = 0; i < 2; ++i) EXPECT_LT(p.upper(last, i) - p.lower(last, i), 1.08);
  validation::ValidationOptions options;
  options.runs = 300;
  const validation::ValidationReport report = validation::check_prediction(system, p, options);
  EXPECT_EQ(report.violations, 0);
  EXPECT_GT(report.checked_tube_points, 0);
  for (Eigen::Index i = 0; i < 2; ++i) EXPECT_LT(report.final_width_ratio(i), 8.0);
}

TEST(RotatingPrediction, EveryAggregationAndEulerStayBounded) {
  const LpvSystem system = oscillatory_example();
  for (const Aggregation aggregation : {Aggregation::sum, Aggregation::max, Aggregation::max_lemma1}) {
    for (const IntegratorKind integrator : {IntegratorKind::guaranteed, IntegratorKind::euler}) {
      PredictionOptions options;
      options.aggregation = aggregation;
      options.integrator = integrator;
      const Prediction p = predict(system, options);
      SCOPED_TRACE(std::string(to_string(aggregation)) + " " + std::string(to_string(integrator)));
      EXPECT_EQ(p.tube_lower.has_value(), integrator == IntegratorKind::guaranteed);
      // Bounded: the width at 10 s is at most that at 5 s plus a little (it no longer grows).
      const double w5 = p.upper(500, 0) - p.lower(500, 0), w10 = p.upper(1000, 0) - p.lower(1000, 0);
      EXPECT_LT(w10, 1.2 * w5);
      EXPECT_LT(w10, 3.0);
      if (integrator == IntegratorKind::guaranteed) {
        validation::ValidationOptions v;
        v.runs = 60;
        EXPECT_EQ(validation::check_prediction(system, p, v).violations, 0);
      }
    }
  }
}

TEST(RotatingPrediction, OscillatoryRandomFamilyHasNoViolationInOverAThousandRuns) {
  // n = 2..8, the three forms, constant and time-varying inputs: 35 systems x 40 runs = 1400
  // exact trajectories (piecewise-constant, matrix exponentials), grid and tubes checked.
  long long runs = 0, violations = 0;
  for (int s = 0; s < 35; ++s) {
    validation::RandomSystemSpec spec;
    spec.family = validation::SystemFamily::oscillatory;
    spec.dimension = 2 + s % 7;
    spec.form = static_cast<DynamicsForm>((s / 7) % 3);
    spec.time_varying_input = s % 2 == 1;
    const LpvSystem system = validation::random_system(spec, 1800 + static_cast<std::uint64_t>(s));
    SCOPED_TRACE(system.name);
    const Prediction p = predict(system);
    ASSERT_EQ(p.transform->method, TransformMethod::rotating);
    validation::ValidationOptions options;
    options.runs = 40;
    options.seed = static_cast<std::uint64_t>(s) + 7;
    const validation::ValidationReport report = validation::check_prediction(system, p, options);
    EXPECT_EQ(report.violations, 0);
    runs += report.runs;
    violations += report.violations;
  }
  EXPECT_GE(runs, 1000);
  EXPECT_EQ(violations, 0);
}

using test_support::same_bits;

LpvSystem random_of(validation::SystemFamily family, Eigen::Index n, bool varying,
                    std::uint64_t seed) {
  validation::RandomSystemSpec spec;
  spec.family = family;
  spec.dimension = n;
  spec.time_varying_input = varying;
  LpvSystem system = validation::random_system(spec, seed);
  system.horizon = 2.0;
  return system;
}

TEST(RotatingPrediction, CachedPredictionsGiveTheBitsOfFreshOnes) {
  // A cache keeps what the rotating runs compute from the times alone (the prepared steps, R at
  // the grid times) for the next prediction of the same model. Each cached prediction must
  // equal the fresh one: the same model again, from another initial box (other boxes, other
  // subdivided steps), another model in between (the memos start afresh), time-varying inputs,
  // the rotating basis alone (single) and beside static ones (intersect), and Euler.
  const LpvSystem osc = oscillatory_example();
  LpvSystem wide(osc.dynamics(), osc.B(), osc.input(),
                 Box(3.0 * osc.x0().lower, 3.0 * osc.x0().upper), osc.center());
  wide.horizon = osc.horizon;
  wide.dt = osc.dt;
  const LpvSystem varying = random_of(validation::SystemFamily::oscillatory, 4, true, 1811);
  const LpvSystem complex =
      random_of(validation::SystemFamily::complex_eigenvalues, 4, true, 23002);
  PredictionOptions intersect, single, euler;
  const Prediction beside = predict(complex);  // a rotating basis beside static ones
  ASSERT_NE(beside.transform->method, TransformMethod::rotating);
  ASSERT_NE(std::find(beside.intersected_with.begin(), beside.intersected_with.end(),
                      TransformMethod::rotating),
            beside.intersected_with.end());
  single.coordinates = Coordinates::single;
  euler.integrator = IntegratorKind::euler;
  const std::vector<std::pair<const LpvSystem*, const PredictionOptions*>> runs = {
      {&osc, &intersect},     {&osc, &intersect},     {&wide, &intersect},
      {&varying, &intersect}, {&osc, &intersect},     {&varying, &intersect},
      {&varying, &intersect}, {&complex, &intersect}, {&complex, &intersect},
      {&osc, &single},        {&osc, &single},        {&wide, &single},
      {&varying, &single},    {&varying, &single},    {&osc, &euler},
      {&osc, &euler}};
  PredictionCache cache;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const auto& [system, options] = runs[r];
    SCOPED_TRACE("run " + std::to_string(r) + ": " + system->name);
    EXPECT_TRUE(same_bits(predict(*system, *options, cache), predict(*system, *options)));
  }
  EXPECT_GT(detail::StepMemoTestAccess::stored(
                detail::PredictionCacheAccess::run_memos(cache, 0).prepared),
            0);
  EXPECT_GT(
      detail::StepMemoTestAccess::stored(detail::PredictionCacheAccess::run_memos(cache, 0).points),
      0);
}

/// Whether the cached predictions of the oscillatory example read the memo `pick` chooses of
/// their run: after two cached predictions equal to a fresh one, entry 0 of the record of grid
/// step 10 is spoiled, and the next cached prediction must differ.
void expect_the_kept_record_is_read(detail::StepMemo& (*pick)(detail::RunMemos&)) {
  const LpvSystem osc = oscillatory_example();
  PredictionOptions single;
  single.coordinates = Coordinates::single;
  PredictionCache cache;
  const Prediction fresh = predict(osc, single);
  ASSERT_TRUE(same_bits(predict(osc, single, cache), fresh));
  ASSERT_TRUE(same_bits(predict(osc, single, cache), fresh));
  double* record = detail::StepMemoTestAccess::stored_record(
      pick(detail::PredictionCacheAccess::run_memos(cache, 0)), 10);
  ASSERT_NE(record, nullptr);
  record[0] *= 0.999;
  EXPECT_FALSE(same_bits(predict(osc, single, cache), fresh));
}

TEST(RotatingPrediction, ACachedPredictionReadsTheKeptSteps) {
  // That the comparison above can fail: one kept prepared step spoiled (the cosine of its
  // turn) changes the next cached prediction of the same model.
  expect_the_kept_record_is_read(
      [](detail::RunMemos& m) -> detail::StepMemo& { return m.prepared; });
}

TEST(RotatingPrediction, ACachedPredictionReadsTheKeptRotationsAtTheGridTimes) {
  // The same for the other memo: one kept enclosure of R(t_k) spoiled (an entry of its
  // midpoint, which maps the box at t_k back).
  expect_the_kept_record_is_read([](detail::RunMemos& m) -> detail::StepMemo& { return m.points; });
}

TEST(RotatingPrediction, StaticCentresKeepTheirStaticCoordinates) {
  // The motivating example (Metzler) and the bundled complex-eigenvalue model (a stable real
  // Jordan predictor) are not rotated.
  EXPECT_EQ(predict(examples::motivating_example()).transform->method, TransformMethod::identity);
  const LpvSystem complex =
      io::read_model_file(LPVBOX_SOURCE_DIR "/examples/models/complex-eigenvalues.json");
  EXPECT_EQ(predict(complex).transform->method, TransformMethod::real_jordan);
}

}  // namespace
}  // namespace lpvbox
