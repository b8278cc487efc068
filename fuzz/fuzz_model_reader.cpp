// libFuzzer target for the model reader: every input either parses or throws InputError.
// Any other exception, a crash or a sanitizer report is a finding.

#include <cstddef>
#include <cstdint>
#include <lpvbox/errors.hpp>
#include <lpvbox/io/model_reader.hpp>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    static_cast<void>(lpvbox::io::parse_model(text, "fuzz.json"));
  } catch (const lpvbox::InputError&) {
    // Malformed models are expected; anything else propagates and aborts the run.
  }
  return 0;
}
