#include <lpvbox/errors.hpp>
#include <lpvbox/model/lpv_system.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace lpvbox {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::ContainsRegex;
using testing::ThrowsMessage;

UncertainDynamics stable2() {
  return UncertainDynamics::polytope(-MatrixXd::Identity(2, 2), {MatrixXd::Zero(2, 2)});
}

TEST(LpvSystem, DefaultsToIdentityInputMatrixZeroCentreAndNamedStates) {
  const LpvSystem s(stable2(), {}, InputBounds::zero(2), Box(VectorXd::Zero(2), VectorXd::Ones(2)));
  EXPECT_EQ(s.B(), MatrixXd::Identity(2, 2));
  EXPECT_EQ(s.center(), VectorXd::Zero(2));
  EXPECT_EQ(s.state_names, (std::vector<std::string>{"x1", "x2"}));
  EXPECT_EQ(s.input_names, (std::vector<std::string>{"d1", "d2"}));
}

TEST(LpvSystem, RejectsMismatchedSizesWithExpectedAndGot) {
  const Box x0(VectorXd::Zero(2), VectorXd::Ones(2));
  EXPECT_THAT([&] { LpvSystem(stable2(), MatrixXd::Ones(3, 1), InputBounds::zero(1), x0); },
              ThrowsMessage<InputError>(ContainsRegex("B: expected 2 rows .*got 3")));
  EXPECT_THAT([&] { LpvSystem(stable2(), MatrixXd::Ones(2, 1), InputBounds::zero(2), x0); },
              ThrowsMessage<InputError>(ContainsRegex("input: expected 1 bounds .*got 2")));
  EXPECT_THAT([&] {
    LpvSystem(stable2(), {}, InputBounds::zero(2), Box(VectorXd::Zero(3), VectorXd::Ones(3)));
  }, ThrowsMessage<InputError>(ContainsRegex("x0: expected 2 lower and upper bounds, got 3")));
  EXPECT_THAT([&] {
    LpvSystem(stable2(), {}, InputBounds::zero(2), Box(VectorXd::Ones(2), VectorXd::Zero(2)));
  }, ThrowsMessage<InputError>(ContainsRegex("x0.lower\\[0\\]: expected lower <= upper")));
  EXPECT_THAT([&] { LpvSystem(stable2(), {}, InputBounds::zero(2), x0, VectorXd::Zero(1)); },
              ThrowsMessage<InputError>(ContainsRegex("center: expected 2 numbers, got 1")));
}

}  // namespace
}  // namespace lpvbox
