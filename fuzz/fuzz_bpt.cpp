// libFuzzer target: .bpt text -> parse_bpt; bad input must end in InputError.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <regionmill/io/bpt_reader.h>
#include <regionmill/io/input_error.h>
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace regionmill;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_only<InputError>([&] {
    const Model m = parse_bpt(text, "fuzz.bpt");
    if (m.surfaces.empty()) fuzz::finding("parse_bpt returned no patches");
  });
  return 0;
}
