// `classify FILE --faces LIST --out DIR`: the region map of the selected faces only,
// every surface index written being the face's index in the file.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "cli_runner.h"

using namespace regionmill::test;
using nlohmann::json;

namespace {

const std::string kHammer = REGIONMILL_OCCT_DATA "/iges/hammer.iges";
const std::string kTeapot = REGIONMILL_SOURCE_DIR "/data/teapot.bpt";

json classify(const std::vector<std::string>& extra, const std::string& dir) {
  std::vector<std::string> args = {"classify"};
  args.insert(args.end(), extra.begin(), extra.end());
  args.insert(args.end(), {"--out", dir, "--quiet"});
  const CliResult r = run_cli(args);
  INFO(r.err);
  REQUIRE(r.status == 0);
  for (const char* f : {"classification.json", "regions.svg", "parabolic.obj"})
    CHECK(std::filesystem::exists(dir + "/" + f));
  return json::parse(slurp(dir + "/classification.json"));
}

/// The whole file's per-surface entry of file index k.
const json& entry(const json& whole, std::size_t k) {
  for (const json& s : whole["surfaces"])
    if (s["index"].get<std::size_t>() == k) return s;
  FAIL("no surface " << k << " in the whole file's classification");
  return whole;
}

/// The selection's classification.json against the whole file's: per selected face the
/// same areas (the region map is computed patch by patch), all indices file indices.
void check_selection(const json& whole, const json& sel, const std::vector<std::size_t>& faces) {
  REQUIRE(sel["surfaces"].size() == faces.size());
  const std::set<long> chosen(faces.begin(), faces.end());
  double total = 0;
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const json& s = sel["surfaces"][i];
    const json& w = entry(whole, faces[i]);
    INFO("face " << faces[i]);
    CHECK(s["index"].get<std::size_t>() == faces[i]);
    CHECK(s["name"] == w["name"]);
    for (const char* l : {"convex", "concave", "saddle", "developable", "flat", "undecided"}) {
      const double a = s["regions"][l]["area"].get<double>(),
                   b = w["regions"][l]["area"].get<double>();
      INFO(l << ": " << a << " vs " << b);
      CHECK(std::fabs(a - b) <= 1e-12 * std::fabs(b));
    }
    const double t = s["regions"]["total_area"].get<double>();
    CHECK(t > 0);
    CHECK(std::fabs(t - w["regions"]["total_area"].get<double>()) <= 1e-12 * t);
    total += t;
  }
  // The model's totals are the selected faces' only.
  CHECK(sel["regions"]["total_area"].get<double>() == Approx(total).epsilon(1e-12));
  CHECK(sel["regions"]["total_area"].get<double>() < whole["regions"]["total_area"].get<double>());
  for (const json& c : sel["parabolic_curves"]) {
    CHECK(chosen.count(c["surface"].get<long>()) == 1);
    for (const json& v : c["vertex_surface"]) CHECK(chosen.count(v.get<long>()) == 1);
  }
  for (const json& p : sel["singular_points"]) CHECK(chosen.count(p["surface"].get<long>()) == 1);
}

}  // namespace

TEST_CASE("cli classify --faces: an IGES part's selected faces keep their areas and indices",
          "[apps][classify][cad][faces]") {
  // The reference is the region map of most of the part's 45 faces, not of all: the whole
  // hammer takes minutes (faces 20, 30, 38, 43 alone take > 5 s each at the default
  // tolerance), and faces such as 0 stop the region map with an internal error (a seam
  // point evaluated just outside the domain in region_map's discontinuities()).
  const std::string most = "2,4,5,7,9-11,13,15-19,21-29,31-34,36,37,40,41,44";
  const json whole = classify({kHammer, "--faces", most}, scratch().file("faces-hammer-most"));
  REQUIRE(whole["surfaces"].size() == 31);
  // Face 5 (saddle) and face 17 (convex) have parabolic curves along patch edges; given
  // out of order, they are written in file order and the list as given.
  const std::vector<std::size_t> pick = {5, 17};
  const std::string list = "17,5";
  const std::string dir = scratch().file("faces-hammer-sel");
  const json sel = classify({kHammer, "--faces", list}, dir);
  CHECK(sel["faces"] == list);
  CHECK(sel["file"] == kHammer);
  check_selection(whole, sel, pick);
  CHECK(entry(sel, 5)["regions"]["saddle"]["area"].get<double>() > 0);
  CHECK(entry(sel, 17)["regions"]["convex"]["area"].get<double>() > 0);
  // Curves on both faces, numbered by file index.
  std::set<long> on;
  for (const json& c : sel["parabolic_curves"]) on.insert(c["surface"].get<long>());
  CHECK(on == std::set<long>{5, 17});
  // regions.svg labels its panels with the file indices.
  const std::string svg = slurp(dir + "/regions.svg");
  for (std::size_t k : pick) {
    const std::string name = entry(whole, k)["name"].get<std::string>();
    CHECK(svg.find(">" + std::to_string(k) + ": " + name + "<") != std::string::npos);
  }
  CHECK(svg.find(">0: ") == std::string::npos);
  CHECK(svg.find(">1: ") == std::string::npos);
  // The summary names the selection.
  const CliResult s = run_cli({"classify", kHammer, "--faces", list, "--quiet"});
  REQUIRE(s.status == 0);
  CHECK_THAT(s.out, Catch::Contains(kHammer + ": 2 surfaces (faces " + list + " of 45)"));
}

