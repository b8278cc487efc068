// End-to-end libFuzzer target (issue 24): bytes -> model (the model reader) -> predict over a
// short horizon (novel and naive, both integrators) and certify. Every run either refuses the
// model (InputError, exit 2) or reports a numerical failure (NumericalError, exit 3), or returns
// ordered, finite bounds. Any other exception, a returned box with lower > upper or a NaN, a
// crash or a sanitizer report is a finding.
//
// Models are capped to keep each input fast: n <= 4 states, at most 50 steps (the horizon is
// clipped to 50 dt), at most 8 vertices.

#include <lpvbox/certificate/theorem1_certificate.hpp>
#include <lpvbox/errors.hpp>
#include <lpvbox/io/model_reader.hpp>
#include <lpvbox/prediction.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace {

constexpr Eigen::Index max_states = 4;
constexpr double max_steps = 50.0;
constexpr std::size_t max_vertices = 8;

[[noreturn]] void finding(const char* what, const lpvbox::PredictionOptions& options) {
  std::fprintf(stderr, "fuzz_predict finding: %s (method %s, integrator %s)\n", what,
               std::string(lpvbox::to_string(options.method)).c_str(),
               std::string(lpvbox::to_string(options.integrator)).c_str());
  std::abort();
}

template <typename Series>
bool ordered(const Series& lower, const Series& upper) {
  // NaN compares false: a NaN bound is not ordered.
  return lower.rows() == upper.rows() && lower.cols() == upper.cols() &&
         (lower.array() <= upper.array()).all() && !lower.hasNaN() && !upper.hasNaN();
}

void check(const lpvbox::Prediction& p, const lpvbox::PredictionOptions& options) {
  if (!ordered(p.lower, p.upper)) finding("a box with lower > upper or NaN", options);
  if (!p.lower.allFinite() || !p.upper.allFinite()) finding("a non-finite bound", options);
  if (p.tube_lower && !ordered(*p.tube_lower, *p.tube_upper)) {
    finding("a tube row with lower > upper or NaN", options);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::optional<lpvbox::LpvSystem> system;
  try {
    system.emplace(lpvbox::io::parse_model(text, "fuzz.json"));
  } catch (const lpvbox::InputError&) {
    return 0;  // malformed models are the model reader fuzzer's business
  }
  if (system->state_dimension() > max_states ||
      system->dynamics().vertices().size() > max_vertices) {
    return 0;
  }
  const double horizon = std::min(system->horizon, max_steps * system->dt);

  for (const lpvbox::Method method : {lpvbox::Method::novel, lpvbox::Method::naive}) {
    for (const lpvbox::IntegratorKind integrator :
         {lpvbox::IntegratorKind::guaranteed, lpvbox::IntegratorKind::euler}) {
      lpvbox::PredictionOptions options;
      options.method = method;
      options.integrator = integrator;
      options.horizon = horizon;
      try {
        check(lpvbox::predict(*system, options), options);
      } catch (const lpvbox::InputError&) {
      } catch (const lpvbox::NumericalError&) {
      }
      // Anything else (InternalError included) propagates: libFuzzer reports it.
    }
  }
  try {
    static_cast<void>(lpvbox::certify(*system));
  } catch (const lpvbox::InputError&) {
  } catch (const lpvbox::NumericalError&) {
  }
  return 0;
}
