#include <regionmill/io/number_text.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

using namespace regionmill;

TEST_CASE("parse_double: whole token or nothing", "[io][number]") {
  CHECK(parse_double("1.5").status == NumberStatus::Ok);
  CHECK(parse_double("1.5").value == 1.5);
  CHECK(parse_double("+2").value == 2.0);
  CHECK(parse_double("-3e-2").value == -3e-2);
  CHECK(parse_double("1.5x").status == NumberStatus::NotANumber);
  CHECK(parse_double("").status == NumberStatus::NotANumber);
  CHECK(parse_double("+").status == NumberStatus::NotANumber);
  CHECK(parse_double("+-1").status == NumberStatus::NotANumber);
  CHECK(parse_double(" 1").status == NumberStatus::NotANumber);
  CHECK(parse_double("0x10").status == NumberStatus::NotANumber);
  CHECK(parse_double("nan").status == NumberStatus::NotFinite);
  CHECK(parse_double("-inf").status == NumberStatus::NotFinite);
  CHECK(parse_double("1e999").status == NumberStatus::NotFinite);
}

TEST_CASE("parse_integer: decimal integers only", "[io][number]") {
  CHECK(parse_integer("42").value == 42);
  CHECK(parse_integer("-7").value == -7);
  CHECK(parse_integer("+3").value == 3);
  CHECK(parse_integer("3.0").status == NumberStatus::NotANumber);
  CHECK(parse_integer("1e3").status == NumberStatus::NotANumber);
  CHECK(parse_integer("99999999999999999999").status == NumberStatus::NotFinite);
}

TEST_CASE("format_double (the kernel's, through io's header) reads back with parse_double",
          "[io][number]") {
  for (double x : {0.1, 1.0 / 3.0, -2.5e-300, 1e300, 5e-324, -0.0, 123456789.0}) {
    const std::string s = format_double(x);
    const ParsedDouble back = parse_double(s);
    REQUIRE(back.status == NumberStatus::Ok);
    CHECK(std::memcmp(&back.value, &x, sizeof x) == 0);
  }
}

TEST_CASE("trim", "[io][number]") {
  CHECK(trim("  a b\t\r\n") == "a b");
  CHECK(trim(" \t ").empty());
}
