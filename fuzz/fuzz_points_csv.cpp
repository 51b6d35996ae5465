// libFuzzer target: points CSV text -> parse_points_csv; bad input must end in
// InputError, and every row that parses must carry finite u, v and its line.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <regionmill/io/input_error.h>
#include <regionmill/io/points_csv.h>
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace regionmill;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_only<InputError>([&] {
    for (const ParamPoint& p : parse_points_csv(text, "fuzz.csv"))
      if (!std::isfinite(p.u) || !std::isfinite(p.v) || p.surface < 0 || p.line < 1)
        fuzz::finding("parse_points_csv returned an invalid row");
  });
  return 0;
}
