// validate / check_prediction: the check fails when it must (explicit Euler on the motivating
// example, hand-made bounds), and the guaranteed integrator passes it on the motivating example
// and on 200 random systems of every family.

#include <lpvbox/errors.hpp>
#include <lpvbox/examples.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/validation/random_systems.hpp>
#include <lpvbox/validation/validate.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace lpvbox::validation {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

PredictionOptions with(IntegratorKind integrator, double horizon) {
  PredictionOptions options;
  options.integrator = integrator;
  options.horizon = horizon;
  return options;
}

ValidationOptions runs(int count, std::uint64_t seed = 1) {
  ValidationOptions options;
  options.runs = count;
  options.seed = seed;
  return options;
}

std::string describe(const ValidationReport& report) {
  std::ostringstream out;
  out << validation_to_json(report);
  return out.str();
}

// ---------------------------------------------------------------------------------------------
// The check can fail.

TEST(Validate, EulerMissesTheTrueTrajectoryOfTheMotivatingExample) {
  // Upper bound of the novel predictor for x > 0: dx/dt = -1.5 x + x + 0.1 = -0.5 x + 0.1, which
  // is also the true trajectory with theta = 0.5, d = 0.1 held from x0 = 1.1:
  //   x(t) = 0.2 + 0.9 e^{-0.5 t};  Euler (dt = 0.01): 0.2 + 0.9 (1 - 0.005)^k.
  // The difference grows until t = 2, so over [0, 1] the largest is at t = 1:
  //   0.9 (e^{-0.5} - 0.995^100) = 6.85e-4 (0.745878 against 0.745193).
  // No admissible trajectory exceeds that one (it is the upper envelope), and the Euler lower
  // bound decays faster than the true lower envelope, so this is the largest violation.
  const LpvSystem system = examples::motivating_example();
  const ValidationReport report = validate(system, with(IntegratorKind::euler, 1.0), runs(20));
  const double expected = 0.9 * (std::exp(-0.5) - std::pow(0.995, 100));
  EXPECT_NEAR(expected, 6.85e-4, 1e-6);
  EXPECT_GT(report.violations, 0) << describe(report);
  EXPECT_EQ(report.tube_violations, 0);  // Euler has no tube
  EXPECT_NEAR(report.max_violation, expected, 1e-12 * (1.0 + expected)) << describe(report);
  ASSERT_TRUE(report.worst.has_value());
  EXPECT_NEAR(report.worst->time, 1.0, 1e-12);
  EXPECT_NEAR(report.worst->value, 0.2 + 0.9 * std::exp(-0.5), 1e-12);
  EXPECT_NEAR(report.worst->upper, 0.2 + 0.9 * std::pow(0.995, 100), 1e-12);
  EXPECT_GE(report.violating_runs, 1);
  EXPECT_EQ(report.runs, 20);
  EXPECT_EQ(report.hold_runs, 8);  // 2 vertices x 2 input corners x 2 initial corners, all
  EXPECT_EQ(report.checked_points, 20 * 101);
}

TEST(Validate, EulerOverTheFullHorizonPeaksAtTwoSeconds) {
  // Over the model's 10 s, the largest gap 0.9 (e^{-0.005 k} - 0.995^k) is near k = 200.
  const LpvSystem system = examples::motivating_example();
  PredictionOptions options;
  options.integrator = IntegratorKind::euler;
  const ValidationReport report = validate(system, options, runs(16));  // all 8 hold runs
  double expected = 0.0;
  int at = 0;
  for (int k = 0; k <= 1000; ++k) {
    const double gap = 0.9 * (std::exp(-0.005 * k) - std::pow(0.995, k));
    if (gap > expected) expected = gap, at = k;
  }
  EXPECT_NEAR(report.max_violation, expected, 1e-11) << describe(report);
  ASSERT_TRUE(report.worst.has_value());
  EXPECT_NEAR(report.worst->time, 0.01 * at, 1e-9);
}

