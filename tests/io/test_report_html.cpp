// io/report_html.h: the report is made of its documents' numbers (each cell names its
// field and holds the exact value), embeds them verbatim, inlines its SVGs without any
// URL, and the 3-D view draws back to front.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include <regionmill/classification/region_map.h>
#include <regionmill/io/classification_json.h>
#include <regionmill/io/regions_svg.h>
#include <regionmill/io/report_html.h>
#include <regionmill/kernel/analytic_surfaces.h>

using namespace regionmill;

namespace {

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

/// The embedded document with this id, parsed.
nlohmann::json embedded(const std::string& html, const std::string& id) {
  const std::size_t a = html.find("<script type=\"application/json\" id=\"" + id + "\"");
  REQUIRE(a != std::string::npos);
  const std::size_t b = html.find('>', a) + 1, e = html.find("</script>", b);
  REQUIRE(e != std::string::npos);
  return nlohmann::json::parse(html.substr(b, e - b));
}

/// data-value and shown text of the cell for "DOC:FIELD".
std::pair<std::string, std::string> cell(const std::string& html, const std::string& field) {
  const std::string key = "data-field=\"" + field + "\" data-value=\"";
  const std::size_t a = html.find(key);
  REQUIRE(a != std::string::npos);
  const std::size_t v = a + key.size(), ve = html.find('"', v);
  const std::size_t t = html.find('>', ve) + 1, te = html.find("</td>", t);
  return {html.substr(v, ve - v), html.substr(t, te - t)};
}

struct Torus {
  Model model;
  RegionMap map;
  ReportDocuments docs;
};

const Torus& torus() {
  static const Torus t = [] {
    Torus x;
    x.model.surfaces.push_back(ModelSurface{"torus", analytic::torus(2, 1), false, {}, {}});
    x.map = compute_region_map(x.model, {1e-3});
    x.docs.model_json = write_report_model_json(x.model, "torus</script>.json", 1, {0}, false);
    x.docs.classification_json =
        write_classification_json(x.model, x.map, {"torus</script>.json", {1e-3}});
    x.docs.regions_svg = write_regions_svg(x.model, x.map, {120, 4, "torus"});
    return x;
  }();
  return t;
}

}  // namespace

TEST_CASE("report html: table cells are the classification.json fields", "[io][report]") {
  const Torus& t = torus();
  const std::string html = write_report_html(t.docs);
  const nlohmann::json c = nlohmann::json::parse(t.docs.classification_json);
  // The torus: convex outside, saddle inside, two boundary circles K = 0.
  REQUIRE(c["regions"]["convex"]["area"].get<double>() > 1);
  REQUIRE(c["regions"]["saddle"]["area"].get<double>() > 1);
  for (const char* f : {"regions.convex.area", "regions.saddle.area", "regions.convex.fraction",
                        "regions.undecided.area", "regions.total_area"}) {
    INFO(f);
    std::string p = std::string("/") + f;
    for (char& ch : p)
      if (ch == '.') ch = '/';
    const double want = c.at(nlohmann::json::json_pointer(p)).get<double>();
    const auto [exact, text] = cell(html, std::string("classification.json:") + f);
    CHECK(std::strtod(exact.c_str(), nullptr) == want);  // exact: shortest round trip
    CHECK(std::strtod(text.c_str(), nullptr) == Approx(want).epsilon(1e-5));
  }
  for (const char* f : {"certificates.cells", "certificates.interval", "certificates.exact",
                        "certificates.undecided"}) {
    std::string p = std::string("/") + f;
    for (char& ch : p)
      if (ch == '.') ch = '/';
    CHECK(cell(html, std::string("classification.json:") + f).first ==
          std::to_string(c.at(nlohmann::json::json_pointer(p)).get<long>()));
  }
  CHECK(cell(html, "classification.json:count parabolic_curves[]").first ==
        std::to_string(t.map.curves.size()));
  // The documents are embedded and read back to the same JSON, even with "</" in a string.
  CHECK(embedded(html, "classification-json") == c);
  CHECK(embedded(html, "model-json") == nlohmann::json::parse(t.docs.model_json));
  CHECK(count(html, "</script>") == 2);  // model, classification: nothing ended early
  CHECK(html.find("torus</script>.json") == std::string::npos);
  // Optional sections are absent without their documents.
  CHECK(html.find("id=\"toolpath\"") == std::string::npos);
  CHECK(html.find("id=\"mesh\"") == std::string::npos);
}

