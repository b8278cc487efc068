// src/numerics/step_memo.hpp (internal): a record is found for exactly the interval it was
// stored for, and a memo bound to another model starts afresh.

#include "../support/step_memo_access.hpp"
#include "numerics/step_memo.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace lpvbox::detail {
namespace {

TEST(StepMemo, FindsARecordOnlyForItsInterval) {
  StepMemo memo;
  memo.bind({1.0, 2.0}, 0.1, 10, 3);
  EXPECT_EQ(memo.find(0.1, 0.2), nullptr);
  double* slot = memo.slot_for(0.1, 0.2);
  ASSERT_NE(slot, nullptr);
  slot[0] = 4.0;
  slot[1] = 5.0;
  slot[2] = 6.0;
  const double* found = memo.find(0.1, 0.2);
  ASSERT_NE(found, nullptr);
  EXPECT_EQ(found[2], 6.0);
  // The same step's grid index, another interval (a substep, another rounding of the ends).
  EXPECT_EQ(memo.find(0.1, 0.15), nullptr);
  EXPECT_EQ(memo.find(std::nextafter(0.1, 0.0), 0.2), nullptr);
  EXPECT_EQ(memo.slot_for(0.1, 0.15), nullptr);  // the step's record is taken
  EXPECT_EQ(memo.slot_for(0.1, 0.2), found);     // its own interval: the same record
  EXPECT_EQ(detail::StepMemoTestAccess::stored(memo), 1);
}

TEST(StepMemo, KeepsItsRecordsForTheSameModelOnly) {
  StepMemo memo;
  memo.bind({1.0, 2.0}, 0.1, 10, 2);
  memo.slot_for(0.0, 0.1)[0] = 7.0;
  memo.bind({1.0, 2.0}, 0.1, 10, 2);  // the same model: kept
  EXPECT_NE(memo.find(0.0, 0.1), nullptr);
  memo.bind({1.0, -0.0}, 0.1, 10, 2);  // -0 is not 0: other bits, another model
  EXPECT_EQ(memo.find(0.0, 0.1), nullptr);
  memo.slot_for(0.0, 0.1)[0] = 7.0;
  memo.bind({1.0, -0.0}, 0.05, 10, 2);  // another grid
  EXPECT_EQ(memo.find(0.0, 0.1), nullptr);
  EXPECT_EQ(detail::StepMemoTestAccess::stored(memo), 0);
  memo.bind({}, 0.05, 10, 2);  // a model named by nothing is another model too
  memo.slot_for(0.0, 0.05)[0] = 1.0;
  memo.bind({}, 0.05, 10, 2);
  EXPECT_NE(memo.find(0.0, 0.05), nullptr);
}

TEST(StepMemo, StoresNothingBeyondItsGridOrItsSize) {
  StepMemo memo;
  memo.bind({}, 1.0, 4, 1);  // steps 0..4
  EXPECT_NE(memo.slot_for(4.0, 5.0), nullptr);
  EXPECT_EQ(memo.slot_for(5.0, 6.0), nullptr);
  EXPECT_EQ(memo.slot_for(-1.0, 0.0), nullptr);
  EXPECT_EQ(memo.slot_for(std::numeric_limits<double>::quiet_NaN(), 1.0), nullptr);
  EXPECT_EQ(memo.find(std::numeric_limits<double>::infinity(), 1.0), nullptr);
  // Records of max_numbers / 2 numbers: two steps fit, whatever the grid's length.
  memo.bind({}, 1.0, 1000, StepMemo::max_numbers / 2);
  EXPECT_NE(memo.slot_for(1.0, 2.0), nullptr);
  EXPECT_EQ(memo.slot_for(2.0, 3.0), nullptr);
}

}  // namespace
}  // namespace lpvbox::detail