TEST_CASE("cli classify --faces: the teapot's patches, and the report's indices",
          "[apps][classify][faces][report]") {
  const json whole = classify({kTeapot, "--flip-normals"}, scratch().file("faces-teapot-all"));
  REQUIRE(whole["surfaces"].size() == 32);
  const std::string dir = scratch().file("faces-teapot-sel");
  const json sel = classify({kTeapot, "--flip-normals", "--faces", "4-5,31", "--report"}, dir);
  check_selection(whole, sel, {4, 5, 31});
  // Patches 4 and 5 of the body share an edge: their curves are chained across it with
  // the file indices of both.
  std::set<long> on;
  for (const json& c : sel["parabolic_curves"])
    for (const json& v : c["vertex_surface"]) on.insert(v.get<long>());
  CHECK_FALSE(on.empty());
  // The report made with it: the same document, the model table's file indices.
  const std::string html = slurp(dir + "/report.html");
  const std::string key = "<script type=\"application/json\" id=\"model-json\"";
  const std::size_t a = html.find(key);
  REQUIRE(a != std::string::npos);
  const std::size_t b = html.find('>', a) + 1, e = html.find("</script>", b);
  const json model = json::parse(html.substr(b, e - b));
  CHECK(model["faces"] == json::array({4, 5, 31}));
  CHECK(model["file_surfaces"] == 32);
  CHECK(html.find("data-field=\"classification.json:surfaces.2.index\" data-value=\"31\"") !=
        std::string::npos);
}

TEST_CASE("cli classify --faces: faces the file does not have exit 2 naming the file",
          "[apps][classify][cad][faces][malformed]") {
  const std::string dir = scratch().file("faces-bad");
  const CliResult all = run_cli({"info", kHammer});
  REQUIRE(all.status == 0);
  const std::size_t n = json::parse(all.out)["surfaces"].size();
  const std::string past = std::to_string(n);
  for (const std::string& list : {"0," + past, "1-" + past}) {
    INFO(list);
    const CliResult r = run_cli({"classify", kHammer, "--faces", list, "--out", dir});
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK_THAT(r.err, Catch::Contains(kHammer));
    CHECK_THAT(r.err, Catch::Contains("face " + past + " does not exist"));
    CHECK_FALSE(std::filesystem::exists(dir + "/classification.json"));
  }
  // A bad list is a usage error before the file is read; --report needs --out.
  CliResult r = run_cli({"classify", kHammer, "--faces", "3-1", "--out", dir});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("range '3-1' runs backwards"));
  r = run_cli({"classify", kTeapot, "--report"});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--report needs --out"));
  CHECK_FALSE(std::filesystem::exists(dir));
}

TEST_CASE("cli mill --faces: toolpath.svg draws the passes in their faces' panels",
          "[apps][mill][faces]") {
  const std::string dir = scratch().file("faces-mill");
  const CliResult r = run_cli({"mill", kTeapot, "--flip-normals", "--tool-radius", "0.16",
                               "--scallop", "0.008", "--faces", "5,9", "--out", dir, "--quiet"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const json report = json::parse(slurp(dir + "/report.json"));
  const std::size_t passes = report["passes"].size();
  REQUIRE(passes > 0);
  for (const json& p : report["passes"]) CHECK((p["surface"] == 5 || p["surface"] == 9));
  // Panels are keyed like the passes (file indices): every pass is drawn.
  const std::string svg = slurp(dir + "/toolpath.svg");
  std::size_t drawn = 0;
  for (std::size_t p = svg.find("<polyline"); p != std::string::npos;
       p = svg.find("<polyline", p + 1))
    ++drawn;
  CHECK(drawn == passes);
  CHECK(svg.find(">5: patch 5<") != std::string::npos);
  CHECK(svg.find(">9: patch 9<") != std::string::npos);
}
