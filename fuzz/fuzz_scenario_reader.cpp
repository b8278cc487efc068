// libFuzzer target for the highway scenario reader: every input either parses or throws
// InputError. Any other exception, a crash or a sanitizer report is a finding. A scenario that
// parses is also expanded into its vehicles (build_traffic: the random draws, lanes, cursors).

#include <cstddef>
#include <cstdint>
#include <lpvbox/errors.hpp>
#include <lpvbox/highway/traffic/scenario.hpp>
#include <lpvbox/highway/episode/simulation.hpp>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const lpvbox::highway::Scenario scenario =
        lpvbox::highway::parse_scenario(text, "fuzz.json");
    static_cast<void>(lpvbox::highway::build_traffic(scenario));
  } catch (const lpvbox::InputError&) {
    // Malformed scenarios are expected; anything else propagates and aborts the run.
  }
  return 0;
}
