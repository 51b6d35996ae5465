// `regionmill report` end to end: the teapot report is one self-contained file whose
// numbers (visible tables and embedded JSON) are those of `classify --out`; with a tool,
// those of `mill --out`; bad input exits 2 and leaves no report.html. `classify --report`
// and `mill --report` write report.html next to their outputs from the same documents.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

using namespace regionmill::test;
using nlohmann::json;

namespace {

const std::string kTeapot = REGIONMILL_SOURCE_DIR "/data/teapot.bpt";

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

json embedded(const std::string& html, const std::string& id) {
  const std::size_t a = html.find("<script type=\"application/json\" id=\"" + id + "\"");
  REQUIRE(a != std::string::npos);
  const std::size_t b = html.find('>', a) + 1, e = html.find("</script>", b);
  REQUIRE(e != std::string::npos);
  return json::parse(html.substr(b, e - b));
}

/// (data-value, shown text) of the table cell for "DOC:FIELD".
std::pair<std::string, std::string> cell(const std::string& html, const std::string& field) {
  const std::string key = "data-field=\"" + field + "\" data-value=\"";
  const std::size_t a = html.find(key);
  INFO(field);
  REQUIRE(a != std::string::npos);
  const std::size_t v = a + key.size(), ve = html.find('"', v);
  const std::size_t t = html.find('>', ve) + 1, te = html.find("</td>", t);
  return {html.substr(v, ve - v), html.substr(t, te - t)};
}

double pointer(const json& j, std::string dotted) {
  for (char& c : dotted)
    if (c == '.') c = '/';
  return j.at(json::json_pointer("/" + dotted)).get<double>();
}

/// Shown and exact value of the cell equal the document's field.
void check_field(const std::string& html, const json& doc, const std::string& doc_name,
                 const std::string& field) {
  INFO(doc_name << ":" << field);
  const double want = pointer(doc, field);
  const auto [exact, text] = cell(html, doc_name + ":" + field);
  CHECK(std::strtod(exact.c_str(), nullptr) == want);
  CHECK(std::strtod(text.c_str(), nullptr) == Approx(want).epsilon(1e-5).margin(1e-12));
}

/// Every <svg ...> is closed by a </svg> after it, none nested, and the count is right.
void check_svgs(const std::string& html, std::size_t expected) {
  CHECK(count(html, "<svg") == expected);
  CHECK(count(html, "</svg>") == expected);
  std::size_t p = 0;
  for (std::size_t k = 0; k < expected; ++k) {
    const std::size_t open = html.find("<svg", p);
    REQUIRE(open != std::string::npos);
    const std::size_t close = html.find("</svg>", open);
    REQUIRE(close != std::string::npos);
    const std::size_t next = html.find("<svg", open + 4);
    CHECK((next == std::string::npos || next > close));
    p = close;
  }
}

void check_no_network(const std::string& html) {
  CHECK(html.find("http://") == std::string::npos);
  CHECK(html.find("https://") == std::string::npos);
  CHECK(html.find("src=") == std::string::npos);
  CHECK(html.find("<link") == std::string::npos);
  // url() only for the page's own fragments (the toolpath's clip paths).
  for (std::size_t p = html.find("url("); p != std::string::npos; p = html.find("url(", p + 1))
    CHECK(html[p + 4] == '#');
  for (std::size_t p = html.find("href=\""); p != std::string::npos;
       p = html.find("href=\"", p + 1))
    CHECK(html[p + 6] == '#');
  // Only JSON script blocks, never executable ones.
  CHECK(count(html, "<script") == count(html, "<script type=\"application/json\""));
}

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> v;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    v.push_back(e.path().filename().string());
  return v;
}

}  // namespace

