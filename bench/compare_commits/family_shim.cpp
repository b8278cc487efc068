// One side of bench/compare_commits: the 29 n = 4 systems of measure_generic's family, predicted
// by the lpvbox this file is compiled against (two builds are loaded into one process).
#include <chrono>
#include <lpvbox/prediction.hpp>
#include <lpvbox/validation/random_systems.hpp>
#include <vector>
namespace {
std::vector<lpvbox::LpvSystem> systems;
std::vector<lpvbox::PredictionCache> caches;
lpvbox::PredictionOptions options;
bool use_cache = true;
double sink = 0.0;
}  // namespace
extern "C" int shim_setup(int family, int cached, int single) {
  namespace v = lpvbox::validation;
  for (int s = 0; s < 200; ++s) {
    if (s % 7 != 2) continue;
    if (family >= 0 && s % 3 != family) continue;
    // validation::generic_system, spelled out: this file is compiled against the base commit
    // too, which may predate it.
    v::RandomSystemSpec spec;
    spec.family = static_cast<v::SystemFamily>(s % 3);
    spec.form = static_cast<lpvbox::DynamicsForm>((s / 3) % 3);
    spec.dimension = 2 + (s % 7);
    spec.time_varying_input = (s / 9) % 2 == 1;
    lpvbox::LpvSystem system = v::random_system(spec, 23000 + static_cast<std::uint64_t>(s));
    system.horizon = 3.0;
    systems.push_back(system);
  }
  use_cache = cached != 0;
  if (single) options.coordinates = lpvbox::Coordinates::single;
  caches.resize(systems.size());
  for (std::size_t i = 0; i < systems.size(); ++i)
    sink += lpvbox::predict(systems[i], options, caches[i]).upper(0, 0);
  return static_cast<int>(systems.size());
}
extern "C" double shim_pass() {
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < systems.size(); ++i) {
    if (use_cache)
      sink += lpvbox::predict(systems[i], options, caches[i]).upper(0, 0);
    else
      sink += lpvbox::predict(systems[i], options).upper(0, 0);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
extern "C" double shim_sink() { return sink; }
