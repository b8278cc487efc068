#include <lpvbox/errors.hpp>
#include <lpvbox/model/input_bounds.hpp>

#include "model/shared_enclosures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <random>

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

TEST(InputBounds, ColumnSamplesAreTheSamplesOfEachColumn) {
  // Column k holds the bounds at t_k: the same bounds as the samples given one by one, hand
  // values at a sample, between samples and over an interval that contains one.
  Eigen::MatrixXd lower(2, 3), upper(2, 3);
  lower << 0, 2, -1,  //
      5, 5, 5;
  upper << 1, 3, 0,  //
      6, 7, 8;
  const auto columns = InputBounds::piecewise_linear_columns({0.0, 1.0, 3.0}, lower, upper);
  const auto samples =
      InputBounds::piecewise_linear({0.0, 1.0, 3.0}, {vec({0, 5}), vec({2, 5}), vec({-1, 5})},
                                    {vec({1, 6}), vec({3, 7}), vec({0, 8})});
  EXPECT_EQ(columns.dimension(), 2);
  EXPECT_EQ(columns.lower_samples(), lower);
  EXPECT_EQ(samples.upper_samples(), upper);
  EXPECT_DOUBLE_EQ(columns.at(2.0).upper(1), 7.5);  // halfway between 7 and 8
  for (const double t : {0.0, 0.25, 1.0, 2.0, 10.0}) {
    EXPECT_EQ(columns.at(t).lower, samples.at(t).lower) << t;
    EXPECT_EQ(columns.at(t).upper, samples.at(t).upper) << t;
  }
  Eigen::VectorXd lo(2), hi(2);
  columns.enclose(0.5, 2.0, lo, hi);
  // The smallest lower bound is at t = 2 (0.5; the sample at t = 1 is 2), the largest upper
  // bound of the first component is the sample at t = 1; interpolated values are pushed out by
  // their rounding.
  EXPECT_LE(lo(0), 0.5);
  EXPECT_NEAR(lo(0), 0.5, 1e-14);
  EXPECT_EQ(hi(0), 3.0);
  EXPECT_GE(hi(1), 7.5);
  EXPECT_NEAR(hi(1), 7.5, 8.0 * 0x1p-53 * (7.0 + 8.0) * 1.01);  // its pad: 8u (|a| + |b|)
  EXPECT_THAT(
      [&] {
        InputBounds::piecewise_linear_columns({0.0, 1.0}, lower, upper);
      },
      ThrowsMessage<InputError>(
          ContainsRegex("as many lower and upper samples as times \\(2\\), got 3 and 3")));
  EXPECT_THAT(
      [&] {
        InputBounds::piecewise_linear_columns({0.0, 1.0, 3.0}, upper, lower);
      },
      ThrowsMessage<InputError>(ContainsRegex("input\\[0\\]\\[0\\]: expected lower <= upper")));
}

TEST(InputBounds, TwoComponentEnclosureIsEachComponentsOwn) {
  // Two components are enclosed together (on pairs): each must be the enclosure of an input
  // made of that component alone (the one-by-one loop), bit for bit, over random intervals
  // inside, across and outside the samples, and at the samples themselves.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const int count = 2 + trial % 7;
    std::vector<double> times;
    Eigen::MatrixXd lower(2, count), upper(2, count);
    for (int k = 0; k < count; ++k) {
      times.push_back(k == 0 ? 0.0 : times.back() + 0.1 + std::abs(unit(rng)));
      for (int i = 0; i < 2; ++i) {
        lower(i, k) = 10.0 * unit(rng);
        upper(i, k) = lower(i, k) + std::abs(unit(rng));
      }
    }
    const auto both = InputBounds::piecewise_linear_columns(times, lower, upper);
    const auto first =
        InputBounds::piecewise_linear_columns(times, lower.topRows(1), upper.topRows(1));
    const auto second =
        InputBounds::piecewise_linear_columns(times, lower.bottomRows(1), upper.bottomRows(1));
    for (int probe = 0; probe < 40; ++probe) {
      double t0 = probe % 5 == 0 ? times[static_cast<std::size_t>(probe % count)]
                                 : times.back() * (0.6 * unit(rng) + 0.5);
      double t1 = t0 + (probe % 3 == 0 ? 0.0 : std::abs(unit(rng)));
      Eigen::VectorXd lo(2), hi(2), lo0(1), hi0(1), lo1(1), hi1(1);
      both.enclose(t0, t1, lo, hi);
      first.enclose(t0, t1, lo0, hi0);
      second.enclose(t0, t1, lo1, hi1);
      const double expected[4] = {lo0(0), lo1(0), hi0(0), hi1(0)};
      const double got[4] = {lo(0), lo(1), hi(0), hi(1)};
      EXPECT_EQ(std::memcmp(expected, got, sizeof got), 0)
          << trial << " [" << t0 << ", " << t1 << "]";
    }
  }
}