TEST_CASE("cli report: the teapot report is one file with classify's numbers", "[apps][report]") {
  const std::string dir = scratch().file("report-teapot"), cdir = scratch().file("report-classify");
  const CliResult r = run_cli({"report", kTeapot, "--flip-normals", "--out", dir, "--quiet"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("report.html") != std::string::npos);
  CHECK(files_in(dir) == std::vector<std::string>{"report.html"});
  const CliResult c = run_cli({"classify", kTeapot, "--flip-normals", "--out", cdir, "--quiet"});
  REQUIRE(c.status == 0);
  const std::string html = slurp(dir + "/report.html");
  const json want = json::parse(slurp(cdir + "/classification.json"));
  const json got = embedded(html, "classification-json");

  // The embedded document is classify's, up to the timing.
  json a = got, b = want;
  a.erase("timing");
  b.erase("timing");
  CHECK(a == b);
  // The visible tables equal classify's classification.json.
  REQUIRE(pointer(want, "regions.convex.area") > 1);
  for (const char* f :
       {"regions.convex.area", "regions.convex.fraction", "regions.concave.area",
        "regions.saddle.area", "regions.saddle.fraction", "regions.undecided.area",
        "regions.total_area", "certificates.cells", "certificates.interval", "certificates.exact",
        "certificates.undecided", "certificates.undecided_area", "certificates.exact_skipped",
        "certificates.nodes_skipped", "tolerance"})
    check_field(html, want, "classification.json", f);
  // The teapot at the default tolerance needs no more work than the budgets allow.
  CHECK(want["certificates"]["exact_skipped"].get<long>() == 0);
  CHECK(want["certificates"]["nodes_skipped"].get<long>() == 0);
  const std::size_t curves = want["parabolic_curves"].size();
  CHECK(curves > 3);
  CHECK(cell(html, "classification.json:count parabolic_curves[]").first == std::to_string(curves));
  double length = 0;
  for (const json& cv : want["parabolic_curves"]) length += cv["length"].get<double>();
  CHECK(std::strtod(cell(html, "classification.json:sum parabolic_curves[].length").first.c_str(),
                    nullptr) == Approx(length).epsilon(1e-12));
  CHECK(cell(html, "classification.json:singular_points.length").first ==
        std::to_string(want["singular_points"].size()));
  // Model: the teapot is 32 bicubic patches.
  const json model = embedded(html, "model-json");
  CHECK(model["surfaces"].size() == 32);
  CHECK(model["flip_normals"] == true);
  CHECK(html.find("3 × 3: 32") != std::string::npos);
  // Mesh of the 3-D views: coarse, and its curves near the symbolic ones.
  const json mesh = embedded(html, "mesh-json");
  CHECK(mesh["faces"].get<long>() > 500);
  CHECK(mesh["faces"].get<long>() <= 30000);
  check_field(html, mesh, "mesh.json", "faces");
  check_field(html, mesh, "mesh.json", "cross_check.parabolic_hausdorff.mesh_to_symbolic");
  CHECK(html.find("id=\"toolpath\"") == std::string::npos);
  // ... and it says so.
  CHECK(html.find("id=\"no-toolpath\"") != std::string::npos);
  CHECK(html.find("id=\"no-3d-views\"") == std::string::npos);
  // Pictures: region map and 3-D view, inline and balanced; nothing from the network.
  check_svgs(html, 2);
  CHECK(count(html, "<polygon") > 1000);
  check_no_network(html);
  CHECK(html.find("What certified means here") != std::string::npos);
}

TEST_CASE("cli report: with a tool, the toolpath tables are mill's report.json", "[apps][report]") {
  const std::string surface = scratch().write("report-monge.json", monge_json());
  const std::string dir = scratch().file("report-mill"), mdir = scratch().file("report-mill-ref");
  const std::vector<std::string> tool = {"--tool-radius", "0.1", "--scallop", "0.01"};
  std::vector<std::string> args = {"report", surface, "--out", dir, "--quiet"};
  args.insert(args.end(), tool.begin(), tool.end());
  const CliResult r = run_cli(args);
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(files_in(dir) == std::vector<std::string>{"report.html"});
  args = {"mill", surface, "--out", mdir, "--quiet"};
  args.insert(args.end(), tool.begin(), tool.end());
  REQUIRE(run_cli(args).status == 0);
  const json want = json::parse(slurp(mdir + "/report.json"));
  const std::string html = slurp(dir + "/report.html");
  json got = embedded(html, "toolpath-json");
  CHECK(got["passes"] == want["passes"]);
  CHECK(got["gouge"] == want["gouge"]);
  CHECK(got["cross_check"] == want["cross_check"]);
  REQUIRE(want["summary"]["passes"]["flat"].get<long>() > 0);
  for (const char* f :
       {"summary.passes.flat", "summary.passes.ball", "summary.length.flat", "summary.length.ball",
        "summary.length.total", "summary.ball_only_length", "summary.ratio_to_ball_only",
        "summary.planned_ratio_to_ball_only", "interference.positions_checked",
        "interference.flat_to_ball", "cross_check.matched", "cross_check.max_boundary_difference",
        "summary.area.total", "summary.area.flat", "summary.area.flat_share",
        "summary.area.flat_eligible_share", "summary.cc_length.ball_only_reached"})
    check_field(html, want, "report.json", f);
  CHECK(cell(html, "report.json:gouge.symbolic.length").first ==
        std::to_string(want["gouge"]["symbolic"].size()));
  CHECK(cell(html, "report.json:gouge.aabb.length").first ==
        std::to_string(want["gouge"]["aabb"].size()));
  CHECK(cell(html, "report.json:cross_check.agree").first ==
        (want["cross_check"]["agree"].get<bool>() ? "true" : "false"));
  check_svgs(html, 3);  // 3-D view, region map, toolpath
  check_no_network(html);
}

TEST_CASE("cli report: bad input exits 2 naming the file, no report.html", "[apps][report]") {
  const std::string dir = scratch().file("report-bad");
  const std::string missing = scratch().file("no-such-teapot.bpt");
  CliResult r = run_cli({"report", missing, "--out", dir});
  CHECK(r.status == 2);
  CHECK(r.err.find("no-such-teapot.bpt") != std::string::npos);
  CHECK(!std::filesystem::exists(dir + "/report.html"));
  const std::string bad = scratch().write("report-bad.bpt", "2\n3 3\n0 0 0\n1 1\n");
  r = run_cli({"report", bad, "--out", dir});
  CHECK(r.status == 2);
  CHECK(r.err.find("report-bad.bpt") != std::string::npos);
  CHECK(!std::filesystem::exists(dir + "/report.html"));
  // Wrong use: no --out, a tool radius without a scallop.
  r = run_cli({"report", kTeapot});
  CHECK(r.status == 2);
  CHECK(r.err.find("--out") != std::string::npos);
  r = run_cli({"report", kTeapot, "--tool-radius", "0.2", "--out", dir});
  CHECK(r.status == 2);
  CHECK(r.err.find("--scallop") != std::string::npos);
  CHECK(!std::filesystem::exists(dir + "/report.html"));
}

namespace {

/// The number in a visible cell (the shown text, 6 significant digits) and its exact
/// data-value, both against the document's value.
void check_shown(const std::string& html, const std::string& field, double want) {
  INFO(field << " = " << want);
  const auto [exact, text] = cell(html, field);
  CHECK(std::strtod(exact.c_str(), nullptr) == want);
  CHECK(std::strtod(text.c_str(), nullptr) == Approx(want).epsilon(1e-5).margin(1e-12));
}

}  // namespace

TEST_CASE("cli classify --report: report.html next to classification.json, same numbers",
          "[apps][report][classify]") {
  const std::string dir = scratch().file("classify-report");
  const CliResult r =
      run_cli({"classify", kTeapot, "--flip-normals", "--report", "--out", dir, "--quiet"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  std::vector<std::string> files = files_in(dir);
  std::sort(files.begin(), files.end());
  CHECK(files == std::vector<std::string>{"classification.json", "parabolic.obj", "regions.svg",
                                          "report.html"});
  const std::string html = slurp(dir + "/report.html");
  const json want = json::parse(slurp(dir + "/classification.json"));
  // The very document written next to it (timing included: nothing was computed again).
  CHECK(embedded(html, "classification-json") == want);
  REQUIRE(pointer(want, "regions.convex.area") > 1);
  for (const char* f : {"regions.convex.area", "regions.convex.fraction", "regions.concave.area",
                        "regions.saddle.area", "regions.saddle.fraction", "regions.undecided.area",
                        "regions.total_area", "certificates.cells", "certificates.undecided_area",
                        "timing.seconds"})
    check_shown(html, "classification.json:" + std::string(f), pointer(want, f));
  for (int i : {0, 17, 31}) {
    const std::string f = "surfaces." + std::to_string(i) + ".regions.saddle.area";
    check_shown(html, "classification.json:" + f, pointer(want, f));
  }
  double length = 0;
  for (const json& cv : want["parabolic_curves"]) length += cv["length"].get<double>();
  CHECK(std::strtod(cell(html, "classification.json:sum parabolic_curves[].length").first.c_str(),
                    nullptr) == Approx(length).epsilon(1e-12));
  // The regions.svg written is the picture shown (less its XML prologue and namespace).
  const std::string svg = slurp(dir + "/regions.svg");
  const std::size_t body = svg.find("<rect");
  REQUIRE(body != std::string::npos);
  CHECK(html.find(svg.substr(body)) != std::string::npos);
  // No toolpath and no 3-D views, and the report says so instead of empty pictures.
  CHECK(html.find("id=\"toolpath\"") == std::string::npos);
  CHECK(html.find("id=\"mesh\"") == std::string::npos);
  CHECK(html.find("id=\"no-toolpath\"") != std::string::npos);
  CHECK(html.find("id=\"no-3d-views\"") != std::string::npos);
  CHECK(html.find("regionmill classify --report") != std::string::npos);
  CHECK(html.find("toolpath-json") == std::string::npos);
  check_svgs(html, 1);
  check_no_network(html);
}

TEST_CASE("cli mill --report: report.html from the plan, report.json's numbers",
          "[apps][report][mill]") {
  const std::string surface = scratch().write("mill-report-monge.json", monge_json());
  const std::string dir = scratch().file("mill-report"), cdir = scratch().file("mill-report-c");
  const CliResult r = run_cli({"mill", surface, "--tool-radius", "0.1", "--scallop", "0.01",
                               "--report", "--out", dir, "--quiet"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  std::vector<std::string> files = files_in(dir);
  std::sort(files.begin(), files.end());
  CHECK(files == std::vector<std::string>{"report.html", "report.json", "toolpath.apt",
                                          "toolpath.ngc", "toolpath.svg"});
  const std::string html = slurp(dir + "/report.html");
  const json want = json::parse(slurp(dir + "/report.json"));
  CHECK(embedded(html, "toolpath-json") == want);
  REQUIRE(want["summary"]["passes"]["flat"].get<long>() > 0);
  const double ratio = pointer(want, "summary.ratio_to_ball_only");
  CHECK(ratio > 0);
  CHECK(ratio < 1);
  for (const char* f :
       {"summary.passes.flat", "summary.passes.ball", "summary.length.flat", "summary.length.ball",
        "summary.length.total", "summary.ball_only_length", "summary.ratio_to_ball_only",
        "summary.planned_ratio_to_ball_only", "summary.time.total",
        "interference.positions_checked", "cross_check.max_boundary_difference",
        "summary.area.total", "summary.area.ball", "summary.area.flat_share"})
    check_shown(html, "report.json:" + std::string(f), pointer(want, f));
  // The ratio shown is the CC lengths' ratio, over the area the toolpath reaches.
  CHECK(std::strtod(cell(html, "report.json:summary.ratio_to_ball_only").first.c_str(), nullptr) ==
        Approx(pointer(want, "summary.cc_length.emitted") /
               (pointer(want, "summary.cc_length.ball_only") -
                pointer(want, "summary.cc_length.unreachable")))
            .epsilon(1e-12));
  // The plan's region map is classify's (same tolerance), up to the timing.
  REQUIRE(run_cli({"classify", surface, "--out", cdir, "--quiet"}).status == 0);
  const json c = json::parse(slurp(cdir + "/classification.json"));
  json got = embedded(html, "classification-json"), ref = c;
  got.erase("timing");
  ref.erase("timing");
  CHECK(got == ref);
  for (const char* f : {"regions.convex.area", "regions.saddle.area", "regions.undecided.area"})
    check_shown(html, "classification.json:" + std::string(f), pointer(c, f));
  // toolpath.svg as written, shown inline.
  const std::string svg = slurp(dir + "/toolpath.svg");
  const std::size_t body = svg.find("<rect");
  REQUIRE(body != std::string::npos);
  CHECK(html.find(svg.substr(body)) != std::string::npos);
  CHECK(html.find("id=\"toolpath\"") != std::string::npos);
  CHECK(html.find("id=\"no-toolpath\"") == std::string::npos);
  CHECK(html.find("id=\"no-3d-views\"") != std::string::npos);
  check_svgs(html, 2);  // region map, toolpath
  check_no_network(html);
}

TEST_CASE("cli --report: wrong use exits 2 and writes nothing", "[apps][report]") {
  const std::string surface = scratch().write("report-use-monge.json", monge_json());
  const std::string dir = scratch().file("report-use");
  CliResult r = run_cli({"mill", surface, "--tool-radius", "0.1", "--scallop", "0.01", "--report"});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--report needs --out"));
  const std::string points = scratch().write("report-use.csv", "surface,u,v\n0,0.5,0.5\n");
  r = run_cli({"classify", surface, "--points", points, "--report"});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--report belong to the region map"));
  CHECK(r.out.empty());
  // A missing file: exit 2 naming it, no output folder content.
  const std::string missing = scratch().file("no-such-monge.json");
  r = run_cli({"classify", missing, "--report", "--out", dir});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains(missing));
  CHECK_FALSE(std::filesystem::exists(dir + "/report.html"));
}
