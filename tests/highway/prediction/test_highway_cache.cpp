// Tests of src/highway/prediction/highway_cache.hpp: the lateral input boxes are kept for the
// two half widths the forms of a vehicle take in turn, and each holds [-r, r] x {0}.

#include <gtest/gtest.h>

#include "highway/prediction/highway_cache.hpp"

namespace lpvbox::highway::detail {
namespace {

void expect_box(const InputBounds& box, double r) {
  ASSERT_EQ(box.dimension(), 2);
  EXPECT_EQ(box.lower_samples()(0, 0), -r);
  EXPECT_EQ(box.upper_samples()(0, 0), r);
  EXPECT_EQ(box.lower_samples()(1, 0), 0.0);
  EXPECT_EQ(box.upper_samples()(1, 0), 0.0);
}

TEST(HighwayCache, KeepsTheLateralInputsOfTwoHalfWidths) {
  HighwayCache cache;
  const InputBounds* spec = &cache.lateral_input(0.5);   // the spec form: omega_y
  const InputBounds* rate = &cache.lateral_input(0.52);  // the rate form: omega_y + sin remainder
  expect_box(*spec, 0.5);
  expect_box(*rate, 0.52);
  // Alternating between the two builds nothing: the same objects come back, and each still
  // holds its own width (one slot for both would hold the last one asked for).
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(&cache.lateral_input(0.5), spec);
    EXPECT_EQ(&cache.lateral_input(0.52), rate);
    expect_box(*spec, 0.5);
    expect_box(*rate, 0.52);
  }
  // A third width replaces the older of the two (the spec form's here), whose box is then
  // rebuilt with its own width.
  expect_box(cache.lateral_input(0.7), 0.7);
  EXPECT_EQ(&cache.lateral_input(0.52), rate);
  expect_box(cache.lateral_input(0.5), 0.5);
  expect_box(cache.lateral_input(0.7), 0.7);
}

}  // namespace
}  // namespace lpvbox::highway::detail
