#include <lpvbox/errors.hpp>
#include <lpvbox/model/input_bounds.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace lpvbox {
namespace {

using testing::ContainsRegex;
using testing::ThrowsMessage;

Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v(i++) = x;
  return v;
}

TEST(InputBounds, ConstantAndZero) {
  const auto c = InputBounds::constant(vec({-0.1, 0}), vec({0.1, 2}));
  EXPECT_TRUE(c.is_constant());
  EXPECT_EQ(c.at(123.0).upper, vec({0.1, 2}));
  const auto z = InputBounds::zero(3);
  EXPECT_EQ(z.at(1.0).lower, Eigen::VectorXd::Zero(3));
  EXPECT_EQ(z.dimension(), 3);
}

TEST(InputBounds, PiecewiseLinearBetweenSamplesHeldAfterTheLast) {
  // lower: 0 at t = 0, 2 at t = 1, -1 at t = 3; upper = lower + 1.
  const auto b = InputBounds::piecewise_linear({0.0, 1.0, 3.0}, {vec({0}), vec({2}), vec({-1})},
                                               {vec({1}), vec({3}), vec({0})});
  EXPECT_FALSE(b.is_constant());
  EXPECT_DOUBLE_EQ(b.at(0.0).lower(0), 0.0);
  EXPECT_DOUBLE_EQ(b.at(0.25).lower(0), 0.5);   // 0 + 0.25 * 2
  EXPECT_DOUBLE_EQ(b.at(1.0).lower(0), 2.0);
  EXPECT_DOUBLE_EQ(b.at(2.0).lower(0), 0.5);    // halfway between 2 and -1
  EXPECT_DOUBLE_EQ(b.at(2.0).upper(0), 1.5);
  EXPECT_DOUBLE_EQ(b.at(10.0).lower(0), -1.0);  // held
}

TEST(InputBounds, RejectsBadSamples) {
  EXPECT_THAT([] { InputBounds::constant(vec({1}), vec({0})); },
              ThrowsMessage<InputError>(ContainsRegex("expected lower <= upper, got 1.* > 0")));
  EXPECT_THAT([] { InputBounds::piecewise_linear({0.5}, {vec({0})}, {vec({1})}); },
              ThrowsMessage<InputError>(ContainsRegex("input.t\\[0\\]: expected 0")));
  EXPECT_THAT(
      [] { InputBounds::piecewise_linear({0, 1, 1}, {vec({0}), vec({0}), vec({0})},
                                         {vec({1}), vec({1}), vec({1})}); },
      ThrowsMessage<InputError>(ContainsRegex("input.t\\[2\\]: expected .*strictly increasing")));
  EXPECT_THAT([] { InputBounds::constant(vec({0, 1}), vec({1})); },
              ThrowsMessage<InputError>(ContainsRegex("expected 2 bounds")));
}

}  // namespace
}  // namespace lpvbox
