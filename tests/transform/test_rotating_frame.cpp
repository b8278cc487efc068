// The rotating frame of issue 18: R(t) and its guaranteed enclosure over a time interval.

#include <lpvbox/transform/rotating_frame.hpp>

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

namespace lpvbox {
namespace {

RotatingFrame one_pair(double a, double b) { return RotatingFrame(2, {{0, 2, a, b}}); }

TEST(RotatingFrame, GeneratorRealPartsAndBlockOnesOfAMixedFrame) {
  // A pair -0.5 +- 3i on coordinates 0-1 and a real eigenvalue -2 on coordinate 2.
  const RotatingFrame frame(3, {{0, 2, -0.5, 3.0}, {2, 1, -2.0, 0.0}});
  Eigen::MatrixXd D(3, 3), Omega(3, 3), P(3, 3);
  D << -0.5, 0, 0, 0, -0.5, 0, 0, 0, -2;
  Omega << 0, 3, 0, -3, 0, 0, 0, 0, 0;
  P << 1, 1, 0, 1, 1, 0, 0, 0, 1;
  EXPECT_EQ(frame.real_parts(), D);
  EXPECT_EQ(frame.generator(), Omega);
  EXPECT_EQ(frame.block_ones(), P);
  EXPECT_EQ(frame.abscissa(), -0.5);
  EXPECT_EQ(frame.frequencies(), std::vector<double>{3.0});
}

TEST(RotatingFrame, RotationIsTheExponentialOfTheGenerator) {
  // R(t) = exp(Omega t): at b t = pi / 2, [[0, 1], [-1, 0]] (by hand); R R^T = I.
  const RotatingFrame frame = one_pair(-1.0, 2.0);
  Eigen::MatrixXd R(2, 2);
  frame.rotation(std::acos(-1.0) / 4.0, R);
  EXPECT_NEAR(R(0, 0), 0.0, 1e-15);
  EXPECT_NEAR(R(0, 1), 1.0, 1e-15);
  EXPECT_NEAR(R(1, 0), -1.0, 1e-15);
  EXPECT_NEAR(R(1, 1), 0.0, 1e-15);
  EXPECT_TRUE((R * R.transpose()).isApprox(Eigen::MatrixXd::Identity(2, 2), 1e-15));
}

TEST(RotatingFrame, EnclosureOfAStepIsAsWideAsTheTurn) {
  // Over [0, 0.01] with b = 2 the angle turns by 0.02: cos stays within 2e-4 of cos(0.02)
  // about its midpoint and sin within 0.01 (|d sin| <= half the turn), up to rounding.
  const RotatingFrame frame = one_pair(-1.0, 2.0);
  Eigen::MatrixXd mid(2, 2), radius(2, 2);
  frame.enclose(0.0, 0.01, mid, radius);
  EXPECT_NEAR(mid(0, 0), std::cos(0.01), 1e-16);
  EXPECT_NEAR(mid(0, 1), std::sin(0.01), 1e-16);
  EXPECT_GE(radius(0, 1), 0.01 * std::cos(0.01) - 1e-12);  // sin(0.02) - sin(0.01)
  EXPECT_LE(radius(0, 1), 0.0101);
  EXPECT_LE(radius(0, 0), 1.6e-4);
  EXPECT_EQ(radius(0, 0), radius(1, 1));
}

// The enclosure contains R(t) at every t of the interval, computed in long double.
RC_GTEST_PROP(RotatingFrame, EnclosureContainsTheRotationAtEveryTime, ()) {
  const double b = *rc::gen::map(rc::gen::inRange(1, 100000), [](int k) { return 1e-3 * k; });
  const double t0 = *rc::gen::map(rc::gen::inRange(0, 2000000), [](int k) { return 1e-3 * k; });
  const double width = *rc::gen::map(rc::gen::inRange(0, 1000), [](int k) { return 1e-4 * k; });
  const double t1 = t0 + width;
  const RotatingFrame frame = one_pair(-0.5, b);
  Eigen::MatrixXd mid(2, 2), radius(2, 2);
  frame.enclose(t0, t1, mid, radius);
  for (int i = 0; i <= 16; ++i) {
    const long double t = static_cast<long double>(t0) + (static_cast<long double>(t1) - t0) * i / 16.0L;
    const long double angle = static_cast<long double>(b) * t;
    const long double c = std::cos(angle), s = std::sin(angle);
    RC_ASSERT(std::abs(c - static_cast<long double>(mid(0, 0))) <= radius(0, 0));
    RC_ASSERT(std::abs(s - static_cast<long double>(mid(0, 1))) <= radius(0, 1));
    RC_ASSERT(std::abs(-s - static_cast<long double>(mid(1, 0))) <= radius(1, 0));
  }
  // The rounding radius at the midpoint covers the rotation computed there.
  const double tm = 0.5 * (t0 + t1);
  Eigen::MatrixXd R(2, 2);
  frame.rotation(tm, R);
  const long double angle = static_cast<long double>(b) * tm;
  RC_ASSERT(std::abs(std::cos(angle) - static_cast<long double>(R(0, 0))) <= frame.rounding_radius(tm));
  RC_ASSERT(std::abs(std::sin(angle) - static_cast<long double>(R(0, 1))) <= frame.rounding_radius(tm));
}

}  // namespace
}  // namespace lpvbox
