// Issue 24: every valid model ends in ordered, finite bounds or a clear InputError (exit 2) /
// NumericalError (exit 3), never an internal error or an inverted box.

#include <lpvbox/certificate/theorem1_certificate.hpp>
#include <lpvbox/errors.hpp>
#include <lpvbox/integrator/euler_integrator.hpp>
#include <lpvbox/io/model_reader.hpp>
#include <lpvbox/prediction.hpp>
#include <lpvbox/predictor/polytopic_predictor.hpp>

#include "numerical_checks.hpp"
#include "support/extreme_models.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

namespace lpvbox {
namespace {

using ::testing::HasSubstr;

LpvSystem issue_model() {
  return io::read_model_file(std::string(LPVBOX_SOURCE_DIR) +
                             "/fuzz/corpus/predict/issue24-internal-error.json");
}

template <typename Error, typename Run>
std::string message_of(Run&& run) {
  try {
    run();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected the error";
  return {};
}

PredictionOptions options_for(Method method, IntegratorKind integrator) {
  PredictionOptions options;
  options.method = method;
  options.integrator = integrator;
  return options;
}

// The model of the issue: S^-1 A0 S was NaN (its eigenvectors overflow) and reached
// PolytopicPredictor's invariant Delta A_+- >= 0 (exit 4).
TEST(ExtremeModels, IssueModelNamesTheFieldWithBothIntegrators) {
  const LpvSystem system = issue_model();
  for (const IntegratorKind integrator : {IntegratorKind::guaranteed, IntegratorKind::euler}) {
    const std::string message = message_of<InputError>(
        [&] { static_cast<void>(predict(system, options_for(Method::novel, integrator))); });
    EXPECT_THAT(message, HasSubstr("dynamics.A0[1][2]"));
    EXPECT_THAT(message, HasSubstr("rescale the model"));
  }
  EXPECT_THAT(message_of<InputError>([&] { static_cast<void>(certify(system)); }),
              HasSubstr("dynamics.A0[1][2]"));
}

TEST(ExtremeModels, NoTransformIsChosenFromNonFiniteEigenvectors) {
  const LpvSystem system = issue_model();
  try {
    const MetzlerTransform t = choose_metzler_transform(system.dynamics().A0());
    EXPECT_TRUE(detail::is_finite(t));
  } catch (const NumericalError&) {
    // Refusing is fine too; an InternalError or a NaN transform is not.
  }
}

LpvSystem scalar(double a0, double dt, double horizon) {
  LpvSystem system(UncertainDynamics::polytope(Eigen::MatrixXd::Constant(1, 1, a0),
                                               {Eigen::MatrixXd::Zero(1, 1)}),
                   {}, InputBounds::constant(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)),
                   Box{Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, 2.0)});
  system.dt = dt;
  system.horizon = horizon;
  return system;
}

// Explicit Euler on x' = -1e8 x at dt = 0.5: 1 - 0.5e8 < 0, the box turned inside out (exit 0
// before).
TEST(ExtremeModels, EulerRefusesAnInvertedBox) {
  const LpvSystem system = scalar(-1e8, 0.5, 2.0);
  {
    const std::string message = message_of<NumericalError>([&] {
      static_cast<void>(predict(system, options_for(Method::novel, IntegratorKind::euler)));
    });
    EXPECT_THAT(message, HasSubstr("explicit Euler is unstable at PredictionOptions::dt = 0.5 s"));
    EXPECT_THAT(message, HasSubstr("use PredictionOptions::integrator guaranteed"));
    // 2 s at dt = 5e-9 is more than 1e8 steps: no step is suggested.
    EXPECT_THAT(message, ::testing::Not(HasSubstr("use PredictionOptions::dt <=")));
  }
  // The naive predictor's box alternates in sign but stays ordered here (its lower rate uses
  // the upper bound; its linear part is zero, so it sets no step limit); over a longer horizon
  // it overflows, which is refused too.
  const LpvSystem longer = scalar(-1e8, 0.5, 100.0);
  EXPECT_THAT(
      message_of<NumericalError>([&] {
        static_cast<void>(predict(longer, options_for(Method::naive, IntegratorKind::euler)));
      }),
      HasSubstr("explicit Euler at PredictionOptions::dt = 0.5 s: the bounds overflowed"));
  EXPECT_NO_THROW(static_cast<void>(predict(system)));  // the guaranteed integrator copes
}

TEST(ExtremeModels, EulerSuggestsAStepThatWorks) {
  const LpvSystem system = scalar(-100.0, 0.5, 2.0);
  const std::string message = message_of<NumericalError>([&] {
    static_cast<void>(predict(system, options_for(Method::novel, IntegratorKind::euler)));
  });
  EXPECT_THAT(message, HasSubstr("use PredictionOptions::dt <= 0.005 s"));
  PredictionOptions options = options_for(Method::novel, IntegratorKind::euler);
  options.dt = 0.005;
  const Prediction p = predict(system, options);
  EXPECT_TRUE((p.lower.array() <= p.upper.array()).all());
}

// dt < 2 |Re lambda| / |lambda|^2 and dt <= 1 / max(-J_ii): for J = -a, 1/a.
TEST(ExtremeModels, EulerStepLimitOfTheLinearPart) {
  const PolytopicPredictor predictor(
      UncertainDynamics::polytope(Eigen::MatrixXd::Constant(1, 1, -4.0),
                                  {Eigen::MatrixXd::Zero(1, 1)}),
      Eigen::MatrixXd::Identity(1, 1),
      InputBounds::constant(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)));
  EXPECT_DOUBLE_EQ(detail::euler_step_limit(predictor), 0.25);
  // A Metzler A0 with off-diagonal coupling, eigenvalues -1 (twice): the stability bound is
  // 2 |-1| / 1 = 2, the ordering bound 1 / max(-J_ii) = 1 binds.
  Eigen::MatrixXd A0(2, 2);
  A0 << -1.0, 3.0, 0.0, -1.0;
  const PolytopicPredictor metzler(
      UncertainDynamics::polytope(A0, {Eigen::MatrixXd::Zero(2, 2)}),
      Eigen::MatrixXd::Identity(2, 2),
      InputBounds::constant(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2)));
  EXPECT_NEAR(detail::euler_step_limit(metzler), 1.0, 1e-9);
}

