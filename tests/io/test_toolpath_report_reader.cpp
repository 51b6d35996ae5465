#include <regionmill/io/toolpath_report_reader.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <regionmill/io/input_error.h>

using namespace regionmill;
using nlohmann::json;

namespace {

/// A report as mill writes one: two ball passes with uv, cc and cl per point, the second
/// a collapsed iso curve (one point, as mill writes a pole).
json report() {
  json cl = json::array(), cc = json::array(), uv = json::array();
  for (int i = 0; i <= 4; ++i) {
    cl.push_back({0.25 * i, 0.5, 0.0, 0.0, 0.0, 1.0});
    cc.push_back({0.25 * i, 0.5, 0.0});
    uv.push_back({0.25 * i, 0.5});
  }
  return {{"format", "regionmill-toolpath"},
          {"version", 1},
          {"tools", {{"ball", {{"type", "ball"}, {"radius", 0.5}, {"number", 2}}}}},
          {"parameters", {{"scallop", 0.01}}},
          {"passes",
           {{{"surface", 0}, {"tool", "ball"}, {"uv", uv}, {"cc", cc}, {"cl", cl}},
            {{"surface", 0},
             {"tool", "ball"},
             {"uv", {{0.0, 1.0}}},
             {"cc", {{0.0, 1.0, 0.0}}},
             {"cl", {{0.0, 1.0, 0.0, 0.0, 0.0, 1.0}}}}}}};
}

InputError report_error(const std::string& text) {
  try {
    parse_toolpath_report(text, "r.json");
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError for: " << text);
  throw;
}

}  // namespace

TEST_CASE("toolpath report: what mill writes is read, one-point passes included",
          "[io][toolpath_report]") {
  json j = report();
  j["passes"][0]["cl"][2] = {0.5, 0.5, 0.0, 0.0, 0.0, 1.0 + 5e-7};  // rounding of a unit axis
  const ToolpathReport r = parse_toolpath_report(j.dump(), "r.json");
  REQUIRE(r.toolpath.passes.size() == 2);
  CHECK(r.toolpath.passes[0].cl.size() == 5);
  CHECK(r.toolpath.passes[0].cl[2].axis.norm() == Approx(1).margin(1e-15));
  CHECK(r.toolpath.passes[1].cl.size() == 1);
  REQUIRE(r.cc.size() == 2);
  CHECK(r.cc[0].size() == 5);
  CHECK(r.cc[0][4].x() == 1.0);
  CHECK(r.cc[1].size() == 1);
  // cc and uv are optional.
  j["passes"][0].erase("cc");
  j["passes"][0].erase("uv");
  const ToolpathReport bare = parse_toolpath_report(j.dump(), "r.json");
  CHECK(bare.cc[0].empty());
  CHECK(bare.toolpath.passes[0].cl.size() == 5);
}

TEST_CASE("toolpath report: malformed passes are refused with the file and the place",
          "[io][toolpath_report]") {
  struct Case {
    const char* what;
    std::function<void(json&)> edit;
    std::string place, detail;
  };
  const std::vector<Case> cases = {
      {"a string in a CL row", [](json& j) { j["passes"][0]["cl"][1][2] = "up"; },
       "passes[0].cl[1][2]", "expected a number"},
      {"a short CL row",
       [](json& j) {
         j["passes"][0]["cl"][3] = {1, 2, 3};
       },
       "passes[0].cl[3]", "expected [x, y, z, i, j, k]"},
      {"a tool axis of length 1.01",
       [](json& j) { j["passes"][0]["cl"][1] = {0.25, 0.5, 0.0, 0.0, 0.0, 1.01}; },
       "passes[0].cl[1]", "has length 1.01, not 1"},
      {"a zero tool axis", [](json& j) { j["passes"][1]["cl"][0] = {0, 1, 0, 0, 0, 0}; },
       "passes[1].cl[0]", "has length 0, not 1"},
      {"a pass without CL points", [](json& j) { j["passes"][1]["cl"] = json::array(); },
       "passes[1].cl", "expected at least one CL point"},
      {"fewer cc than cl points", [](json& j) { j["passes"][0]["cc"].erase(4); }, "passes[0].cc",
       "has 4 points, \"cl\" has 5"},
      {"more cc than cl points",
       [](json& j) {
         j["passes"][1]["cc"].push_back({0, 1, 0});
       },
       "passes[1].cc", "has 2 points, \"cl\" has 1"},
      {"a cc row of two numbers",
       [](json& j) {
         j["passes"][0]["cc"][1] = {0.25, 0.5};
       },
       "passes[0].cc[1]", "expected 3 numbers, not 2"},
      {"a null in a cc row", [](json& j) { j["passes"][0]["cc"][2][1] = nullptr; },
       "passes[0].cc[2][1]", "expected a number"},
      {"fewer uv than cl points", [](json& j) { j["passes"][0]["uv"].erase(0); }, "passes[0].uv",
       "has 4 points, \"cl\" has 5"},
      {"a uv row of three numbers",
       [](json& j) {
         j["passes"][0]["uv"][4] = {1, 0.5, 0};
       },
       "passes[0].uv[4]", "expected 2 numbers, not 3"},
  };
  for (const Case& c : cases) {
    json j = report();
    c.edit(j);
    const InputError e = report_error(j.dump());
    INFO(c.what << ": " << e.what());
    CHECK(e.file() == "r.json");
    CHECK(e.place() == c.place);
    CHECK_THAT(e.detail(), Catch::Contains(c.detail));
  }
}

TEST_CASE("toolpath report: a number beyond a double is refused at its line and column",
          "[io][toolpath_report]") {
  // JSON has no infinity; 1e999 is the way a report could carry one.
  for (const char* key : {"\"cl\"", "\"cc\""}) {
    std::string text = report().dump(1);
    const std::size_t row = text.find(key);
    REQUIRE(row != std::string::npos);
    const std::size_t at = text.find("0.25", row);  // in the second row
    REQUIRE(at != std::string::npos);
    text.replace(at, 4, "1e999");
    const InputError e = report_error(text);
    INFO(e.what());
    CHECK(e.file() == "r.json");
    const long line = 1 + static_cast<long>(std::count(text.begin(), text.begin() + at, '\n'));
    const long column = static_cast<long>(at - text.rfind('\n', at));
    CHECK(e.place() == "line " + std::to_string(line) + ", column " + std::to_string(column));
    CHECK_THAT(e.detail(), Catch::Contains("out of the range of a double: '1e999'"));
  }
}
