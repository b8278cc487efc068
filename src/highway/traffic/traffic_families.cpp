#include <lpvbox/errors.hpp>
#include <lpvbox/highway/traffic/traffic_families.hpp>

#include <string>

namespace lpvbox::highway {

std::string_view to_string(TrafficFamily family) {
  switch (family) {
    case TrafficFamily::d80:
      return "D80";
    case TrafficFamily::d40:
      return "D40";
    case TrafficFamily::l85:
      return "L85";
    case TrafficFamily::l42:
      return "L42";
  }
  LPVBOX_DEMAND(false);
  return {};
}

Scenario traffic_family_scenario(TrafficFamily family, std::uint64_t seed) {
  const bool four_lanes = family == TrafficFamily::l85 || family == TrafficFamily::l42;
  const bool dense = family == TrafficFamily::d40 || family == TrafficFamily::l42;
  Scenario s;
  s.name = std::string(to_string(family));
  s.lanes = four_lanes ? 4 : 3;
  s.seed = seed;
  s.ego.lane = 1;
  s.ego.x = 0.0;
  s.ego.v = 25.0;
  // Density 2 brakes below 20 m/s: the ego can follow it with the lower target speeds.
  if (dense) s.ego.target_speeds = {10.0, 15.0, 20.0, 25.0, 30.0};
  s.traffic =
      TrafficSpec{four_lanes ? 50 : 10, four_lanes ? (dense ? 42.0 : 85.0) : (dense ? 40.0 : 80.0)};
  return s;
}

}  // namespace lpvbox::highway