/// x' = -x, x(0) in [1, 2], no input: x(t) = x0 e^{-t}, and prediction bounds made by hand.
LpvSystem decay_system() {
  LpvSystem system(
      UncertainDynamics::polytope(MatrixXd::Constant(1, 1, -1.0), {MatrixXd::Zero(1, 1)}),
      MatrixXd(), InputBounds::zero(1),
      Box(VectorXd::Constant(1, 1.0), VectorXd::Constant(1, 2.0)));
  return system;
}

Prediction hand_made(const LpvSystem& system, int steps, double dt, bool tube) {
  Prediction p;
  p.state_names = system.state_names;
  p.dt = dt;
  p.t.resize(steps + 1);
  p.lower.resize(steps + 1, 1);
  p.upper.resize(steps + 1, 1);
  for (int k = 0; k <= steps; ++k) {
    p.t(k) = k * dt;
    p.lower(k, 0) = std::exp(-p.t(k));        // x0 = 1
    p.upper(k, 0) = 2.0 * std::exp(-p.t(k));  // x0 = 2
  }
  if (tube) {
    // On [t_k, t_{k+1}] the decreasing trajectories lie in [e^{-t_{k+1}}, 2 e^{-t_k}].
    p.tube_lower.emplace(steps, 1);
    p.tube_upper.emplace(steps, 1);
    for (int k = 0; k < steps; ++k) {
      (*p.tube_lower)(k, 0) = p.lower(k + 1, 0);
      (*p.tube_upper)(k, 0) = p.upper(k, 0);
    }
  }
  return p;
}

TEST(Validate, ExtremalRunsReachTheBangBangExtremeOfAnLtiSystem) {
  // x' = [[-1, 0], [1, -3]] x + (1, -1) d, |d| <= 1, x(0) = 0. The response of x2 to an impulse
  // is g(s) = e^{-s}/2 - 3/2 e^{-3s} (by hand), which changes sign at s* = ln(3)/2, so no
  // constant d reaches the extreme: max x2(2) = int_0^2 |g| with G(s) = (e^{-3s} - e^{-s})/2,
  // = G(2) - 2 G(s*) = (3^{-1/2} - 3^{-3/2}) + (e^{-6} - e^{-2})/2 = 0.318472,
  // reached by d = -sign(g(2 - t)) (one switch, at 2 - s* = 1.4507 s). A constant d gives
  // |G(2)| = 0.066428 only. The hull of x2 at 2 s is then 2 x 0.318472 wide.
  MatrixXd A(2, 2);
  A << -1.0, 0.0, 1.0, -3.0;
  MatrixXd B(2, 1);
  B << 1.0, -1.0;
  const LpvSystem system(UncertainDynamics::polytope(A, {MatrixXd::Zero(2, 2)}), B,
                         InputBounds::constant(VectorXd::Constant(1, -1.0), VectorXd::Constant(1, 1.0)),
                         Box(VectorXd::Zero(2), VectorXd::Zero(2)));
  PredictionOptions po;
  po.horizon = 2.0;
  po.dt = 0.05;
  const Prediction p = predict(system, po);
  ValidationOptions options;
  options.runs = 2;  // one hold run and one random run
  options.extremal_runs = true;
  const ValidationReport report = check_prediction(system, p, options);
  EXPECT_EQ(report.violations, 0) << describe(report);
  EXPECT_EQ(report.extremal_runs, 4);
  EXPECT_EQ(report.runs, 6);
  const Eigen::Index K = p.steps();
  const double hull = (p.upper(K, 1) - p.lower(K, 1)) / report.final_width_ratio(1);
  const double exact = 2.0 * ((std::pow(3.0, -0.5) - std::pow(3.0, -1.5)) +
                              0.5 * (std::exp(-6.0) - std::exp(-2.0)));
  EXPECT_NEAR(exact, 0.636944, 1e-6);
  EXPECT_LE(hull, exact + 1e-9);
  // 40 pieces of 0.05 s: the switch falls 0.0007 s from its exact time, where |g| ~ 0.4 s.
  EXPECT_GE(hull, exact - 1e-3);
  // Without them the same seed's two runs span far less.
  options.extremal_runs = false;
  const ValidationReport plain = check_prediction(system, p, options);
  EXPECT_EQ(plain.extremal_runs, 0);
  EXPECT_LT((p.upper(K, 1) - p.lower(K, 1)) / plain.final_width_ratio(1), exact - 0.1);
}

