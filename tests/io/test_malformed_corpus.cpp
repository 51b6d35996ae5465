// Every file of the malformed corpus is rejected with an InputError at the
// place the manifest names.
#include <catch2/catch.hpp>
#include <set>

#include <regionmill/io/input_error.h>
#include <regionmill/io/points_csv.h>
#include <regionmill/io/surface_reader.h>
#include "malformed_corpus.h"

using namespace regionmill;

TEST_CASE("malformed corpus: each input fails with the right file, place and detail",
          "[io][malformed]") {
  const std::vector<test::MalformedCase> cases = test::malformed_corpus();
  std::set<std::string> kinds;
  for (const test::MalformedCase& c : cases) {
    kinds.insert(c.kind);
    if (c.kind == "classify") {
      // These are valid CSV; only the model makes them wrong (tests/apps).
      CHECK_NOTHROW(read_points_csv(c.file));
      continue;
    }
    INFO("file " << c.file);
    try {
      if (c.kind == "model")
        read_model(c.file);
      else if (c.kind == "points")
        read_points_csv(c.file);
      else
        FAIL("unknown kind " << c.kind);
      FAIL("no InputError");
    } catch (const InputError& e) {
      CHECK(e.file() == c.file);
      CHECK(e.place() == c.place);
      CHECK_THAT(e.detail(), Catch::Contains(c.detail));
      CHECK(std::string(e.what()) == c.file + ": " + c.place + ": " + e.detail());
    }
  }
  // The brief's minimum corpus is there.
  CHECK(cases.size() >= 25);
  CHECK(kinds == std::set<std::string>{"model", "points", "classify"});
}