TEST_CASE("report html: the budget counters are classification.json's", "[io][report][budget]") {
  // Default budgets: both 0, shown as classification.json has them.
  const std::string html = write_report_html(torus().docs);
  CHECK(cell(html, "classification.json:certificates.exact_skipped").first == "0");
  CHECK(cell(html, "classification.json:certificates.nodes_skipped").first == "0");
  // No exact work and 4 nodes per patch: both budgets cut, and the report says how often.
  Torus t;
  t.model = torus().model;
  RegionMapOptions o;
  o.tolerance = 1e-3;
  o.exact_budget = 0;
  o.max_nodes = 4;
  t.map = compute_region_map(t.model, o);
  REQUIRE(t.map.stats.exact_skipped > 0);
  REQUIRE(t.map.stats.nodes_skipped > 0);
  t.docs = torus().docs;
  t.docs.classification_json = write_classification_json(t.model, t.map, {"torus.json", o});
  t.docs.regions_svg = write_regions_svg(t.model, t.map, {120, 4, "torus"});
  const std::string cut = write_report_html(t.docs);
  const nlohmann::json c = nlohmann::json::parse(t.docs.classification_json);
  CHECK(c["certificates"]["nodes_skipped"].get<long>() == t.map.stats.nodes_skipped);
  CHECK(cell(cut, "classification.json:certificates.exact_skipped").first ==
        std::to_string(t.map.stats.exact_skipped));
  CHECK(cell(cut, "classification.json:certificates.nodes_skipped").first ==
        std::to_string(t.map.stats.nodes_skipped));
  CHECK(std::strtod(cell(cut, "classification.json:certificates.undecided_area").first.c_str(),
                    nullptr) > 0);
  CHECK(cut.find("cells left undecided (node budget spent)") != std::string::npos);
}

TEST_CASE("report html: self-contained, SVG inline and balanced, no URL", "[io][report]") {
  const std::string html = write_report_html(torus().docs);
  CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(count(html, "<svg") == 1);
  CHECK(count(html, "</svg>") == 1);
  CHECK(html.find("<?xml") == std::string::npos);
  CHECK(html.find("http://") == std::string::npos);
  CHECK(html.find("https://") == std::string::npos);
  CHECK(html.find("src=") == std::string::npos);
  CHECK(html.find("<link") == std::string::npos);
  // Every href is a fragment of the page.
  for (std::size_t p = html.find("href=\""); p != std::string::npos;
       p = html.find("href=\"", p + 1))
    CHECK(html[p + 6] == '#');
  CHECK(html.find("What certified means here") != std::string::npos);
}

TEST_CASE("report html: a document without a shown field is refused", "[io][report]") {
  ReportDocuments d = torus().docs;
  nlohmann::json c = nlohmann::json::parse(d.classification_json);
  c["certificates"].erase("exact");
  d.classification_json = c.dump();
  CHECK_THROWS(write_report_html(d));
  d = torus().docs;
  d.classification_json = "{ not json";
  CHECK_THROWS(write_report_html(d));
}

TEST_CASE("mesh view: painter's order, shading, colours checked", "[io][report]") {
  // Two parallel triangles seen along +z: the one at z = 1 is nearer and drawn last.
  const MeshViewTriangle far{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, "#ff0000"};
  const MeshViewTriangle near{{Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1)}, "#0000ff"};
  MeshViewOptions o;
  o.views = {Vec3(0, 0, 1)};
  o.view_names = {"top"};
  const std::string a = write_mesh_view_svg({near, far}, {}, o);
  // Lit head-on-ish: the shade keeps the hue (red stays red, blue stays blue).
  const std::size_t red = a.find("fill=\"#"), second = a.find("fill=\"#", red + 1);
  REQUIRE(second != std::string::npos);
  CHECK(count(a, "<polygon") == 2);
  CHECK(a.substr(red + 7, 2) != "00");      // first drawn: red channel set (far, red)
  CHECK(a.substr(second + 11, 2) != "00");  // then blue (near)
  CHECK(a.substr(second + 7, 4) == "0000");
  // Seen from below, the order flips.
  o.views = {Vec3(0, 0, -1)};
  const std::string b = write_mesh_view_svg({near, far}, {}, o);
  const std::size_t first = b.find("fill=\"#");
  CHECK(b.substr(first + 7, 4) == "0000");  // blue (now far) first
  // A curve segment between the planes is drawn after the far face, before the near one.
  o.views = {Vec3(0, 0, 1)};
  const std::string c =
      write_mesh_view_svg({near, far}, {{Vec3(0.2, 0.2, 0.5), Vec3(0.3, 0.3, 0.5)}}, o);
  const std::size_t line = c.find("<line");
  REQUIRE(line != std::string::npos);
  CHECK(c.find("<polygon") < line);
  CHECK(c.find("<polygon", c.find("<polygon") + 1) > line);
  CHECK(count(c, "<svg") == 1);
  CHECK(count(c, "</svg>") == 1);
  CHECK_THROWS_AS(write_mesh_view_svg({{far.p, "red"}}, {}, o), regionmill::ArgumentError);
  o.views.clear();
  CHECK_THROWS_AS(write_mesh_view_svg({far}, {}, o), regionmill::ArgumentError);
}
