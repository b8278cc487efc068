// The novel method in rotating coordinates (src/prediction_rotating.cpp, issue 18): a closed
// form, the oscillatory example against exact trajectories, the oscillatory random family
// (over a thousand validate runs), Euler for comparison, and the static choices unchanged.

#include <lpvbox/examples.hpp>
#include <lpvbox/io/model_reader.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/validation/random_systems.hpp>
#include <lpvbox/validation/validate.hpp>

#include <gtest/gtest.h>

#include <cmath>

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
