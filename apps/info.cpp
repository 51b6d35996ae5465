// `regionmill info SURFACE [--faces LIST]`
#include <algorithm>
#include <nlohmann/json.hpp>
#include <ostream>

#include <regionmill/kernel/trim_loops.h>
#include "commands.h"

namespace regionmill::cli {

namespace {

// ordered_json keeps the keys in the order written here, which reads better than sorted.
using json = nlohmann::ordered_json;

/// Pretty JSON with arrays of numbers and strings on one line: a box or a degree pair
/// reads as [0.0, -1.5, 2.4], not as five lines.
void pretty(const json& j, std::string& out, int indent) {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  // File names need not be UTF-8; replace bad bytes rather than fail.
  auto text = [](const json& v) { return v.dump(-1, ' ', false, json::error_handler_t::replace); };
  if (j.is_object() && !j.empty()) {
    out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      out += (first ? "" : ",\n") + pad + text(it.key()) + ": ";
      pretty(it.value(), out, indent + 2);
      first = false;
    }
    out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "}";
  } else if (j.is_array() && !j.empty() &&
             std::any_of(j.begin(), j.end(), [](const json& e) { return e.is_structured(); })) {
    out += "[\n";
    for (std::size_t k = 0; k < j.size(); ++k) {
      out += (k ? ",\n" : "") + pad;
      pretty(j[k], out, indent + 2);
    }
    out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "]";
  } else if (j.is_array()) {
    out += "[";
    for (std::size_t k = 0; k < j.size(); ++k) out += (k ? ", " : "") + text(j[k]);
    out += "]";
  } else {
    out += text(j);
  }
}

json box_json(const Box3& b) {
  return {{"min", {b.lo.x(), b.lo.y(), b.lo.z()}}, {"max", {b.hi.x(), b.hi.y(), b.hi.z()}}};
}

/// How model parameters relate to OCCT's (CAD faces only).
std::string parameters_text(const CadFace& f) {
  if (f.u.identity() && f.v.identity()) return "occt";
  // The reader's file comment (io/cad_reader.h) gives the map.
  return std::string(f.u.identity()   ? "v"
                     : f.v.identity() ? "u"
                                      : "u, v") +
         ": rational arcs, OCCT's angle at the knots";
}

}  // namespace

int run_info(const ParsedArgs& args, std::ostream& out, std::ostream& /*err*/) {
  const std::string& path = args.positionals.at(0);
  const LoadedModel loaded = load_model(args);
  const Model& model = loaded.model;
  const bool flip_all = args.has("--flip-normals");
  json surfaces = json::array();
  for (std::size_t i = 0; i < model.surfaces.size(); ++i) {
    const ModelSurface& ms = model.surfaces[i];
    const NurbsSurface& s = ms.surface;
    json j = {
        // The index in the file, also under --faces: it is what points CSVs name.
        {"index", loaded.index[i]},
        {"name", ms.name},
    };
    if (!ms.origin.empty()) j["origin"] = ms.origin;
    if (!loaded.cad.empty()) {
      const CadFace& f = loaded.cad[i];
      j["type"] = f.occt_type;
      j["converted"] = f.converted;
      j["parameters"] = parameters_text(f);
    }
    j["degree"] = {s.degree_u(), s.degree_v()};
    j["control_points"] = {s.count_u(), s.count_v()};
    j["knots"] = {s.knots_u().size(), s.knots_v().size()};
    j["rational"] = s.rational();
    j["bezier_patches"] = {s.knots_u().span_count(), s.knots_v().span_count()};
    // The normal the rest of the program will use, --flip-normals included.
    j["flip_normal"] = ms.flip_normal != flip_all;
    j["domain"] = {{s.knots_u().front(), s.knots_u().back()},
                   {s.knots_v().front(), s.knots_v().back()}};
    j["trimmed"] = !ms.trims.empty();
    j["trim_loops"] = ms.trims.size();
    // Area of the trimmed (u, v) domain, from the trim polygons (the whole domain
    // when untrimmed): what a (u, v) sampling of the face covers.
    j["uv_area"] = trimmed_uv_area(ms);
    j["control_box"] = box_json(s.control_box());
    surfaces.push_back(std::move(j));
  }
  json summary = {
      {"file", path},
      {"units", model.units},
      // Surfaces in the file; "surfaces" lists the selected ones.
      {"surface_count", loaded.file_count},
  };
  if (loaded.selection) summary["faces"] = *loaded.selection;
  summary["surfaces"] = std::move(surfaces);
  summary["control_box"] = box_json(model.control_box());
  std::string text;
  pretty(summary, text, 0);
  out << text << '\n';
  return 0;
}

}  // namespace regionmill::cli
