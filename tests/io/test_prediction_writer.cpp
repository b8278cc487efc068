#include <lpvbox/examples.hpp>
#include <lpvbox/io/prediction_writer.hpp>
#include <lpvbox/io/transform_writer.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sstream>
#include <string>

namespace lpvbox::io {
namespace {

Prediction small_prediction(Method method, IntegratorKind integrator = IntegratorKind::euler) {
  PredictionOptions o;
  o.method = method;
  o.integrator = integrator;
  o.dt = 0.5;
  o.horizon = 1.0;
  return predict(examples::motivating_example(), o);
}

TEST(PredictionWriter, JsonHasTheFieldsOfTheSpec) {
  const auto j = nlohmann::json::parse(prediction_to_json(small_prediction(Method::novel)));
  EXPECT_EQ(j["name"], "motivating-example");
  EXPECT_EQ(j["states"], nlohmann::json::array({"x"}));
  EXPECT_EQ(j["method"], "novel");
  EXPECT_EQ(j["integrator"], "euler");
  EXPECT_EQ(j["dt"], 0.5);
  EXPECT_EQ(j["t"], nlohmann::json::array({0.0, 0.5, 1.0}));
  ASSERT_EQ(j["lower"].size(), 3U);
  EXPECT_EQ(j["lower"][0], nlohmann::json::array({1.0}));
  EXPECT_EQ(j["upper"][0], nlohmann::json::array({1.1}));
  // One Euler step of 0.5 s by hand: lower 1 + 0.5 (-1.6) = 0.2, upper 1.1 + 0.5 (-0.45) = 0.875.
  EXPECT_DOUBLE_EQ(j["lower"][1][0].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(j["upper"][1][0].get<double>(), 0.875);
  EXPECT_EQ(j["transform"]["method"], "identity");
  EXPECT_FALSE(j.contains("tube"));  // euler gives no tube
}

TEST(PredictionWriter, GuaranteedJsonHasATubeRowPerStep) {
  const auto j = nlohmann::json::parse(
      prediction_to_json(small_prediction(Method::novel, IntegratorKind::guaranteed)));
  EXPECT_EQ(j["integrator"], "guaranteed");
  EXPECT_EQ(j["aggregation"], "max-lemma1");
  ASSERT_TRUE(j.contains("tube"));
  ASSERT_EQ(j["tube"]["lower"].size(), 2U);  // K = 2 steps
  ASSERT_EQ(j["tube"]["upper"].size(), 2U);
  // Row 0 holds on [0, 0.5]: it contains both ends of the step.
  EXPECT_LE(j["tube"]["lower"][0][0].get<double>(), j["lower"][1][0].get<double>());
  EXPECT_LE(j["tube"]["lower"][0][0].get<double>(), 1.0);
  EXPECT_GE(j["tube"]["upper"][0][0].get<double>(), 1.1);
}

TEST(PredictionWriter, SubdivisionJsonStatesItsAssumption) {
  const auto j = nlohmann::json::parse(prediction_to_json(small_prediction(Method::subdivision)));
  EXPECT_EQ(j["method"], "subdivision");
  EXPECT_NE(j["assumption"].get<std::string>().find("constant"), std::string::npos);
  EXPECT_FALSE(j.contains("aggregation"));
}

TEST(PredictionWriter, CsvHeaderAndRows) {
  const std::string csv = prediction_to_csv(small_prediction(Method::naive));
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,x_lower,x_upper");
  std::getline(in, line);
  EXPECT_EQ(line, "0,1,1.1");
  std::getline(in, line);
  // Naive, one step of 0.5 s: lower 1 + 0.5 (-1.75) = 0.125, upper 1.1 + 0.5 (-0.4) = 0.9.
  double t = 0, lo = 0, hi = 0;
  char c1 = 0, c2 = 0;
  std::istringstream row(line);
  row >> t >> c1 >> lo >> c2 >> hi;
  EXPECT_EQ(t, 0.5);
  EXPECT_NEAR(lo, 0.125, 1e-15);
  EXPECT_NEAR(hi, 0.9, 1e-15);
  EXPECT_EQ(c1, ',');
  EXPECT_EQ(c2, ',');
  int rows = 2;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 3);
}

TEST(TransformWriter, JsonHasTheFieldsOfTheSpec) {
  Eigen::MatrixXd A0(2, 2);
  A0 << -1, 4, -2, -7;
  const auto j = nlohmann::json::parse(transform_to_json(choose_metzler_transform(A0)));
  EXPECT_EQ(j["method"], "eigen");
  EXPECT_EQ(j["metzler"], true);
  EXPECT_EQ(j["S"].size(), 2U);
  EXPECT_EQ(j["S_inverse"].size(), 2U);
  EXPECT_NEAR(j["A0"][0][0].get<double>(), -3.0, 1e-12);
  EXPECT_GT(j["condition_number"].get<double>(), 1.0);
  EXPECT_EQ(j["stable"], true);
}

TEST(TransformWriter, RotatingCoordinatesReportWhatTurns) {
  // -0.5 +- 2i (by hand: trace -1, det 4.25): rotating, one pair of frequency 2.
  Eigen::MatrixXd A0(2, 2);
  A0 << -0.5, 2, -2, -0.5;
  const auto j = nlohmann::json::parse(transform_to_json(choose_metzler_transform(A0)));
  EXPECT_EQ(j["method"], "rotating");
  EXPECT_EQ(j["time_varying"], true);
  EXPECT_EQ(j["stable"], true);
  ASSERT_EQ(j["frequencies"].size(), 1U);
  EXPECT_NEAR(j["frequencies"][0].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(j["abscissa"].get<double>(), -0.5, 1e-12);
  ASSERT_EQ(j["blocks"].size(), 1U);
  EXPECT_EQ(j["blocks"][0]["size"], 2);
  // The static transforms say that nothing turns.
  A0 << -1, 4, -2, -7;
  EXPECT_EQ(nlohmann::json::parse(transform_to_json(choose_metzler_transform(A0)))["time_varying"], false);
}

TEST(PredictionWriter, RotatingPredictionNamesItsFrequencies) {
  Eigen::MatrixXd A0(2, 2);
  A0 << -0.5, 2, -2, -0.5;
  const LpvSystem system(UncertainDynamics::polytope(A0, {Eigen::MatrixXd::Zero(2, 2)}),
                         Eigen::MatrixXd::Zero(2, 1), InputBounds::zero(1),
                         Box(Eigen::VectorXd::Ones(2), Eigen::VectorXd::Ones(2)));
  PredictionOptions options;
  options.horizon = 0.1;
  options.dt = 0.01;
  const auto j = nlohmann::json::parse(prediction_to_json(predict(system, options)));
  EXPECT_EQ(j["transform"]["method"], "rotating");
  EXPECT_NEAR(j["transform"]["frequencies"][0].get<double>(), 2.0, 1e-12);
}

}  // namespace
}  // namespace lpvbox::io
