#include <regionmill/io/classification_json.h>

#include <nlohmann/json.hpp>

#include <stdexcept>

#include <regionmill/kernel/error.h>

namespace regionmill {

namespace {

using nlohmann::json;
using ordered = nlohmann::ordered_json;

ordered area_entry(double a, double total) {
  return ordered{{"area", a}, {"fraction", total > 0 ? a / total : 0.0}};
}

ordered regions(const RegionTotals& t) {
  const double total = t.total();
  ordered r;
  r["convex"] = area_entry(t.convex, total);
  r["concave"] = area_entry(t.concave, total);
  r["saddle"] = area_entry(t.saddle, total);
  r["developable"] = area_entry(t.developable, total);
  r["flat"] = area_entry(t.flat, total);
  r["undecided"] = area_entry(t.undecided, total);
  r["developable_bends_away"] = area_entry(t.developable_bends_away, total);
  r["total_area"] = total;
  return r;
}

ordered vec(const Vec2& v) {
  return ordered::array({v.x(), v.y()});
}
ordered vec(const Vec3& v) {
  return ordered::array({v.x(), v.y(), v.z()});
}

}  // namespace

std::string write_classification_json(const Model& model, const RegionMap& map,
                                      const ClassificationInfo& info) {
  if (!info.file_index.empty() && info.file_index.size() != model.surfaces.size())
    throw ArgumentError("classification.json: file_index needs one entry per model surface");
  // A model surface's index in the file (the region map numbers the model's surfaces).
  auto file_index = [&](long i) -> long {
    if (info.file_index.empty() || i < 0 || static_cast<std::size_t>(i) >= info.file_index.size())
      return i;
    return static_cast<long>(info.file_index[static_cast<std::size_t>(i)]);
  };
  ordered j;
  j["format"] = "regionmill-classification";
  j["version"] = 1;
  j["file"] = info.file;
  if (!info.faces.empty()) j["faces"] = info.faces;
  j["units"] = model.units;
  j["tolerance"] = info.options.tolerance;
  j["chord_tolerance"] = info.options.chord_tolerance;
  j["regions"] = regions(map.totals);
  ordered curves = ordered::array();
  for (const ParabolicCurve& c : map.curves) {
    ordered cj;
    cj["surface"] = c.surface.empty() ? -1 : file_index(c.surface.front());
    ordered uv = ordered::array(), xyz = ordered::array(), vs = ordered::array();
    for (std::size_t i = 0; i < c.uv.size(); ++i) {
      uv.push_back(vec(c.uv[i]));
      xyz.push_back(vec(c.xyz[i]));
      vs.push_back(file_index(c.surface[i]));
    }
    cj["kind"] = to_string(c.kind);
    cj["closed"] = c.closed;
    cj["length"] = c.length;
    cj["topology_certified"] = c.topology_certified;
    cj["band"] = c.band;
    cj["vertex_surface"] = std::move(vs);
    cj["uv"] = std::move(uv);
    cj["xyz"] = std::move(xyz);
    curves.push_back(std::move(cj));
  }
  j["parabolic_curves"] = std::move(curves);
  ordered sing = ordered::array();
  for (const SingularPoint& p : map.singular_points)
    sing.push_back(ordered{{"surface", file_index(p.surface)},
                           {"kind", to_string(p.kind)},
                           {"uv", vec(p.uv)},
                           {"xyz", vec(p.xyz)},
                           {"size", p.size}});
  j["singular_points"] = std::move(sing);
  const RegionStats& s = map.stats;
  j["certificates"] = ordered{{"cells", s.cells},
                              {"interval", s.interval},
                              {"exact", s.exact},
                              {"undecided", s.undecided},
                              {"strips", s.strips},
                              {"exact_edge_proofs", s.exact_edge_proofs},
                              {"undecided_area", map.totals.undecided},
                              {"largest_undecided_cell", s.largest_undecided},
                              {"exact_skipped", s.exact_skipped},
                              {"nodes_skipped", s.nodes_skipped},
                              {"patches", s.patches},
                              {"developable_patches", s.developable_patches},
                              {"flat_patches", s.flat_patches},
                              {"analytic_surfaces", s.analytic_surfaces},
                              {"analytic_patches", s.analytic_patches},
                              {"patches_outside_trims", s.patches_outside},
                              {"cells_outside_trims", s.cells_outside}};
  ordered surfaces = ordered::array();
  for (std::size_t i = 0; i < model.surfaces.size() && i < map.per_surface.size(); ++i) {
    // What the labels rest on: the closed form of an analytic face, or the B-spline.
    const bool analytic = i < map.basis.size() && map.basis[i].has_value();
    surfaces.push_back(
        ordered{{"index", file_index(static_cast<long>(i))},
                {"name", model.surfaces[i].name},
                {"regions", regions(map.per_surface[i])},
                {"basis", analytic ? std::string("analytic ") + to_string(*map.basis[i])
                                   : std::string("bspline")}});
  }
  j["surfaces"] = std::move(surfaces);
  j["timing"] = ordered{{"seconds", s.seconds}};
  return j.dump(1) + "\n";
}

}  // namespace regionmill
