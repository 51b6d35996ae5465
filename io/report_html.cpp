#include <regionmill/io/report_html.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include <regionmill/io/number_text.h>
#include <regionmill/io/regions_svg.h>
#include <regionmill/kernel/error.h>

namespace regionmill {
namespace {

using json = nlohmann::json;
using ordered = nlohmann::ordered_json;

std::string esc(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&#39;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

/// Shown text of a number: integers as such, others with 6 significant digits.
std::string shown(double x) {
  if (!std::isfinite(x)) return x != x ? "NaN" : (x > 0 ? "inf" : "-inf");
  char b[64];
  if (std::fabs(x) < 1e15 && x == std::floor(x))
    std::snprintf(b, sizeof b, "%.0f", x);
  else
    std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

/// The value at a dotted path ("regions.convex.area", "surfaces.3.name").
/// @throws json::exception when a key is missing
const json& at(const json& j, const std::string& path) {
  const json* p = &j;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t dot = std::min(path.find('.', start), path.size());
    const std::string key = path.substr(start, dot - start);
    if (p->is_array())
      p = &p->at(static_cast<std::size_t>(std::stoul(key)));
    else
      p = &p->at(key);
    start = dot + 1;
  }
  return *p;
}

/// A table cell holding one JSON value; data-field names its document and field,
/// data-value holds the number exactly (shortest text that reads back to it).
std::string value_cell(const json& v, const std::string& doc, const std::string& field) {
  std::string text, exact;
  if (v.is_boolean()) {
    text = v.get<bool>() ? "yes" : "no";
    exact = v.get<bool>() ? "true" : "false";
  } else if (v.is_number()) {
    const double x = v.get<double>();
    text = shown(x);
    exact = v.is_number_float() ? format_double(x) : v.dump();
  } else if (v.is_string()) {
    text = v.get<std::string>();
    exact = text;
  } else {
    text = v.dump();
    exact = text;
  }
  return "<td class=\"num\" data-field=\"" + esc(doc + ":" + field) + "\" data-value=\"" +
         esc(exact) + "\">" + esc(text) + "</td>";
}

std::string field_cell(const std::string& field) {
  return "<td class=\"src\"><code>" + esc(field) + "</code></td>";
}

/// A row "label | value | field" for a field of a document.
std::string row(const std::string& label, const json& doc, const std::string& doc_name,
                const std::string& field, const std::string& unit = "") {
  return "<tr><th>" + esc(label) + "</th>" + value_cell(at(doc, field), doc_name, field) + "<td>" +
         esc(unit) + "</td>" + field_cell(field) + "</tr>\n";
}

/// A row with a value the report derives (a count or sum over an array): the formula
/// is named instead of a field.
std::string derived_row(const std::string& label, double value, const std::string& doc_name,
                        const std::string& formula, const std::string& unit = "") {
  return "<tr><th>" + esc(label) + "</th>" + value_cell(json(value), doc_name, formula) + "<td>" +
         esc(unit) + "</td>" + field_cell(formula) + "</tr>\n";
}

std::string table_head(const std::string& source) {
  return "<p class=\"source\">Source: <code>" + esc(source) +
         "</code> (embedded below; each row names its field).</p>\n<table>\n"
         "<tr><th>quantity</th><th>value</th><th>unit</th><th>field</th></tr>\n";
}

/// The SVG text without its XML declaration and namespace declarations (inline SVG in
/// HTML needs neither, and the report then holds no URL at all).
std::string inline_svg(std::string svg) {
  if (svg.compare(0, 5, "<?xml") == 0) {
    const std::size_t e = svg.find("?>");
    svg.erase(0, e == std::string::npos ? 0 : e + 2);
  }
  for (const char* ns :
       {" xmlns=\"http://www.w3.org/2000/svg\"", " xmlns:xlink=\"http://www.w3.org/1999/xlink\""}) {
    const std::string n(ns);
    for (std::size_t p; (p = svg.find(n)) != std::string::npos;) svg.erase(p, n.size());
  }
  const std::size_t start = svg.find("<svg");
  if (start == std::string::npos) throw ArgumentError("report: an embedded picture is not SVG");
  return svg.substr(start);
}

/// A JSON document inside <script type="application/json">: "</" becomes "<\/" (the same
/// JSON: "\/" is "/"), so no text in it can end the script element.
std::string embed_json(const std::string& id, const std::string& name, const std::string& text) {
  std::string safe;
  safe.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    safe += text[i];
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') safe += '\\';
  }
  return "<script type=\"application/json\" id=\"" + id + "\" data-document=\"" + esc(name) +
         "\">\n" + safe + "</script>\n";
}

const char* const kLabels[] = {"convex", "concave", "saddle", "developable", "flat", "undecided"};
/// The region colours of regions.svg and the 3-D view (io/regions_svg.h region_colour).
const char* label_colour(const std::string& l) {
  if (l == "convex") return region_colour(RegionLabel::Convex);
  if (l == "concave") return region_colour(RegionLabel::Concave);
  if (l == "saddle") return region_colour(RegionLabel::Saddle);
  if (l == "developable") return region_colour(RegionLabel::Developable);
  if (l == "flat") return region_colour(RegionLabel::Flat);
  return region_colour(RegionLabel::Undecided);
}

const char* kStyle = R"(<style>
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:24px auto;max-width:1140px;color:#1b1b1b;line-height:1.45;padding:0 16px}
h1{font-size:26px;margin-bottom:4px}h2{font-size:20px;border-bottom:2px solid #ddd;padding-bottom:3px;margin-top:34px}
h3{font-size:16px;margin-top:20px}
table{border-collapse:collapse;margin:6px 0 12px 0;font-size:14px}
th,td{border:1px solid #d6d6d6;padding:3px 8px;text-align:left;vertical-align:top}
th{background:#f4f4f4;font-weight:600}td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
td.src code{color:#555;font-size:12px}p.source{font-size:13px;color:#555;margin:4px 0}
.lead{color:#444}.ok{color:#1a7f37;font-weight:600}.bad{color:#b42318;font-weight:600}
.bar{display:flex;height:22px;border:1px solid #999;margin:8px 0 4px 0;max-width:900px}.bar span{display:block;height:100%}
.swatch{display:inline-block;width:12px;height:12px;border:1px solid #777;margin-right:5px;vertical-align:-1px}
figure{margin:10px 0 18px 0}figure svg{max-width:100%;height:auto;border:1px solid #ddd;background:#fff}
figcaption{font-size:13px;color:#444;margin-top:4px}
.note{background:#f7f7f2;border-left:4px solid #c9b458;padding:8px 14px;margin:12px 0}
details{margin:8px 0}summary{cursor:pointer;font-weight:600}
.absent{background:#f4f6f8;border-left:4px solid #8a97a6;padding:8px 14px;margin:12px 0;color:#333}
</style>
)";

std::string region_section(const json& c) {
  const std::string doc = "classification.json";
  const std::string units = c.at("units").get<std::string>();
  std::ostringstream h;
  h << "<h2 id=\"regions\">Regions</h2>\n"
    << "<p>3-D surface area of the certified pieces of the region map (the sign of the Gaussian "
       "curvature K and of the mean-curvature numerator, per piece).</p>\n";
  // Stacked bar of the fractions.
  h << "<div class=\"bar\" title=\"fractions of the total area\">";
  for (const char* l : kLabels) {
    const double f = at(c, std::string("regions.") + l + ".fraction").get<double>();
    if (f > 0)
      h << "<span style=\"width:" << shown(100 * f) << "%;background:" << label_colour(l)
        << "\" title=\"" << l << " " << shown(100 * f) << " %\"></span>";
  }
  h << "</div>\n";
  h << "<p class=\"source\">Source: <code>classification.json</code> (embedded below).</p>\n"
    << "<table>\n<tr><th>region</th><th>area</th><th>unit</th><th>fraction</th><th>field</th></"
       "tr>\n";
  for (const char* l : kLabels) {
    const std::string base = std::string("regions.") + l;
    h << "<tr><th><span class=\"swatch\" style=\"background:" << label_colour(l) << "\"></span>"
      << l << "</th>" << value_cell(at(c, base + ".area"), doc, base + ".area") << "<td>"
      << esc(units) << "²</td>" << value_cell(at(c, base + ".fraction"), doc, base + ".fraction")
      << field_cell(base + ".{area,fraction}") << "</tr>\n";
  }
  h << "<tr><th>of developable: bends away from n</th>"
    << value_cell(at(c, "regions.developable_bends_away.area"), doc,
                  "regions.developable_bends_away.area")
    << "<td>" << esc(units) << "²</td>"
    << value_cell(at(c, "regions.developable_bends_away.fraction"), doc,
                  "regions.developable_bends_away.fraction")
    << field_cell("regions.developable_bends_away.{area,fraction}") << "</tr>\n";
  h << "<tr><th>total</th>" << value_cell(at(c, "regions.total_area"), doc, "regions.total_area")
    << "<td>" << esc(units) << "²</td><td class=\"num\">1</td>" << field_cell("regions.total_area")
    << "</tr>\n</table>\n";
  // Per surface.
  const json& surfaces = c.at("surfaces");
  h << "<details><summary>Per surface (" << surfaces.size() << ")</summary>\n"
    << "<p class=\"source\">Source: <code>classification.json surfaces[i].regions.*.area</code>; "
       "<i>i</i> is the surface's index in the file (with <code>--faces</code>, the selected "
       "faces keep their file indices).</p>\n"
    << "<table>\n<tr><th>i</th><th>name</th>";
  for (const char* l : kLabels) h << "<th>" << l << "</th>";
  h << "<th>total</th></tr>\n";
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const std::string base = "surfaces." + std::to_string(i);
    h << "<tr>" << value_cell(at(c, base + ".index"), doc, base + ".index") << "<td>"
      << esc(at(c, base + ".name").get<std::string>()) << "</td>";
    for (const char* l : kLabels)
      h << value_cell(at(c, base + ".regions." + l + ".area"), doc,
                      base + ".regions." + l + ".area");
    h << value_cell(at(c, base + ".regions.total_area"), doc, base + ".regions.total_area")
      << "</tr>\n";
  }
  h << "</table>\n</details>\n";
  return h.str();
}

std::string curves_section(const json& c) {
  const std::string doc = "classification.json";
  const std::string units = c.at("units").get<std::string>();
  const json& curves = c.at("parabolic_curves");
  struct Kind {
    long count = 0, closed = 0, certified = 0, vertices = 0;
    double length = 0, band = 0;
  };
  std::map<std::string, Kind> kinds;
  Kind all;
  for (const json& cv : curves) {
    for (Kind* k : {&kinds[cv.at("kind").get<std::string>()], &all}) {
      ++k->count;
      k->closed += cv.at("closed").get<bool>();
      k->certified += cv.at("topology_certified").get<bool>();
      k->vertices += static_cast<long>(cv.at("uv").size());
      k->length += cv.at("length").get<double>();
      k->band = std::max(k->band, cv.at("band").get<double>());
    }
  }
  std::ostringstream h;
  h << "<h2 id=\"curves\">Parabolic curves and singular points</h2>\n"
    << "<p>The parabolic curves are the zero set of K (kinds: <i>interior</i> inside patches, "
       "<i>boundary</i> where K = 0 along a patch edge, <i>discontinuity</i> where K changes sign "
       "across "
       "a seam without vanishing). Each is a polyline in (u, v) and in space.</p>\n"
    << "<p class=\"source\">Source: <code>classification.json parabolic_curves[]</code>; the rows "
       "are "
       "counts, sums (<code>length</code>) and maxima (<code>band</code>) over the curves of each "
       "kind.</p>\n"
    << "<table>\n<tr><th>kind</th><th>curves</th><th>closed</th><th>topology "
       "certified</th><th>vertices</th>"
       "<th>total length ("
    << esc(units) << ")</th><th>largest band (parameter)</th></tr>\n";
  auto kind_row = [&](const std::string& name, const Kind& k, const std::string& sel) {
    const std::string f = "parabolic_curves[" + sel + "]";
    h << "<tr><th>" << esc(name) << "</th>" << value_cell(json(k.count), doc, "count " + f)
      << value_cell(json(k.closed), doc, "count " + f + ".closed")
      << value_cell(json(k.certified), doc, "count " + f + ".topology_certified")
      << value_cell(json(k.vertices), doc, "sum " + f + ".uv.length")
      << value_cell(json(k.length), doc, "sum " + f + ".length")
      << value_cell(json(k.band), doc, "max " + f + ".band") << "</tr>\n";
  };
  for (const auto& [name, k] : kinds) kind_row(name, k, "kind=" + name);
  kind_row("all", all, "");
  h << "</table>\n";
  h << "<details><summary>Every curve (" << curves.size() << ")</summary>\n<table>\n"
    << "<tr><th>#</th><th>surface</th><th>kind</th><th>closed</th><th>vertices</th><th>length</"
       "th><th>band</th>"
       "<th>topology certified</th></tr>\n";
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const std::string b = "parabolic_curves." + std::to_string(i);
    h << "<tr><td>" << i << "</td>" << value_cell(at(c, b + ".surface"), doc, b + ".surface")
      << "<td>" << esc(at(c, b + ".kind").get<std::string>()) << "</td>"
      << value_cell(at(c, b + ".closed"), doc, b + ".closed")
      << value_cell(json(at(c, b + ".uv").size()), doc, b + ".uv.length")
      << value_cell(at(c, b + ".length"), doc, b + ".length")
      << value_cell(at(c, b + ".band"), doc, b + ".band")
      << value_cell(at(c, b + ".topology_certified"), doc, b + ".topology_certified") << "</tr>\n";
  }
  h << "</table>\n</details>\n";
  const json& sing = c.at("singular_points");
  std::map<std::string, long> by_kind;
  for (const json& p : sing) ++by_kind[p.at("kind").get<std::string>()];
  h << "<h3>Singular points</h3>\n<p>Points the curves cannot resolve: <i>unresolved</i> "
       "(undecided cells: "
       "crossings or tangencies of parabolic curves, isolated flat points) and <i>degenerate</i> "
       "(normal "
       "n = 0).</p>\n"
    << "<p class=\"source\">Source: <code>classification.json "
       "singular_points[]</code>.</p>\n<table>\n"
    << "<tr><th>#</th><th>surface</th><th>kind</th><th>(u, v)</th><th>xyz</th><th>size "
       "(parameter)</th></tr>\n";
  for (std::size_t i = 0; i < sing.size(); ++i) {
    const json& p = sing[i];
    const std::string b = "singular_points." + std::to_string(i);
    h << "<tr><td>" << i << "</td>" << value_cell(p.at("surface"), doc, b + ".surface") << "<td>"
      << esc(p.at("kind").get<std::string>()) << "</td><td class=\"num\">(" << shown(p.at("uv")[0])
      << ", " << shown(p.at("uv")[1]) << ")</td><td class=\"num\">(" << shown(p.at("xyz")[0])
      << ", " << shown(p.at("xyz")[1]) << ", " << shown(p.at("xyz")[2]) << ")</td>"
      << value_cell(p.at("size"), doc, b + ".size") << "</tr>\n";
  }
  h << "<tr><th colspan=\"2\">total</th><td colspan=\"3\">";
  for (const auto& [k, n] : by_kind) h << esc(k) << ": " << n << "; ";
  h << "</td>" << value_cell(json(sing.size()), doc, "singular_points.length")
    << "</tr>\n</table>\n";
  return h.str();
}

std::string certificate_section(const json& c) {
  const std::string doc = "classification.json";
  const std::string units = c.at("units").get<std::string>();
  std::ostringstream h;
  h << "<h2 id=\"certificates\">Certificates</h2>\n"
    << "<p>Each quadtree cell of the region map was decided by interval arithmetic on the "
       "Bernstein "
       "coefficients of the curvature numerators, or, when the intervals straddled zero, by exact "
       "rational (GMP) arithmetic; cells neither could decide at the tolerance are "
       "<i>undecided</i> and "
       "counted, not guessed. So are the cells a work budget left open: a cell whose exact "
       "decision was not tried is split further by intervals or ends undecided, and the cells "
       "past the node budget are undecided; they are in the undecided area.</p>\n"
    << table_head("classification.json certificates") << row("cells", c, doc, "certificates.cells")
    << row("decided by interval arithmetic", c, doc, "certificates.interval")
    << row("decided by exact arithmetic", c, doc, "certificates.exact")
    << row("undecided cells", c, doc, "certificates.undecided")
    << row("undecided area", c, doc, "certificates.undecided_area", units + "²")
    << row("largest undecided cell (edge, patch-local)", c, doc,
           "certificates.largest_undecided_cell")
    << row("exact decisions not tried (budget or degree)", c, doc, "certificates.exact_skipped")
    << row("cells left undecided (node budget spent)", c, doc, "certificates.nodes_skipped")
    << row("curve strips", c, doc, "certificates.strips")
    << row("edge proofs by exact arithmetic", c, doc, "certificates.exact_edge_proofs")
    << row("Bezier patches", c, doc, "certificates.patches")
    << row("developable patches", c, doc, "certificates.developable_patches")
    << row("flat patches", c, doc, "certificates.flat_patches")
    << row("patches outside the trims (not mapped)", c, doc, "certificates.patches_outside_trims")
    << row("cells outside the trims (not mapped)", c, doc, "certificates.cells_outside_trims")
    << row("tolerance (relative to each patch)", c, doc, "tolerance")
    << row("chord tolerance (relative to the box diagonal)", c, doc, "chord_tolerance")
    << row("time", c, doc, "timing.seconds", "s") << "</table>\n";
  return h.str();
}

std::string model_section(const json& m) {
  const std::string doc = "model";
  std::map<std::string, long> degrees;
  long patches = 0, control_points = 0;
  for (const json& s : m.at("surfaces")) {
    ++degrees[std::to_string(s.at("degree")[0].get<int>()) + " × " +
              std::to_string(s.at("degree")[1].get<int>())];
    patches += s.at("patches").get<long>();
    control_points += s.at("control_points").get<long>();
  }
  std::string deg;
  for (const auto& [d, n] : degrees)
    deg += (deg.empty() ? "" : ", ") + d + ": " + std::to_string(n);
  const std::string units = m.at("units").get<std::string>();
  std::ostringstream h;
  h << "<h2 id=\"model\">Model</h2>\n"
    << table_head("model (the report's model summary)") << row("file", m, doc, "file")
    << row("units", m, doc, "units") << row("surfaces in the file", m, doc, "file_surfaces")
    << derived_row("surfaces reported", static_cast<double>(m.at("surfaces").size()), doc,
                   "surfaces.length")
    << "<tr><th>degrees (u × v: surfaces)</th><td class=\"num\">" << esc(deg) << "</td><td></td>"
    << field_cell("surfaces[].degree") << "</tr>\n"
    << derived_row("Bezier patches", static_cast<double>(patches), doc, "sum surfaces[].patches")
    << derived_row("control points", static_cast<double>(control_points), doc,
                   "sum surfaces[].control_points")
    << "<tr><th>control box min</th><td class=\"num\">" << esc(at(m, "control_box.min").dump())
    << "</td><td>" << esc(units) << "</td>" << field_cell("control_box.min") << "</tr>\n"
    << "<tr><th>control box max</th><td class=\"num\">" << esc(at(m, "control_box.max").dump())
    << "</td><td>" << esc(units) << "</td>" << field_cell("control_box.max") << "</tr>\n"
    << row("control box diagonal", m, doc, "control_box.diagonal", units)
    << row("normals reversed (--flip-normals)", m, doc, "flip_normals") << "</table>\n";
  return h.str();
}

std::string mesh_section(const json& j) {
  const std::string doc = "mesh.json";
  std::ostringstream h;
  h << "<h2 id=\"mesh\">Mesh of the 3-D view</h2>\n"
    << "<p>The tessellation behind the 3-D pictures (CGAL Surface_mesh, split along K = 0, one "
       "region per "
       "face), cross-checked against the symbolic region map. Field names as in <code>regionmill "
       "mesh</code>'s "
       "<code>mesh.json</code>.</p>\n"
    << table_head("mesh.json") << row("vertices", j, doc, "vertices")
    << row("faces", j, doc, "faces") << row("chordal tolerance (absolute)", j, doc, "chordal")
    << row("chordal tolerance (relative)", j, doc, "chordal_relative")
    << row("parabolic polylines", j, doc, "parabolic_polylines")
    << row("K = 0 crossings inserted", j, doc, "crossings_inserted")
    << row("Hausdorff mesh → symbolic curves", j, doc,
           "cross_check.parabolic_hausdorff.mesh_to_symbolic")
    << row("Hausdorff symbolic K = 0 → mesh", j, doc,
           "cross_check.parabolic_hausdorff.symbolic_to_mesh")
    << row("bound (the chordal tolerance)", j, doc, "cross_check.parabolic_hausdorff.bound")
    << row("within the bound", j, doc, "cross_check.parabolic_hausdorff.within_bound")
    << "</table>\n"
    << "<table>\n<tr><th>region</th><th>mesh area</th><th>symbolic area</th><th>field</th></tr>\n";
  for (const char* l : kLabels)
    h << "<tr><th>" << l << "</th>"
      << value_cell(at(j, std::string("areas.mesh.") + l), doc, std::string("areas.mesh.") + l)
      << value_cell(at(j, std::string("areas.symbolic.") + l), doc,
                    std::string("areas.symbolic.") + l)
      << field_cell(std::string("areas.{mesh,symbolic}.") + l) << "</tr>\n";
  h << "</table>\n";
  return h.str();
}

/// Which tool cuts how much of the area, the flat end's best share, and per surface the
/// area no tool reaches (the surfaces with most of it first).
std::string area_section(const json& t, const std::string& doc, const std::string& units) {
  const std::string a2 = units + "²";
  std::ostringstream h;
  // Reports written before the areas were measured have none.
  if (!t.at("summary").contains("area") || !t.contains("surface_areas")) return "";
  h << "<h3>Area by tool</h3>\n"
    << "<p>Each sample of the surfaces (inside the trims, weighted by its area) belongs to the "
       "pass nearest to it across the passes. The flat end's best is the convex area farther "
       "than its radius from every parabolic curve; a share of length would understate the flat "
       "end, whose step-over is the wider.</p>\n"
    << table_head("report.json summary.area") << row("area", t, doc, "summary.area.total", a2)
    << row("cut by the flat end", t, doc, "summary.area.flat", a2)
    << row("cut by the ball end", t, doc, "summary.area.ball", a2)
    << row("unreachable (not cut)", t, doc, "summary.area.unreachable", a2)
    << row("no pass near", t, doc, "summary.area.unassigned", a2)
    << row("convex (certified, sampled)", t, doc, "summary.area.convex", a2)
    << row("convex within r of a parabolic curve", t, doc, "summary.area.convex_near_parabolic", a2)
    << row("flat end's share", t, doc, "summary.area.flat_share")
    << row("flat end's best share", t, doc, "summary.area.flat_eligible_share")
    << row("of the best, cut by the ball end", t, doc, "summary.area.eligible_ball", a2)
    << row("of the best, unreachable", t, doc, "summary.area.eligible_unreachable", a2)
    << "</table>\n";
  const json& per = t.at("surface_areas");
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < per.size(); ++k)
    if (per[k].at("unreachable").get<double>() > 0) order.push_back(k);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return per[x].at("unreachable").get<double>() > per[y].at("unreachable").get<double>();
  });
  if (order.empty()) return h.str();
  constexpr std::size_t kListed = 50;
  h << "<h4>Unreachable area per surface</h4>\n<p>" << order.size()
    << " surface(s) have area no tool reaches"
    << (order.size() > kListed ? " (the " + std::to_string(kListed) + " with most listed)" : "")
    << ".</p>\n<table>\n<tr><th>surface</th><th>area (" << esc(a2) << ")</th><th>unreachable ("
    << esc(a2) << ")</th></tr>\n";
  for (std::size_t i = 0; i < order.size() && i < kListed; ++i) {
    const std::string at_k = "surface_areas." + std::to_string(order[i]);
    h << "<tr>" << value_cell(at(t, at_k + ".surface"), doc, at_k + ".surface")
      << value_cell(at(t, at_k + ".total"), doc, at_k + ".total")
      << value_cell(at(t, at_k + ".unreachable"), doc, at_k + ".unreachable") << "</tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

std::string toolpath_section(const json& t) {
  const std::string doc = "report.json";
  const std::string units = t.at("units").get<std::string>();
  const json& x = t.at("cross_check");
  std::ostringstream h;
  h << "<h2 id=\"toolpath\">Toolpath</h2>\n"
    << "<p>Flat end on the convex regions farther than its radius from every parabolic curve, ball "
       "end "
       "elsewhere (<code>regionmill mill</code> with the same options; its "
       "<code>report.json</code> is "
       "embedded below).</p>\n"
    << table_head("report.json") << row("flat-end radius", t, doc, "tools.flat.radius", units)
    << row("ball-end radius", t, doc, "tools.ball.radius", units)
    << row("scallop height", t, doc, "parameters.scallop", units)
    << row("strategy", t, doc, "parameters.strategy")
    << row("gouge check", t, doc, "parameters.gouge_check")
    << row("ball axis", t, doc, "parameters.ball_axis")
    << row("CL chord tolerance", t, doc, "parameters.chordal", units)
    << row("flat-end passes", t, doc, "summary.passes.flat")
    << row("ball-end passes", t, doc, "summary.passes.ball")
    << row("unreachable passes (not emitted)", t, doc, "summary.passes.unreachable")
    << row("length, flat end", t, doc, "summary.length.flat", units)
    << row("length, ball end", t, doc, "summary.length.ball", units)
    << row("length, total", t, doc, "summary.length.total", units)
    << row("ball-only length", t, doc, "summary.ball_only_length", units)
    << (t.at("summary").contains("cc_length")
            ? row("CC length, emitted", t, doc, "summary.cc_length.emitted", units) +
                  row("CC length, ball-only", t, doc, "summary.cc_length.ball_only", units) +
                  row("CC length, unreachable pieces (not emitted)", t, doc,
                      "summary.cc_length.unreachable", units) +
                  row("CC length, ball-only over the area reached", t, doc,
                      "summary.cc_length.ball_only_reached", units)
            : std::string())
    << row("ratio to ball-only (CC lengths, over the area reached)", t, doc,
           "summary.ratio_to_ball_only")
    << row("planned length (before the interference check)", t, doc, "summary.planned_length.total",
           units)
    << row("planned ratio to ball-only", t, doc, "summary.planned_ratio_to_ball_only")
    << row("time", t, doc, "summary.time.total", "min")
    << row("time, ball-only", t, doc, "summary.time.ball_only", "min")
    << row("undecided pieces (ball end)", t, doc, "summary.undecided_pieces") << "</table>\n";
  h << area_section(t, doc, units);
  h << "<h3>Interference</h3>\n"
    << table_head("report.json interference") << row("enabled", t, doc, "interference.enabled")
    << row("tolerance (allowed penetration)", t, doc, "interference.tolerance", units)
    << row("check mesh triangles", t, doc, "interference.mesh_triangles")
    << row("positions checked", t, doc, "interference.positions_checked")
    << row("flat end → ball end", t, doc, "interference.flat_to_ball")
    << row("ball axes tilted", t, doc, "interference.tilted")
    << row("largest tilt", t, doc, "interference.max_tilt_used_degrees", "°")
    << row("moved across their iso curve", t, doc, "interference.shifted")
    << row("inaccessible (not emitted)", t, doc, "interference.inaccessible") << "</table>\n";
  h << "<h3>Local-gouge trimming and its cross-check</h3>\n"
    << "<p>The flat-end pieces closer than r to a parabolic curve are trimmed twice, "
       "independently: "
       "symbolically (Bernstein subdivision of the distance polynomial) and with the AABB tree and "
       "exact "
       "predicates; the intervals must match within the tolerance.</p>\n"
    << table_head("report.json gouge, cross_check") << row("check", t, doc, "gouge.check")
    << row("tool radius", t, doc, "gouge.tool_radius", units)
    << row("parabolic segments", t, doc, "gouge.parabolic_segments")
    << row("flat pieces checked", t, doc, "gouge.flat_pieces_checked")
    << derived_row("trim intervals, symbolic",
                   static_cast<double>(t.at("gouge").at("symbolic").size()), doc,
                   "gouge.symbolic.length")
    << derived_row("trim intervals, AABB", static_cast<double>(t.at("gouge").at("aabb").size()),
                   doc, "gouge.aabb.length")
    << derived_row("trim intervals, strict", static_cast<double>(t.at("gouge").at("strict").size()),
                   doc, "gouge.strict.length")
    << row("symbolic unresolved (counted as near)", t, doc, "gouge.symbolic_unresolved")
    << row("length moved to the ball end", t, doc, "gouge.length_moved_to_ball", units)
    << row("matched", t, doc, "cross_check.matched")
    << row("symbolic only", t, doc, "cross_check.symbolic_only")
    << row("AABB only", t, doc, "cross_check.aabb_only")
    << row("largest boundary difference", t, doc, "cross_check.max_boundary_difference")
    << row("tolerance", t, doc, "cross_check.tolerance")
    << row("agree", t, doc, "cross_check.agree") << "</table>\n";
  h << "<p>Cross-check: "
    << (x.at("agree").get<bool>()
            ? "<span class=\"ok\">symbolic and AABB trimming agree</span>"
            : "<span class=\"bad\">symbolic and AABB trimming DISAGREE</span>")
    << ".</p>\n";
  return h.str();
}

std::string figure(const std::string& svg, const std::string& caption) {
  return "<figure>\n" + inline_svg(svg) + "\n<figcaption>" + caption + "</figcaption>\n</figure>\n";
}

std::string certified_section(const json& c, const json* mesh, const json* tp) {
  double band = 0;
  for (const json& cv : c.at("parabolic_curves"))
    band = std::max(band, cv.at("band").get<double>());
  const std::string units = c.at("units").get<std::string>();
  std::ostringstream h;
  h << "<h2 id=\"certified\">What certified means here</h2>\n<div class=\"note\">\n<ul>\n"
    << "<li><b>Labels are never wrong.</b> Every convex, concave, saddle, developable or flat "
       "label is "
       "proved: the signs of the curvature numerators were bounded by interval arithmetic on "
       "Bernstein "
       "coefficients, and where the interval contained zero, decided with exact rational (GMP) "
       "arithmetic. "
       "No floating-point sign is trusted without such a proof.</li>\n"
    << "<li><b>Undecided is counted, not guessed.</b> What cannot be decided at the tolerance "
    << shown(c.at("tolerance").get<double>())
    << " (relative to each Bezier patch) is labelled undecided: here "
    << shown(at(c, "certificates.undecided").get<double>()) << " cells and an area of "
    << shown(at(c, "certificates.undecided_area").get<double>()) << " " << esc(units)
    << "² (the thin bands around the parabolic curves and the singular points). It shrinks with "
       "the "
       "tolerance.</li>\n"
    << "<li><b>The parabolic curves are approximations with a stated error.</b> Each is a polyline "
       "that lies "
       "in a certified band around the true zero set of K: at most "
    << shown(band)
    << " in the surfaces' parameters (largest <code>parabolic_curves[].band</code>), with a "
       "chord error of "
    << shown(c.at("chord_tolerance").get<double>())
    << " of the box diagonal in space. Where <code>topology_certified</code> is false the curve's "
       "topology in some cell (a crossing or tangency) is not proved; those places are the "
       "singular "
       "points.</li>\n"
    << "<li><b>Areas are numerical.</b> The region areas are Gauss-Legendre integrals of "
       "|S<sub>u</sub> × "
       "S<sub>v</sub>| over the certified pieces: the labels are proved, the areas are accurate "
       "floating-point "
       "quadrature, not intervals.</li>\n";
  if (mesh)
    h << "<li><b>The mesh is checked, not certified.</b> Its vertex labels are certified at the "
         "vertices; "
         "its parabolic polylines were measured against the symbolic curves: "
      << shown(at(*mesh, "cross_check.parabolic_hausdorff.mesh_to_symbolic").get<double>())
      << " and "
      << shown(at(*mesh, "cross_check.parabolic_hausdorff.symbolic_to_mesh").get<double>()) << " "
      << esc(units) << " (sampled Hausdorff, both ways) against the chordal tolerance "
      << shown(at(*mesh, "cross_check.parabolic_hausdorff.bound").get<double>()) << " "
      << esc(units)
      << ". The 3-D pictures use this mesh (painter's algorithm: a drawing, not a proof).</li>\n";
  if (tp)
    h << "<li><b>The toolpath's checks have tolerances.</b> The symbolic and AABB gouge trimmings "
         "agree "
         "within "
      << shown(at(*tp, "cross_check.tolerance").get<double>())
      << " in the running parameter (largest difference "
      << shown(at(*tp, "cross_check.max_boundary_difference").get<double>())
      << "); the interference check allows a penetration of "
      << shown(at(*tp, "interference.tolerance").get<double>()) << " " << esc(units)
      << " against a check mesh; scallop and gouge are verified independently by "
         "<code>regionmill verify</code>, which this report does not run.</li>\n";
  h << "</ul>\n</div>\n";
  return h.str();
}

}  // namespace

std::string write_report_model_json(const Model& model, const std::string& file,
                                    std::size_t file_surfaces,
                                    const std::vector<std::size_t>& faces, bool flip_normals,
                                    const std::string& generator) {
  ordered j;
  j["format"] = "regionmill-report-model";
  j["version"] = 1;
  j["file"] = file;
  j["units"] = model.units;
  j["file_surfaces"] = file_surfaces;
  j["faces"] = faces;
  j["flip_normals"] = flip_normals;
  j["generator"] = generator;
  ordered surfaces = ordered::array();
  for (std::size_t i = 0; i < model.surfaces.size(); ++i) {
    const ModelSurface& s = model.surfaces[i];
    surfaces.push_back(
        ordered{{"index", i < faces.size() ? faces[i] : i},
                {"name", s.name},
                {"degree", {s.surface.degree_u(), s.surface.degree_v()}},
                {"control_points", static_cast<long>(s.surface.count_u()) * s.surface.count_v()},
                {"patches", s.surface.patch_count()},
                {"flip_normal", s.flip_normal}});
  }
  j["surfaces"] = std::move(surfaces);
  if (!model.surfaces.empty()) {
    const Box3 b = model.control_box();
    j["control_box"] = ordered{{"min", {b.lo.x(), b.lo.y(), b.lo.z()}},
                               {"max", {b.hi.x(), b.hi.y(), b.hi.z()}},
                               {"diagonal", b.diagonal()}};
  }
  return j.dump(1) + "\n";
}

std::string write_report_html(const ReportDocuments& d) {
  const json model = json::parse(d.model_json);
  const json c = json::parse(d.classification_json);
  const bool has_mesh = !d.mesh_json.empty(), has_tp = !d.toolpath_json.empty();
  const json mesh = has_mesh ? json::parse(d.mesh_json) : json();
  const json tp = has_tp ? json::parse(d.toolpath_json) : json();
  json flip = model.value("flip_normals", false);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<title>regionmill report: " << esc(model.at("file").get<std::string>()) << "</title>\n"
    << kStyle << "</head>\n<body>\n"
    << "<h1>Certified classification report</h1>\n<p class=\"lead\"><code>"
    << esc(model.at("file").get<std::string>()) << "</code>: " << model.at("surfaces").size()
    << " surface(s), " << esc(model.value("generator", std::string("regionmill")))
    << (flip.get<bool>() ? ", normals reversed" : "")
    << ". Every number below is a field of one of the embedded JSON documents (<a "
       "href=\"#sources\">Sources</a>); "
       "the column <i>field</i> names it.</p>\n"
    << "<p>Contents: <a href=\"#model\">Model</a> · <a href=\"#pictures\">Pictures</a> · <a "
       "href=\"#certified\">What certified means</a> · <a href=\"#regions\">Regions</a> · <a "
       "href=\"#curves\">Parabolic curves</a> · <a href=\"#certificates\">Certificates</a> · "
    << (has_mesh ? "<a href=\"#mesh\">Mesh</a> · " : "")
    << (has_tp ? "<a href=\"#toolpath\">Toolpath</a> · "
               : "<a href=\"#no-toolpath\">Toolpath (none)</a> · ")
    << "<a href=\"#sources\">Sources</a></p>\n";
  h << model_section(model);
  h << "<h2 id=\"pictures\">Pictures</h2>\n";
  if (d.mesh_svg.empty())
    h << "<p class=\"absent\" id=\"no-3d-views\">No 3-D views and no mesh section: <code>"
      << esc(d.made_by)
      << "</code> wrote this report from the results it had computed, which include no "
         "tessellation. "
         "<code>regionmill report</code> adds the 3-D views of the tagged mesh and its "
         "cross-check.</p>\n";
  else
    h << figure(d.mesh_svg,
                "3-D orthographic views of the mesh coloured by region (flat shading, painter's "
                "algorithm), "
                "parabolic curves of the region map in black (see <a href=\"#mesh\">Mesh</a>).");
  h << figure(d.regions_svg,
              "Parameter-domain region map, one panel per surface (u to the right, v up): regions "
              "by colour, "
              "parabolic curves thick, singular points marked (<code>regions.svg</code> of "
              "<code>classify --out</code>).");
  h << certified_section(c, has_mesh ? &mesh : nullptr, has_tp ? &tp : nullptr);
  h << region_section(c) << curves_section(c) << certificate_section(c);
  if (has_mesh) h << mesh_section(mesh);
  if (!has_tp)
    h << "<h2 id=\"no-toolpath\">Toolpath</h2>\n<p class=\"absent\">No toolpath: <code>"
      << esc(d.made_by)
      << "</code> planned none, so this report has no toolpath tables, checks or picture. "
         "<code>regionmill mill SURFACE --tool-radius R --scallop H --report --out DIR</code> "
         "(or <code>regionmill report SURFACE --tool-radius R --scallop H</code>) reports "
         "one.</p>\n";
  else {
    h << toolpath_section(tp);
    if (!d.toolpath_svg.empty())
      h << figure(
          d.toolpath_svg,
          "Toolpath in each surface's parameter domain over the region map: flat-end passes solid, "
          "ball-end passes dashed (<code>toolpath.svg</code> of <code>mill --out</code>).");
  }
  h << "<h2 id=\"sources\">Sources</h2>\n<p>The documents this report was made from, verbatim, in "
       "<code>&lt;script type=\"application/json\"&gt;</code> blocks (never executed; in a saved "
       "copy, "
       "extract them by id). <code>\\/</code> in them is JSON for "
       "<code>/</code>.</p>\n<details><summary>Embedded "
       "documents</summary>\n<table>\n<tr><th>id</th><th>document</th><th>bytes</th></tr>\n";
  struct Doc {
    const char *id, *name;
    const std::string* text;
  };
  const Doc docs[] = {{"model-json", "model", &d.model_json},
                      {"classification-json", "classification.json", &d.classification_json},
                      {"mesh-json", "mesh.json", &d.mesh_json},
                      {"toolpath-json", "report.json", &d.toolpath_json}};
  for (const Doc& x : docs)
    if (!x.text->empty())
      h << "<tr><td><code>" << x.id << "</code></td><td>" << x.name << "</td><td class=\"num\">"
        << x.text->size() << "</td></tr>\n";
  h << "</table>\n</details>\n";
  for (const Doc& x : docs)
    if (!x.text->empty()) h << embed_json(x.id, x.name, *x.text);
  h << "</body>\n</html>\n";
  return h.str();
}

// ---------------------------------------------------------------------------------------
// The 3-D view.

namespace {

std::array<int, 3> parse_colour(const std::string& c) {
  auto hex = [&](char x) -> int {
    if (x >= '0' && x <= '9') return x - '0';
    if (x >= 'a' && x <= 'f') return x - 'a' + 10;
    if (x >= 'A' && x <= 'F') return x - 'A' + 10;
    throw ArgumentError("mesh view: colour '" + c + "' is not #rrggbb");
  };
  if (c.size() != 7 || c[0] != '#')
    throw ArgumentError("mesh view: colour '" + c + "' is not #rrggbb");
  return {hex(c[1]) * 16 + hex(c[2]), hex(c[3]) * 16 + hex(c[4]), hex(c[5]) * 16 + hex(c[6])};
}

std::string colour_text(const std::array<int, 3>& c, double s) {
  char b[8];
  auto ch = [&](int v) { return std::clamp(static_cast<int>(std::lround(v * s)), 0, 255); };
  std::snprintf(b, sizeof b, "#%02x%02x%02x", ch(c[0]), ch(c[1]), ch(c[2]));
  return b;
}

}  // namespace

std::string write_mesh_view_svg(const std::vector<MeshViewTriangle>& triangles,
                                const std::vector<std::vector<Vec3>>& polylines,
                                const MeshViewOptions& o) {
  if (o.view_size <= 0 || o.views.empty())
    throw ArgumentError("mesh view: no views or view_size <= 0");
  const std::array<int, 3> curve = parse_colour(o.curve_colour);
  std::vector<std::array<int, 3>> fills(triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) fills[i] = parse_colour(triangles[i].colour);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const MeshViewTriangle& t : triangles)
    for (const Vec3& p : t.p) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  for (const auto& pl : polylines)
    for (const Vec3& p : pl) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const bool empty = !(lo.x() <= hi.x());
  const Vec3 centre = empty ? Vec3::Zero() : Vec3(0.5 * (lo + hi));
  const int n = static_cast<int>(o.views.size());
  struct Frame {
    Vec3 d, right, up;
    double scale = 1, cx = 0, cy = 0;  // projected box centre
  };
  // Each view is fitted to the projected box of the model: one scale for all views (so
  // they compare), the panel as tall as the tallest view needs.
  std::vector<Frame> frames(static_cast<std::size_t>(n));
  double scale = std::numeric_limits<double>::infinity(), tallest = 0;
  for (int k = 0; k < n; ++k) {
    Frame& f = frames[static_cast<std::size_t>(k)];
    f.d = o.views[static_cast<std::size_t>(k)].normalized();
    f.right = Vec3::UnitZ().cross(f.d);
    if (f.right.norm() < 1e-9) f.right = Vec3::UnitX();
    f.right.normalize();
    f.up = f.d.cross(f.right);
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    auto add = [&](const Vec3& p) {
      const double x = (p - centre).dot(f.right), y = (p - centre).dot(f.up);
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    };
    for (const MeshViewTriangle& t : triangles)
      for (const Vec3& p : t.p) add(p);
    for (const auto& pl : polylines)
      for (const Vec3& p : pl) add(p);
    if (!(x0 <= x1)) x0 = y0 = -1, x1 = y1 = 1;
    f.cx = 0.5 * (x0 + x1), f.cy = 0.5 * (y0 + y1);
    const double w = std::max(x1 - x0, 1e-300), h = std::max(y1 - y0, 1e-300);
    scale = std::min({scale, 0.92 * o.view_size / w, 0.92 * o.view_size / h});
    tallest = std::max(tallest, h);
  }
  const int view_height = static_cast<int>(std::ceil(scale * tallest / 0.92)) + 8;
  const int top = o.title.empty() ? 10 : 34, label = 22, legend = o.legend.empty() ? 0 : 26;
  const int width = n * o.view_size, height = top + label + view_height + legend;
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << " " << height
    << "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (!o.title.empty())
    s << "<text x=\"12\" y=\"22\" font-size=\"15\">" << esc(o.title) << "</text>\n";
  char buf[160];
  for (int k = 0; k < n; ++k) {
    const Frame& f = frames[static_cast<std::size_t>(k)];
    const Vec3 &d = f.d, &right = f.right, &up = f.up;
    const Vec3 light = (d + 0.4 * up + 0.25 * right).normalized();
    const double ox = k * o.view_size + 0.5 * o.view_size, oy = top + label + 0.5 * view_height;
    auto px = [&](const Vec3& p) { return ox + scale * ((p - centre).dot(right) - f.cx); };
    auto py = [&](const Vec3& p) { return oy - scale * ((p - centre).dot(up) - f.cy); };
    const double radius = empty ? 1.0 : std::max(0.5 * (hi - lo).norm(), 1e-300);
    // Primitives back to front: triangles (index >= 0) and segments (encoded as -1 - index).
    struct Prim {
      double depth;
      long id;
      int seg;
    };
    std::vector<Prim> prims;
    prims.reserve(triangles.size());
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      const auto& t = triangles[i].p;
      prims.push_back({((t[0] + t[1] + t[2]) / 3 - centre).dot(d), static_cast<long>(i), -1});
    }
    const double bias = 0.01 * radius;
    for (std::size_t i = 0; i < polylines.size(); ++i)
      for (std::size_t j = 0; j + 1 < polylines[i].size(); ++j)
        prims.push_back({(0.5 * (polylines[i][j] + polylines[i][j + 1]) - centre).dot(d) + bias,
                         -1 - static_cast<long>(i), static_cast<int>(j)});
    std::stable_sort(prims.begin(), prims.end(),
                     [](const Prim& a, const Prim& b) { return a.depth < b.depth; });
    s << "<g>\n";
    const std::string curve_text = colour_text(curve, 1.0);
    for (const Prim& p : prims) {
      if (p.id >= 0) {
        const auto& t = triangles[static_cast<std::size_t>(p.id)].p;
        const Vec3 nrm = (t[1] - t[0]).cross(t[2] - t[0]);
        const double len = nrm.norm();
        const double shade = 0.35 + 0.65 * (len > 0 ? std::fabs(nrm.dot(light)) / len : 0.5);
        const std::string c = colour_text(fills[static_cast<std::size_t>(p.id)], shade);
        std::snprintf(buf, sizeof buf,
                      "<polygon points=\"%.1f,%.1f %.1f,%.1f %.1f,%.1f\" fill=\"%s\" stroke=\"%s\" "
                      "stroke-width=\"0.4\"/>\n",
                      px(t[0]), py(t[0]), px(t[1]), py(t[1]), px(t[2]), py(t[2]), c.c_str(),
                      c.c_str());
        s << buf;
      } else {
        const auto& pl = polylines[static_cast<std::size_t>(-1 - p.id)];
        const Vec3 &a = pl[static_cast<std::size_t>(p.seg)],
                   &b = pl[static_cast<std::size_t>(p.seg) + 1];
        std::snprintf(buf, sizeof buf,
                      "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
                      "stroke-width=\"1.6\" stroke-linecap=\"round\"/>\n",
                      px(a), py(a), px(b), py(b), curve_text.c_str());
        s << buf;
      }
    }
    s << "</g>\n";
    const std::string name =
        k < static_cast<int>(o.view_names.size()) ? o.view_names[static_cast<std::size_t>(k)] : "";
    std::snprintf(buf, sizeof buf, "<text x=\"%d\" y=\"%d\" font-size=\"13\" fill=\"#333\">",
                  k * o.view_size + 12, top + 14);
    s << buf << esc(name.empty() ? "view " + std::to_string(k + 1) : name)
      << " (direction to the eye " << shown(d.x()) << ", " << shown(d.y()) << ", " << shown(d.z())
      << ")</text>\n";
  }
  for (std::size_t i = 0; i < o.legend.size(); ++i) {
    const std::string c = colour_text(parse_colour(o.legend[i].first), 1.0);
    const int x = 12 + static_cast<int>(i) * 130, y = height - 18;
    std::snprintf(
        buf, sizeof buf,
        "<rect x=\"%d\" y=\"%d\" width=\"12\" height=\"12\" fill=\"%s\" stroke=\"#555\"/>", x, y,
        c.c_str());
    s << buf << "<text x=\"" << x + 17 << "\" y=\"" << y + 11 << "\" font-size=\"13\">"
      << esc(o.legend[i].second) << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace regionmill
