// format_double / append_double: the shortest text that reads back, no locale, no "-nan".
#include <catch2/catch.hpp>

#include <charconv>
#include <cstring>
#include <limits>
#include <string>

#include <regionmill/kernel/number_text.h>

using namespace regionmill;

TEST_CASE("format_double: shortest round-trip text", "[kernel][number]") {
  for (double x : {0.1, 1.0 / 3.0, -2.5e-300, 1e300, 5e-324, -0.0, 123456789.0}) {
    const std::string s = format_double(x);
    double back = 0;
    const std::from_chars_result r = std::from_chars(s.data(), s.data() + s.size(), back);
    REQUIRE(r.ptr == s.data() + s.size());
    CHECK(std::memcmp(&back, &x, sizeof x) == 0);
  }
  CHECK(format_double(0.1) == "0.1");
  CHECK(format_double(1.0 / 3.0) == "0.3333333333333333");
  CHECK(format_double(1.0) == "1");
  CHECK(format_double(std::numeric_limits<double>::quiet_NaN()) == "nan");
  CHECK(format_double(-std::numeric_limits<double>::quiet_NaN()) == "nan");
  CHECK(format_double(std::numeric_limits<double>::infinity()) == "inf");
  CHECK(format_double(-std::numeric_limits<double>::infinity()) == "-inf");
}

TEST_CASE("append_double: appends what format_double returns", "[kernel][number]") {
  std::string s = "x=";
  append_double(s, -1.25);
  append_double(s, std::numeric_limits<double>::quiet_NaN());
  CHECK(s == "x=-1.25nan");
}