TEST(Validate, ExtremalRunsHoldTheParameterForTheSubdivisionMethod) {
  // The subdivision method is valid only for a constant theta, and validate() holds theta in
  // every run for it: the extremal runs too, or they would report misses that are not.
  const LpvSystem system = examples::motivating_example();
  PredictionOptions options;
  options.method = Method::subdivision;
  options.horizon = 2.0;
  ValidationOptions v;
  v.runs = 10;
  v.extremal_runs = true;
  const ValidationReport report = validate(system, options, v);
  EXPECT_EQ(report.extremal_runs, 2);
  EXPECT_EQ(report.violations, 0) << describe(report);
}

TEST(Validate, ExtremalPiecesMustBePositive) {
  const LpvSystem system = decay_system();
  ValidationOptions options;
  options.extremal_pieces = 0;
  EXPECT_THROW(validate(system, {}, options), InputError);
}

TEST(Validate, ExactBoundsPassAndTheirWidthRatioIsOne) {
  const LpvSystem system = decay_system();
  const Prediction p = hand_made(system, 10, 0.1, true);
  const ValidationReport report = check_prediction(system, p, runs(6));
  EXPECT_EQ(report.violations, 0) << describe(report);
  EXPECT_EQ(report.max_violation, 0.0);
  // Both corners of x0 are hold runs, so the sampled hull is [e^{-t}, 2 e^{-t}] exactly.
  EXPECT_EQ(report.hold_runs, 2);
  EXPECT_NEAR(report.width_ratio, 1.0, 1e-12);
  EXPECT_NEAR(report.final_width_ratio(0), 1.0, 1e-12);
  EXPECT_EQ(report.checked_points, 6 * 11);
  EXPECT_EQ(report.checked_tube_points, 6 * 10 * (3 + 2));  // 3 interior points and both ends
}

TEST(Validate, WidthRatioOfBoundsTwiceTheHullIsTwo) {
  const LpvSystem system = decay_system();
  Prediction p = hand_made(system, 10, 0.1, false);
  // Widen [e^{-t}, 2 e^{-t}] to [0.5 e^{-t}, 2.5 e^{-t}]: twice the hull's width.
  for (int k = 0; k <= 10; ++k) {
    const double e = std::exp(-p.t(k));
    p.lower(k, 0) = 0.5 * e;
    p.upper(k, 0) = 2.5 * e;
  }
  const ValidationReport report = check_prediction(system, p, runs(4));
  EXPECT_NEAR(report.width_ratio, 2.0, 1e-12);
  ASSERT_EQ(report.final_width_ratio.size(), 1);
  EXPECT_NEAR(report.final_width_ratio(0), 2.0, 1e-12);  // at t = 1 s as everywhere
}

TEST(Validate, OneBoundTooLowIsReportedAtItsTime) {
  const LpvSystem system = decay_system();
  Prediction p = hand_made(system, 10, 0.1, false);
  p.upper(5, 0) -= 1e-6;  // the run from x0 = 2 (a hold run) reaches 2 e^{-0.5} at t = 0.5
  const ValidationReport report = check_prediction(system, p, runs(4));
  EXPECT_GE(report.grid_violations, 1) << describe(report);
  EXPECT_NEAR(report.max_violation, 1e-6, 1e-12);
  ASSERT_TRUE(report.worst.has_value());
  EXPECT_DOUBLE_EQ(report.worst->time, 0.5);
  EXPECT_EQ(report.worst->state, 0);
  EXPECT_FALSE(report.worst->in_tube);
}

