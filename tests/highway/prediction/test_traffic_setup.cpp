// Tests of src/highway/prediction/traffic_setup.cpp: candidate_fronts() from the lane scans made
// once per snapshot lists the fronts that the definition gives, in its order.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "highway/prediction/traffic_setup.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

namespace lpvbox::highway::detail {
namespace {

bool in(const std::vector<int>& lanes, int lane) {
  return std::find(lanes.begin(), lanes.end(), lane) != lanes.end();
}

/// The definition, scanned vehicle by vehicle: per lane of the vehicle, every vehicle ahead
/// (nearest first) that may be in the lane, up to and including the first that surely stays in
/// it; the ego (index n), when ahead of the vehicle, is met before the first vehicle beyond it,
/// and ends the lane when it surely stays in it; each index listed once, where first met.
std::vector<std::size_t> reference_fronts(const TrafficSnapshot& snapshot, const TrafficSetup& setup,
                                          std::size_t rank, const EgoFront* ego) {
  const std::size_t n = snapshot.vehicles.size();
  const double x = snapshot.vehicles[setup.order[rank]].state.x;
  std::vector<std::size_t> fronts;
  const auto visit = [&](std::size_t index, const std::vector<int>& lanes, int lane) {
    if (!in(lanes, lane)) return false;
    if (std::find(fronts.begin(), fronts.end(), index) == fronts.end()) fronts.push_back(index);
    return lanes.size() == 1;
  };
  for (const int lane : setup.lanes[setup.order[rank]]) {
    bool ego_met = !(ego != nullptr && ego->x0 > x), done = false;
    for (std::size_t r = rank; r-- > 0 && !done;) {
      const std::size_t j = setup.order[r];
      if (!(snapshot.vehicles[j].state.x > x)) continue;
      if (!ego_met && ego->x0 < snapshot.vehicles[j].state.x) {
        ego_met = true;
        if (visit(n, ego->lanes, lane)) break;
      }
      done = visit(j, setup.lanes[j], lane);
    }
    if (!done && !ego_met) visit(n, ego->lanes, lane);
  }
  return fronts;
}

std::vector<int> random_lanes(int lanes) {
  // One lane (surely stays) or two or three neighbouring ones (may change lanes).
  const int first = *rc::gen::inRange(0, lanes);
  const int count = std::min(*rc::gen::inRange(1, 4), lanes - first);
  std::vector<int> out(static_cast<std::size_t>(count));
  std::iota(out.begin(), out.end(), first);
  return out;
}

RC_GTEST_PROP(TrafficSetup, CandidateFrontsAreTheDefinitionsInItsOrder, ()) {
  const int lanes = *rc::gen::inRange(1, 5);
  const auto n = static_cast<std::size_t>(*rc::gen::inRange(1, 30));
  TrafficSnapshot snapshot;
  snapshot.lanes = lanes;
  TrafficSetup setup;
  for (std::size_t i = 0; i < n; ++i) {
    ObservedVehicle v;
    v.state.x = 5.0 * *rc::gen::inRange(0, 20);  // on a 5 m grid: ties between vehicles too
    snapshot.vehicles.push_back(v);
    setup.lanes.push_back(random_lanes(lanes));
  }
  order_front_to_back(snapshot, setup);
  // Front to back: x never increases along the order (the reference scans it backwards).
  for (std::size_t r = 1; r < n; ++r) {
    RC_ASSERT(snapshot.vehicles[setup.order[r - 1]].state.x >=
              snapshot.vehicles[setup.order[r]].state.x);
  }
  EgoFront ego;
  ego.x0 = 5.0 * *rc::gen::inRange(0, 20) + (*rc::gen::arbitrary<bool>() ? 0.0 : 2.5);
  ego.lanes = random_lanes(lanes);
  for (std::size_t rank = 0; rank < n; ++rank) {
    RC_ASSERT(candidate_fronts(snapshot, setup, rank, nullptr) ==
              reference_fronts(snapshot, setup, rank, nullptr));
    RC_ASSERT(candidate_fronts(snapshot, setup, rank, &ego) ==
              reference_fronts(snapshot, setup, rank, &ego));
  }
}

TEST(TrafficSetup, TheEgoEndsALaneItSurelyStaysIn) {
  // Vehicle 0 at x = 0 in lane 1, vehicles 1 (x = 20, lanes 1-2) and 2 (x = 40, lane 1) ahead;
  // the ego at x = 30. Staying in lane 1 it is met between them and ends the lane: {1, ego}.
  // Free to move to lane 2, it is met there and vehicle 2 still ends the lane: {1, ego, 2}.
  TrafficSnapshot snapshot;
  snapshot.lanes = 3;
  for (const double x : {0.0, 20.0, 40.0}) {
    ObservedVehicle v;
    v.state.x = x;
    snapshot.vehicles.push_back(v);
  }
  TrafficSetup setup;
  setup.lanes = {{1}, {1, 2}, {1}};
  order_front_to_back(snapshot, setup);
  ASSERT_EQ(setup.order, (std::vector<std::size_t>{2, 1, 0}));
  EgoFront ego;
  ego.x0 = 30.0;
  ego.lanes = {1};
  EXPECT_EQ(candidate_fronts(snapshot, setup, 2, &ego), (std::vector<std::size_t>{1, 3}));
  ego.lanes = {1, 2};
  EXPECT_EQ(candidate_fronts(snapshot, setup, 2, &ego), (std::vector<std::size_t>{1, 3, 2}));
  EXPECT_EQ(candidate_fronts(snapshot, setup, 2, nullptr), (std::vector<std::size_t>{1, 2}));
  // Behind vehicle 0 the ego is no front of it.
  ego.x0 = -5.0;
  EXPECT_EQ(candidate_fronts(snapshot, setup, 2, &ego), (std::vector<std::size_t>{1, 2}));
}

}  // namespace
}  // namespace lpvbox::highway::detail
