// Issue 19's traffic families (traffic_families.hpp): each as docs/planner.md lists it.

#include <lpvbox/highway/traffic/traffic_families.hpp>

#include <gtest/gtest.h>

#include <vector>

namespace lpvbox::highway {
namespace {

TEST(TrafficFamilies, EachIsTheRoadTrafficAndTargetSpeedsOfItsTable) {
  struct Expected {
    TrafficFamily family;
    const char* name;
    int lanes, count;
    double spacing;
    std::vector<double> target_speeds;
  };
  const std::vector<double> slow{10.0, 15.0, 20.0, 25.0, 30.0};
  const std::vector<double> spec_default = Scenario{}.ego.target_speeds;  // {20, 25, 30}
  const Expected table[] = {{TrafficFamily::d80, "D80", 3, 10, 80.0, spec_default},
                            {TrafficFamily::d40, "D40", 3, 10, 40.0, slow},
                            {TrafficFamily::l85, "L85", 4, 50, 85.0, spec_default},
                            {TrafficFamily::l42, "L42", 4, 50, 42.0, slow}};
  ASSERT_EQ(kTrafficFamilies.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) {
    const Expected& e = table[i];
    EXPECT_EQ(kTrafficFamilies[i], e.family);
    const Scenario s = traffic_family_scenario(e.family, 17);
    EXPECT_EQ(to_string(e.family), e.name);
    EXPECT_EQ(s.name, e.name);
    EXPECT_EQ(s.seed, 17U);
    EXPECT_EQ(s.lanes, e.lanes);
    ASSERT_TRUE(s.traffic.has_value());
    EXPECT_EQ(s.traffic->count, e.count);
    EXPECT_EQ(s.traffic->spacing, e.spacing);
    EXPECT_EQ(s.ego.lane, 1);
    EXPECT_EQ(s.ego.x, 0.0);
    EXPECT_EQ(s.ego.v, 25.0);
    EXPECT_EQ(s.ego.target_speeds, e.target_speeds);
    EXPECT_EQ(s.duration, 20.0);
  }
  EXPECT_EQ(spec_default, (std::vector<double>{20.0, 25.0, 30.0}));
}

}  // namespace
}  // namespace lpvbox::highway