TEST(Validate, ATubeRowThatMissesTheInsideOfItsStepIsCaught) {
  // Tube row 3 (the step [0.3, 0.4]) raised to [e^{-0.3}, ...]: inside the step the run from
  // x0 = 1 is below it (x(t) = e^{-t} < e^{-0.3} for t in (0.3, 0.4]) although the grid rows
  // hold. Runs 0 and 1 are the two corners of x0 (hold runs), runs 2 and 3 random.
  const LpvSystem system = decay_system();
  Prediction p = hand_made(system, 10, 0.1, true);
  (*p.tube_lower)(3, 0) = std::exp(-0.3);
  const ValidationReport report = check_prediction(system, p, runs(4));
  EXPECT_EQ(report.grid_violations, 0);
  // From x0 = 1: t = 0.3 on the bound; t = 0.325, 0.35, 0.375 and 0.4 below it.
  EXPECT_GE(report.tube_violations, 4) << describe(report);
  EXPECT_NEAR(report.max_violation, std::exp(-0.3) - std::exp(-0.4), 1e-12);
  ASSERT_TRUE(report.worst.has_value());
  EXPECT_TRUE(report.worst->in_tube);
  EXPECT_NEAR(report.worst->time, 0.4, 1e-12);
}

TEST(Validate, NoHullWidthGivesNoWidthRatio) {
  // A deterministic system: every run is the same, the hull has no width anywhere.
  const LpvSystem system(
      UncertainDynamics::polytope(MatrixXd::Constant(1, 1, -1.0), {MatrixXd::Zero(1, 1)}),
      MatrixXd(), InputBounds::zero(1), Box(VectorXd::Ones(1), VectorXd::Ones(1)));
  Prediction p = hand_made(system, 4, 0.25, false);
  p.upper = p.lower;
  const ValidationReport report = check_prediction(system, p, runs(3));
  EXPECT_EQ(report.violations, 0) << describe(report);
  EXPECT_TRUE(std::isnan(report.width_ratio));
  EXPECT_NE(validation_to_json(report).find("\"width_ratio\":null"), std::string::npos);
}

TEST(Validate, RejectsBadOptionsAndMismatchedPredictions) {
  const LpvSystem system = decay_system();
  const Prediction p = hand_made(system, 4, 0.25, false);
  // The messages name the options' fields (the command line maps them to its flags).
  EXPECT_THAT([&] { (void)check_prediction(system, p, runs(0)); },
              testing::ThrowsMessage<InputError>(
                  testing::StrEq("ValidationOptions::runs: expected an integer >= 1, got 0")));
  ValidationOptions bad = runs(3);
  bad.interior_points = -1;
  EXPECT_THAT([&] { (void)check_prediction(system, p, bad); },
              testing::ThrowsMessage<InputError>(testing::StrEq(
                  "ValidationOptions::interior_points: expected an integer >= 0, got -1")));
  bad = runs(3);
  bad.tolerance = std::nan("");
  EXPECT_THAT([&] { (void)check_prediction(system, p, bad); },
              testing::ThrowsMessage<InputError>(testing::StartsWith(
                  "ValidationOptions::tolerance: expected a finite number >= 0")));
  Prediction wrong = p;
  wrong.lower.resize(5, 2);
  EXPECT_THROW(check_prediction(system, wrong, runs(3)), InputError);
  const Prediction other = hand_made(system, 5, 0.2, false);
  const std::vector<Prediction> both{p, other};
  EXPECT_THROW(check_predictions(system, both, runs(3)), InputError);
}

// ---------------------------------------------------------------------------------------------
// Determinism.

