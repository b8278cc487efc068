/// @file
/// Measurement for issue 24: 10 000 random valid models of 1-4 states whose entries mix ordinary
/// values, zeros and extreme magnitudes (1e-300 ... 1e300), read by the model reader, then
/// predict (novel and naive, guaranteed and euler) and certify on each. Prints the count of each
/// outcome per run; the target is 0 inverted boxes and 0 internal errors (and 0 other
/// exceptions). Not a Google Benchmark program and not run in CI.
///
/// Usage: measure_extreme_models [MODELS [SEED]]   (defaults 10000 and 24; exit 1 on a bug,
/// with the first model of each kind of bug printed).

#include "../tests/support/extreme_models.hpp"

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

int main(int argc, char** argv) {
  namespace t = lpvbox::testing;
  const long models = argc > 1 ? std::atol(argv[1]) : 10000;
  const auto seed = static_cast<std::uint64_t>(argc > 2 ? std::atoll(argv[2]) : 24);
  t::ExtremeModelGenerator generator(seed);
  std::array<std::array<long, t::outcome_count>, t::runs_per_model> counts{};
  long refused = 0, bugs = 0;
  std::array<bool, t::outcome_count> shown{};
  const auto start = std::chrono::steady_clock::now();
  for (long model = 0; model < models; ++model) {
    const std::string text = generator.next();
    std::optional<lpvbox::LpvSystem> system;
    try {
      system.emplace(lpvbox::io::parse_model(text, "measure.json"));
    } catch (const lpvbox::InputError&) {
      ++refused;
      continue;
    }
    for (int run = 0; run < t::runs_per_model; ++run) {
      std::string message;
      const t::Outcome outcome = t::run_model(*system, run, &message);
      ++counts[static_cast<std::size_t>(run)][static_cast<std::size_t>(outcome)];
      if (t::is_bug(outcome)) {
        ++bugs;
        if (!shown[static_cast<std::size_t>(outcome)]) {
          shown[static_cast<std::size_t>(outcome)] = true;
          std::printf("BUG (%s, %s): %s\n  model: %s\n", t::to_string(outcome), t::run_name(run),
                      message.c_str(), text.c_str());
        }
      }
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "%ld random extreme models (seed %llu): %ld refused by the model reader, %ld run "
      "(%.1f s)\n\n",
      models, static_cast<unsigned long long>(seed), refused, models - refused, seconds);
  std::printf("%-18s", "run");
  for (int o = 0; o < t::outcome_count; ++o)
    std::printf(" | %s", t::to_string(static_cast<t::Outcome>(o)));
  std::printf("\n");
  for (int run = 0; run < t::runs_per_model; ++run) {
    std::printf("%-18s", t::run_name(run));
    for (int o = 0; o < t::outcome_count; ++o) {
      std::printf(" | %*ld",
                  static_cast<int>(std::string(t::to_string(static_cast<t::Outcome>(o))).size()),
                  counts[static_cast<std::size_t>(run)][static_cast<std::size_t>(o)]);
    }
    std::printf("\n");
  }
  std::printf("\nbugs (inverted or non-finite bounds, internal errors, other exceptions): %ld\n",
              bugs);
  return bugs == 0 ? 0 : 1;
}
