#include <regionmill/io/input_error.h>

#include <catch2/catch.hpp>

using namespace regionmill;

TEST_CASE("InputError: what() is FILE: PLACE: DETAIL", "[io]") {
  const InputError e("a.json", "surfaces[2].knots_u[5]", "knots decrease");
  CHECK(std::string(e.what()) == "a.json: surfaces[2].knots_u[5]: knots decrease");
  CHECK(e.file() == "a.json");
  CHECK(e.place() == "surfaces[2].knots_u[5]");
  CHECK(e.detail() == "knots decrease");
}

TEST_CASE("InputError: an empty place (whole-file problems) is left out", "[io]") {
  const InputError e("missing.bpt", "", "cannot open: No such file or directory");
  CHECK(std::string(e.what()) == "missing.bpt: cannot open: No such file or directory");
}

TEST_CASE("InputError: place helpers", "[io]") {
  CHECK(line_place(12) == "line 12");
  CHECK(line_column_place(3, 7) == "line 3, column 7");
}