TEST(Validate, SameSeedSameReportAndTheProgressCallbackChangesNothing) {
  const LpvSystem system =
      random_system({SystemFamily::real_eigenvalues, DynamicsForm::interval, 3, true}, 7);
  PredictionOptions options;
  options.integrator = IntegratorKind::euler;
  ValidationOptions quiet = runs(15, 99);
  ValidationOptions noisy = quiet;
  std::vector<int> calls;
  noisy.progress = [&calls](int done, int total) {
    EXPECT_EQ(total, 15);
    calls.push_back(done);
  };
  const ValidationReport a = validate(system, options, quiet);
  const ValidationReport b = validate(system, options, noisy);
  EXPECT_EQ(validation_to_json(a), validation_to_json(b));
  ASSERT_EQ(calls.size(), 15U);
  EXPECT_EQ(calls.back(), 15);
  const ValidationReport c = validate(system, options, runs(15, 100));
  EXPECT_NE(a.width_ratio, c.width_ratio);  // another seed, other random runs
}

// ---------------------------------------------------------------------------------------------
// The guaranteed integrator (the default) passes.

TEST(Validate, GuaranteedHoldsOnTheMotivatingExample) {
  // The model's dt = 0.01 s and 10 s, the default (guaranteed) integrator.
  const LpvSystem system = examples::motivating_example();
  std::vector<Prediction> predictions;
  for (const Aggregation aggregation :
       {Aggregation::sum, Aggregation::max, Aggregation::max_lemma1}) {
    PredictionOptions options;
    options.aggregation = aggregation;
    predictions.push_back(predict(system, options));
  }
  PredictionOptions naive;
  naive.method = Method::naive;
  predictions.push_back(predict(system, naive));
  for (const ValidationReport& report : check_predictions(system, predictions, runs(60))) {
    SCOPED_TRACE(std::string(to_string(report.method)) + " " +
                 std::string(to_string(report.aggregation)));
    EXPECT_EQ(report.integrator, IntegratorKind::guaranteed);
    EXPECT_FALSE(report.constant_parameter);
    EXPECT_EQ(report.violations, 0) << describe(report);
    EXPECT_GT(report.checked_tube_points, 0);
    EXPECT_GE(report.width_ratio, 1.0 - 1e-9);  // sound bounds contain the sampled hull
  }
}

TEST(Validate, SubdivisionIsValidatedWithAConstantParameter) {
  // Subdivision is valid only for a constant theta: validate() holds it constant in every run.
  const LpvSystem system = examples::motivating_example();
  PredictionOptions options;
  options.method = Method::subdivision;
  const ValidationReport report = validate(system, options, runs(20));
  EXPECT_TRUE(report.constant_parameter);
  EXPECT_EQ(report.method, Method::subdivision);
  EXPECT_EQ(report.violations, 0) << describe(report);
}

TEST(Validate, GuaranteedHoldsOnTwoHundredRandomSystems) {
  // Every family, form, n = 1..8 and both kinds of input bounds (suite_spec); the novel method
  // with each aggregation and the naive method, all against the same exact trajectories.
  constexpr std::size_t systems = 204;
  long long checked = 0;
  for (std::size_t index = 0; index < systems; ++index) {
    const LpvSystem system = random_system(suite_spec(index), 5000 + index);
    std::vector<Prediction> predictions;
    for (const Aggregation aggregation :
         {Aggregation::sum, Aggregation::max, Aggregation::max_lemma1}) {
      PredictionOptions options;
      options.aggregation = aggregation;
      predictions.push_back(predict(system, options));
    }
    PredictionOptions naive;
    naive.method = Method::naive;
    predictions.push_back(predict(system, naive));
    const std::vector<ValidationReport> reports =
        check_predictions(system, predictions, runs(12, index));
    for (std::size_t p = 0; p < reports.size(); ++p) {
      EXPECT_EQ(reports[p].violations, 0)
          << system.name << " (seed " << index << "): " << describe(reports[p]);
      EXPECT_GT(reports[p].checked_tube_points, 0);
      checked += reports[p].checked_points + reports[p].checked_tube_points;
    }
  }
  EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace lpvbox::validation
