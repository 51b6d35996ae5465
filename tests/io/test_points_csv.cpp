#include <regionmill/io/points_csv.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <sstream>

#include <regionmill/io/input_error.h>
#include <regionmill/io/number_text.h>

using namespace regionmill;

namespace {

InputError csv_error(const std::string& text) {
  try {
    parse_points_csv(text, "p.csv");
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError for: " << text);
  throw;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string f;
  while (std::getline(in, f, sep)) out.push_back(f);
  return out;
}

}  // namespace

TEST_CASE("points CSV: columns by header name, comments, blanks", "[io][csv]") {
  const std::vector<ParamPoint> p = parse_points_csv(
      "# classify these\n"
      "\n"
      " V , id,Surface ,u\r\n"
      "0.25, a, 1, 0.75\r\n"
      "   # an indented comment\n"
      "\n"
      "1,b,0,0\n"
      "0.5,c,+2,-1e-3",  // no final newline
      "p.csv");
  REQUIRE(p.size() == 3);
  CHECK(p[0].surface == 1);
  CHECK(p[0].u == 0.75);
  CHECK(p[0].v == 0.25);
  CHECK(p[0].line == 4);
  CHECK(p[1].surface == 0);
  CHECK(p[1].u == 0.0);
  CHECK(p[1].v == 1.0);
  CHECK(p[1].line == 7);
  CHECK(p[2].surface == 2);
  CHECK(p[2].u == -1e-3);
  CHECK(p[2].line == 8);
}

TEST_CASE("points CSV: a header alone is an empty list", "[io][csv]") {
  CHECK(parse_points_csv("surface,u,v\n", "p.csv").empty());
}

TEST_CASE("points CSV: errors name the line", "[io][csv]") {
  struct Case {
    std::string text, place, detail;
  };
  const std::vector<Case> cases = {
      {"", "line 1", "no header row"},
      {"# only comments\n\n", "line 2", "no header row"},
      {"surface,u\n0,1\n", "line 1", "no column 'v'"},
      {"# c\nsurface,u,v,U\n", "line 2", "names column 'u' twice (fields 2 and 4)"},
      {"surface,u,v\n0,0.5,0.5\n0,0.5\n", "line 3",
       "expected 3 fields as in the header (line 1), found 2"},
      {"surface,u,v\n0,0.5,0.5,9\n", "line 2", "found 4"},
      {"surface,u,v\n\n\nx,0.5,0.5\n", "line 4", "column 'surface': expected a surface index"},
      {"surface,u,v\n-1,0.5,0.5\n", "line 2", "found '-1'"},
      {"surface,u,v\n1.0,0.5,0.5\n", "line 2", "found '1.0'"},
      {"surface,u,v\n3000000000,0.5,0.5\n", "line 2", "column 'surface'"},
      {"surface,u,v\n0,,0.5\n", "line 2", "column 'u': expected a number, found ''"},
      {"surface,u,v\n0,0.5,\"0.5\"\n", "line 2", "column 'v': expected a number"},
      {"surface,u,v\n0,0.5,nan\n", "line 2", "column 'v': number is not finite"},
      {"surface,u,v\n0,1e400,0\n", "line 2", "column 'u': number is not finite"},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    const InputError e = csv_error(c.text);
    CHECK(e.file() == "p.csv");
    CHECK(e.place() == c.place);
    CHECK_THAT(e.detail(), Catch::Contains(c.detail));
  }
}

TEST_CASE("classified CSV: header, shortest round-trip numbers, nan", "[io][csv]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<ClassifiedPoint> rows = {
      {0, 0.1, 0.5, Vec3(1.0 / 3.0, -0.0, 2.5e-8), 1.0, "convex", "interval"},
      {3, 0.0, 1.0, Vec3(0, 0, 1), nan, "degenerate", "exact"},
  };
  const std::string csv = write_classified_csv(rows);
  const std::vector<std::string> lines = split(csv, '\n');
  REQUIRE(lines.size() == 3);
  CHECK(lines[0] == "surface,u,v,x,y,z,K,label,certificate");
  CHECK(lines[0] == kClassifiedCsvHeader);
  CHECK(lines[1] == "0,0.1,0.5,0.3333333333333333,-0,2.5e-08,1,convex,interval");
  CHECK(lines[2] == "3,0,1,0,0,1,nan,degenerate,exact");
  CHECK(csv.back() == '\n');
  // Every double reads back exactly.
  const std::vector<std::string> f = split(lines[1], ',');
  REQUIRE(f.size() == 9);
  CHECK(parse_double(f[3]).value == 1.0 / 3.0);
  CHECK(parse_double(f[1]).value == 0.1);
  CHECK(write_classified_csv({}) == std::string(kClassifiedCsvHeader) + "\n");
}