TEST(InputBounds, EnclosureContainsTheBoundsAtEveryTimeOfTheInterval) {
  // The enclosure over [t0, t1] must contain the bounds at every t of it (evaluate(), which
  // finds its sample with its own search), and at t0 = t1 be those bounds up to the
  // interpolation pad: on an even grid (where enclose() guesses the sample) and an uneven one.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const bool even : {true, false}) {
    std::vector<double> times;
    Eigen::MatrixXd lower(1, 31), upper(1, 31);
    for (int k = 0; k < 31; ++k) {
      times.push_back(even ? static_cast<double>(k) * (1.0 / 15.0)
                           : (k == 0 ? 0.0 : times.back() + 0.01 + 0.2 * unit(rng)));
      lower(0, k) = 10.0 * unit(rng) - 5.0;
      upper(0, k) = lower(0, k) + unit(rng);
    }
    const auto input = InputBounds::piecewise_linear_columns(times, lower, upper);
    for (int probe = 0; probe < 300; ++probe) {
      const double t0 = (1.1 * unit(rng) - 0.05) * times.back();
      const double t1 = probe % 4 == 0 ? t0 : t0 + 0.3 * unit(rng);
      Eigen::VectorXd lo(1), hi(1);
      input.enclose(t0, t1, lo, hi);
      for (int s = 0; s <= 10; ++s) {
        const double t = t0 + (t1 - t0) * s / 10.0;
        const Box at = input.at(t);
        EXPECT_LE(lo(0), at.lower(0)) << even << " " << t;
        EXPECT_GE(hi(0), at.upper(0)) << even << " " << t;
      }
      if (t0 == t1) {
        EXPECT_NEAR(lo(0), input.at(t0).lower(0), 1e-13) << even << " " << t0;
        EXPECT_NEAR(hi(0), input.at(t0).upper(0), 1e-13) << even << " " << t0;
      }
    }
  }
}

TEST(InputBounds, SharedEnclosuresAreTheSamplesOwn) {
  // Copies made by SharedEnclosures::of share their last enclosure: asked in turn by several
  // copies, for the same interval again and for new ones (as the bases of a prediction ask, step
  // after step), each answer has the bits of an unshared enclosure of the same interval.
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> times;
  Eigen::MatrixXd lower(3, 21), upper(3, 21);
  for (int k = 0; k < 21; ++k) {
    times.push_back(0.1 * static_cast<double>(k));
    for (int i = 0; i < 3; ++i) {
      lower(i, k) = 4.0 * unit(rng) - 2.0;
      upper(i, k) = lower(i, k) + unit(rng);
    }
  }
  const auto input = InputBounds::piecewise_linear_columns(times, lower, upper);
  const InputBounds shared = detail::SharedEnclosures::of(input);
  const InputBounds copies[2] = {shared, shared};
  Eigen::VectorXd lo(3), hi(3), own_lo(3), own_hi(3);
  double t0 = 0.0;
  for (int step = 0; step < 60; ++step) {
    const double t1 = t0 + (step % 5 == 0 ? 0.0 : 0.05 + 0.1 * unit(rng));
    input.enclose(t0, t1, own_lo, own_hi);
    for (int ask = 0; ask < 3; ++ask) {
      copies[ask % 2].enclose(t0, t1, lo, hi);
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(std::memcmp(&lo(i), &own_lo(i), sizeof(double)), 0) << step << " " << i;
        EXPECT_EQ(std::memcmp(&hi(i), &own_hi(i), sizeof(double)), 0) << step << " " << i;
      }
    }
    if (step % 3 != 0) t0 = t1;  // now and then the same start again
  }
  // A constant input needs no memo: its copy is the input.
  const auto constant =
      InputBounds::constant(Eigen::Vector2d(-1.0, 0.0), Eigen::Vector2d(1.0, 2.0));
  Eigen::VectorXd c_lo(2), c_hi(2);
  detail::SharedEnclosures::of(constant).enclose(0.0, 1.0, c_lo, c_hi);
  EXPECT_EQ(c_lo, Eigen::Vector2d(-1.0, 0.0));
  EXPECT_EQ(c_hi, Eigen::Vector2d(1.0, 2.0));
}

}  // namespace
}  // namespace lpvbox