TEST(ExtremeModels, EulerIntegratorNeverWritesAnInvertedBox) {
  const PolytopicPredictor predictor(
      UncertainDynamics::polytope(Eigen::MatrixXd::Constant(1, 1, -10.0),
                                  {Eigen::MatrixXd::Zero(1, 1)}),
      Eigen::MatrixXd::Identity(1, 1),
      InputBounds::constant(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)));
  EulerIntegrator euler(1);
  Eigen::VectorXd lower = Eigen::VectorXd::Constant(1, 1.0),
                  upper = Eigen::VectorXd::Constant(1, 2.0);
  EXPECT_THROW(euler.step(predictor, 0.0, 0.5, lower, upper), NumericalError);
}

// e^{J dt} of entries near 1e300: no dt fits in the step budget, the field is named.
TEST(ExtremeModels, HugeEntriesNameTheFieldNotASmallerStep) {
  const LpvSystem system = scalar(-1e300, 0.01, 0.05);
  for (const Method method : {Method::novel, Method::naive}) {
    const std::string message = message_of<InputError>([&] {
      static_cast<void>(predict(system, options_for(method, IntegratorKind::guaranteed)));
    });
    EXPECT_THAT(message, HasSubstr("dynamics.A0[0][0]"));
    EXPECT_THAT(message, ::testing::Not(HasSubstr("PredictionOptions::dt <=")));
  }
}

// What a predictor is built from: finite data passes; each non-finite part is named, with the
// remedy of its coordinates (the messages are built only on a failure).
TEST(ExtremeModels, PredictorDataChecksNameTheOverflowingPart) {
  Eigen::MatrixXd A0(2, 2);
  A0 << -1.0, 0.5, 0.5, -1.0;
  const UncertainDynamics dynamics = UncertainDynamics::polytope(A0, {Eigen::MatrixXd::Identity(2, 2)});
  const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(2, 1);
  const Box box{Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2)};
  EXPECT_NO_THROW(detail::require_finite_predictor_data(dynamics, B, box, false));
  Eigen::MatrixXd bad_B = B;
  bad_B(1, 0) = INFINITY;
  const std::string own = message_of<NumericalError>(
      [&] { detail::require_finite_predictor_data(dynamics, bad_B, box, false); });
  EXPECT_THAT(own, HasSubstr("B overflows"));
  EXPECT_THAT(own, HasSubstr("bring the model's entries nearer 1"));
  Box bad_box = box;
  bad_box.upper(0) = NAN;
  const std::string transformed = message_of<NumericalError>(
      [&] { detail::require_finite_predictor_data(dynamics, B, bad_box, true); });
  EXPECT_THAT(transformed, HasSubstr("the change of coordinates of the initial box overflows"));
  EXPECT_THAT(transformed, HasSubstr("PredictionOptions::method naive"));
}

// A step that is merely too long gets a smaller step that fits the budget.
TEST(ExtremeModels, ExponentialOverflowSuggestsAStepThatFits) {
  const LpvSystem system = scalar(1000.0, 1.0, 1.0);
  const std::string message =
      message_of<NumericalError>([&] { static_cast<void>(predict(system)); });
  EXPECT_THAT(message, HasSubstr("use PredictionOptions::dt <="));
}

TEST(ExtremeModels, LargestEntryNamesTheJsonPath) {
  const LpvSystem system = io::parse_model(
      R"({"dynamics": {"lower": [[-2, 0], [0, -1e200]], "upper": [[-1, 0], [0, -1]]},
          "x0": {"lower": [0, 0], "upper": [1, 1]}, "center": [0, 3e250]})",
      "test.json");
  const detail::ModelEntry e = detail::largest_entry(system);
  EXPECT_EQ(e.field, "center[1]");
  EXPECT_EQ(e.value, 3e250);
}

// The probe of the issue: a few hundred random valid models with extreme entries, fixed seed.
TEST(ExtremeModels, RandomProbeHasNoInternalErrorNorInvertedBox) {
  testing::ExtremeModelGenerator generator(24);
  std::array<int, testing::outcome_count> counts{};
  int parsed = 0;
  for (int model = 0; model < 300; ++model) {
    const std::string text = generator.next();
    std::optional<LpvSystem> system;
    try {
      system.emplace(io::parse_model(text, "probe.json"));
    } catch (const InputError&) {
      continue;
    }
    ++parsed;
    for (int run = 0; run < testing::runs_per_model; ++run) {
      std::string message;
      const testing::Outcome outcome = testing::run_model(*system, run, &message);
      ++counts[static_cast<std::size_t>(outcome)];
      EXPECT_FALSE(testing::is_bug(outcome))
          << testing::to_string(outcome) << " in " << testing::run_name(run) << ": " << message
          << "\nmodel: " << text;
    }
  }
  EXPECT_GT(parsed, 200);
  // Not vacuous: some runs succeed and some are refused.
  EXPECT_GT(counts[static_cast<std::size_t>(testing::Outcome::ordered)], 100);
  EXPECT_GT(counts[static_cast<std::size_t>(testing::Outcome::numerical_error)] +
                counts[static_cast<std::size_t>(testing::Outcome::input_error)],
            10);
}

}  // namespace
}  // namespace lpvbox
