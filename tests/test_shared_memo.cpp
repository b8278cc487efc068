// src/shared_memo.hpp (internal): keys by exact bits, shared values, the bound.

#include "shared_memo.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace lpvbox::detail {
namespace {

BitsKey key_of(double x) {
  BitsKey k;
  k.add(x);
  return k;
}

TEST(SharedMemo, KeysTellApartEveryBitPatternAndTheShapeOfMatrices) {
  // -0.0 == 0.0 as numbers, but a function may return other bits for them: distinct keys.
  EXPECT_TRUE(key_of(0.0) < key_of(-0.0) || key_of(-0.0) < key_of(0.0));
  EXPECT_FALSE(key_of(1.5) < key_of(1.5));
  // A 2x3 and a 3x2 matrix with the same entries in memory are different inputs.
  const Eigen::MatrixXd a = Eigen::MatrixXd::Constant(2, 3, 1.0), b = Eigen::MatrixXd::Constant(3, 2, 1.0);
  BitsKey ka, kb;
  ka.add(a);
  kb.add(b);
  EXPECT_TRUE(ka < kb || kb < ka);
}

TEST(SharedMemo, FindsWhatWasInsertedAndStartsAfreshPastItsBound) {
  SharedMemo<int> memo(3);
  EXPECT_EQ(memo.find(key_of(1.0)), nullptr);
  for (int i = 0; i < 3; ++i) memo.insert(key_of(i), std::make_shared<const int>(10 * i));
  ASSERT_NE(memo.find(key_of(2.0)), nullptr);
  EXPECT_EQ(*memo.find(key_of(2.0)), 20);
  // A fourth entry clears the three others: a value held outside stays valid.
  const std::shared_ptr<const int> held = memo.find(key_of(1.0));
  memo.insert(key_of(3.0), std::make_shared<const int>(30));
  EXPECT_EQ(memo.find(key_of(1.0)), nullptr);
  EXPECT_EQ(*memo.find(key_of(3.0)), 30);
  EXPECT_EQ(*held, 10);
}

TEST(SharedMemo, ThreadsInsertingAndFindingAtOnceSeeOnlyWhatWasInserted) {
  SharedMemo<double> memo(64);
  const auto work = [&](int offset) {
    for (int i = 0; i < 2000; ++i) {
      const double x = (i + offset) % 100;
      if (const auto found = memo.find(key_of(x))) {
        EXPECT_EQ(*found, 2.0 * x);
      } else {
        memo.insert(key_of(x), std::make_shared<const double>(2.0 * x));
      }
    }
  };
  std::thread first(work, 0), second(work, 37);
  first.join();
  second.join();
}

}  // namespace
}  // namespace lpvbox::detail
