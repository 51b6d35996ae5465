#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include <regionmill/classification/region_map.h>
#include <regionmill/io/classification_json.h>
#include <regionmill/io/polyline_obj.h>
#include <regionmill/io/regions_svg.h>
#include <regionmill/kernel/analytic_surfaces.h>

using namespace regionmill;

namespace {

Model torus_model() {
  Model m;
  m.surfaces.push_back(ModelSurface{"torus", analytic::torus(2, 1), false, {}, {}});
  return m;
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("classification.json carries the region map", "[io][regions]") {
  const Model m = torus_model();
  const RegionMap map = compute_region_map(m, {1e-3});
  const nlohmann::json j =
      nlohmann::json::parse(write_classification_json(m, map, {"torus.json", {1e-3}}));
  CHECK(j["format"] == "regionmill-classification");
  CHECK(j["tolerance"].get<double>() == 1e-3);
  double sum = 0;
  for (const char* k : {"convex", "concave", "saddle", "developable", "flat", "undecided"}) {
    REQUIRE(j["regions"].contains(k));
    sum += j["regions"][k]["fraction"].get<double>();
    CHECK(j["regions"][k]["area"].get<double>() >= 0);
  }
  CHECK(sum == Approx(1.0));
  CHECK(j["regions"]["convex"]["area"].get<double>() == Approx(map.totals.convex));
  REQUIRE(j["parabolic_curves"].size() == map.curves.size());
  for (std::size_t i = 0; i < map.curves.size(); ++i) {
    const auto& c = j["parabolic_curves"][i];
    CHECK(c["closed"].get<bool>() == map.curves[i].closed);
    CHECK(c["uv"].size() == map.curves[i].uv.size());
    CHECK(c["xyz"].size() == map.curves[i].xyz.size());
    CHECK(c["xyz"][0][2].get<double>() == map.curves[i].xyz[0].z());
    CHECK(c["topology_certified"].get<bool>());
  }
  for (const char* k : {"cells", "interval", "exact", "undecided"})
    CHECK(j["certificates"].contains(k));
  CHECK(j["certificates"]["cells"].get<long>() == map.stats.cells);
  CHECK(j["surfaces"].size() == 1);
  CHECK(j["timing"]["seconds"].get<double>() >= 0);
}

TEST_CASE("classification.json counts the cells a budget left undecided", "[io][regions][budget]") {
  const Model m = torus_model();
  auto doc = [&](const RegionMap& map) {
    return nlohmann::json::parse(write_classification_json(m, map, {"torus.json", {1e-3}}));
  };
  // A coarse tolerance keeps the run without exact work short.
  const nlohmann::json full = doc(compute_region_map(m, {0.1}));
  CHECK(full["certificates"]["exact_skipped"].get<long>() == 0);
  CHECK(full["certificates"]["nodes_skipped"].get<long>() == 0);
  CHECK(full["regions"]["undecided"]["area"].get<double>() == 0);

  RegionMapOptions no_exact;
  no_exact.tolerance = 0.1;
  no_exact.exact_budget = 0;
  const RegionMap ne = compute_region_map(m, no_exact);
  const nlohmann::json je = doc(ne);
  CHECK(je["certificates"]["exact_skipped"].get<long>() == ne.stats.exact_skipped);
  CHECK(je["certificates"]["exact_skipped"].get<long>() > 0);
  CHECK(je["certificates"]["nodes_skipped"].get<long>() == 0);
  // The knot-line circles are not proved: their cells are in the undecided area.
  CHECK(je["regions"]["undecided"]["fraction"].get<double>() > 0.01);

  RegionMapOptions no_nodes;
  no_nodes.tolerance = 1e-3;
  no_nodes.max_nodes = 0;
  const RegionMap nn = compute_region_map(m, no_nodes);
  const nlohmann::json jn = doc(nn);
  CHECK(jn["certificates"]["nodes_skipped"].get<long>() == nn.stats.nodes_skipped);
  CHECK(jn["certificates"]["nodes_skipped"].get<long>() == 16);  // every patch's root
  CHECK(jn["certificates"]["undecided"].get<long>() == 16);
  CHECK(jn["regions"]["undecided"]["fraction"].get<double>() == Approx(1.0));
  CHECK(jn["certificates"]["undecided_area"].get<double>() ==
        Approx(jn["regions"]["total_area"].get<double>()));
}

TEST_CASE("parabolic.obj: one polyline per curve, valid indices", "[io][regions]") {
  const RegionMap map = compute_region_map(torus_model(), {1e-3});
  const std::string obj = write_parabolic_obj(map.curves);
  std::istringstream in(obj);
  std::string line;
  long vertices = 0, lines = 0;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) ++vertices;
    if (line.rfind("l ", 0) == 0) {
      ++lines;
      std::istringstream ls(line.substr(2));
      long idx, first = -1, last = -1;
      while (ls >> idx) {
        CHECK(idx >= 1);
        CHECK(idx <= vertices);
        if (first < 0) first = idx;
        last = idx;
      }
      CHECK(first == last);  // the torus circles are closed
    }
  }
  CHECK(lines == static_cast<long>(map.curves.size()));
  long expected = 0;
  for (const ParabolicCurve& c : map.curves)
    expected += static_cast<long>(c.xyz.size()) - (c.closed ? 1 : 0);
  CHECK(vertices == expected);
}

TEST_CASE("regions.svg: one polygon per piece, curves and legend", "[io][regions]") {
  const Model m = torus_model();
  const RegionMap map = compute_region_map(m, {1e-3});
  const std::string svg = write_regions_svg(m, map, {120, 4, "torus <&>"});
  CHECK(svg.rfind("<?xml", 0) == 0);
  CHECK(svg.find("</svg>") != std::string::npos);
  CHECK(count(svg, "<polygon ") == map.pieces.size());
  CHECK(count(svg, "<polyline ") >= map.curves.size());
  CHECK(svg.find("torus &lt;&amp;&gt;") != std::string::npos);  // the title is escaped
  CHECK(svg.find(region_colour(RegionLabel::Convex)) != std::string::npos);
  CHECK(svg.find(region_colour(RegionLabel::Saddle)) != std::string::npos);
}
