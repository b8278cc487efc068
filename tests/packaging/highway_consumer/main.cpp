// Uses the installed lpvbox::highway through its public headers only: scenario A (spec/highway.md)
// simulated for its 20 s without prediction. The ego (lane 1, x = 75 m, 25 m/s, idle, target
// speed 25 m/s) and the target (lane 2, x = 100 m, v = v0 = 23 m/s, alone in its lane) start on
// their lanes' centres at their desired speeds, so both drive straight at constant speed:
// x(20) = 75 + 25 * 20 = 575 m and 100 + 23 * 20 = 560 m. Exits 0 when the simulation agrees.

#include <lpvbox/highway/episode/simulation.hpp>
#include <lpvbox/highway/traffic/scenarios.hpp>

#include <cmath>
#include <cstdio>
#include <exception>

int main() {
  try {
    const lpvbox::highway::Episode episode =
        lpvbox::highway::simulate(lpvbox::highway::scenario_lone_target(), {});
    const auto& last = episode.states.back();
    std::printf("highway consumer: %zu vehicles, t = %.1f s, ego x = %.6f, target x = %.6f\n",
                last.size(), episode.t.back(), last[0].x, last[1].x);
    const bool ok = last.size() == 2 && std::abs(episode.t.back() - 20.0) < 1e-9 &&
                    std::abs(last[0].x - 575.0) < 1e-6 && std::abs(last[1].x - 560.0) < 1e-6;
    std::printf("%s\n", ok ? "consumer: OK" : "consumer: FAILED (expected x = 575 and 560 m)");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: error: %s\n", e.what());
    return 1;
  }
}
