// libFuzzer target: surface JSON text -> parse_surface_json. Bad input must end
// in InputError; a model that parses must survive a write/read round trip
// unchanged (the writer's promise), so the writer is exercised on odd models too.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <regionmill/io/input_error.h>
#include <regionmill/io/surface_json.h>
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace regionmill;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_only<InputError>([&] {
    const Model m = parse_surface_json(text, "fuzz.json");
    const std::string once = write_surface_json(m);
    std::string twice;
    try {
      twice = write_surface_json(parse_surface_json(once, "roundtrip.json"));
    } catch (const InputError& e) {
      fuzz::finding(e.what());  // the writer's output must always read back
    }
    if (once != twice) fuzz::finding("write/read round trip changed the model");
  });
  return 0;
}
