#include "apps/commands.h"

#include "apps/mesh.h"

#include <algorithm>
#include <ostream>

#include "io/input_error.h"
#include "io/points_csv.h"
#include "io/surface_reader.h"

namespace regionmill::cli {

namespace {
std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

/// classify with --faces. classify itself loads the whole file (apps/classify.cpp
/// reads it with read_model), so here the selection is checked against the file and
/// every --points row must name a selected face; the rows keep their file indices.
/// The region map (no --points) does not take --faces until classify loads through
/// load_model.
int run_classify_selected(const ParsedArgs& args, std::ostream& out, std::ostream& err) {
  if (!args.value("--faces")) return run_classify(args, out, err);
  const std::string* csv = args.value("--points");
  if (!csv)
    throw UsageError("--faces selects rows of --points CSV; no region map of selected faces yet",
                     "classify");
  const LoadedModel m = load_model(args);
  for (const ParamPoint& p : read_points_csv(*csv)) {
    // Negative indices are the row check's business (it names the problem better).
    if (p.surface < 0 || static_cast<std::size_t>(p.surface) >= m.file_count) continue;
    if (!std::binary_search(m.index.begin(), m.index.end(), static_cast<std::size_t>(p.surface)))
      throw InputError(*csv, line_place(p.line),
                       "surface " + std::to_string(p.surface) + " is not among the faces --faces " +
                           *m.selection + " selects");
  }
  return run_classify(args, out, err);
}
}  // namespace

OptionSpec faces_option() {
  return {"--faces", "LIST",
          "work on these faces only: indices and ranges like 0,3,5-9 (the surface\n"
          "index is the face's place in the file; outputs keep it)"};
}

LoadedModel load_model(const ParsedArgs& args) {
  const std::string& path = args.positionals.at(0);
  const std::string* text = args.value("--faces");
  const std::string command = args.command ? args.command->name : "";
  // A bad list is a usage error, reported before a large file is read.
  const std::vector<FaceRange> ranges =
      text ? parse_face_list(*text, command) : std::vector<FaceRange>{};
  LoadedModel out;
  Model all;
  std::vector<CadFace> cad;
  if (const std::optional<CadFormat> format = cad_format_for_path(path)) {
    CadModel c = read_cad_model(path, *format);
    all = std::move(c.model);
    cad = std::move(c.faces);
  } else {
    all = read_model(path);
  }
  out.file_count = all.surfaces.size();
  out.selection = text;
  if (text) {
    out.index = select_faces(ranges, out.file_count, path, command);
  } else {
    out.index.resize(out.file_count);
    for (std::size_t k = 0; k < out.file_count; ++k) out.index[k] = k;
  }
  out.model.units = all.units;
  for (std::size_t k : out.index) {
    out.model.surfaces.push_back(std::move(all.surfaces[k]));
    if (!cad.empty()) out.cad.push_back(std::move(cad[k]));
  }
  return out;
}

const std::vector<OptionSpec>& common_options() {
  static const std::vector<OptionSpec> options = {
      {"--help", "", "show this help and exit"},
      {"--version", "", "print the version and exit"},
      {"--flip-normals", "", "reverse every surface's normal (XOR with its own flip_normal)"},
      {"--quiet", "", "no notes or progress on standard error (errors still are)"},
  };
  return options;
}

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {{"info",
        {"SURFACE"},
        {faces_option()},
        "JSON summary of a surface file",
        "Prints a JSON summary of SURFACE on standard output: units, and per surface its\n"
        "index, name, origin (for STEP/IGES/BREP: the face, its entity and OCCT surface\n"
        "type), degrees, control point and knot counts, whether it is rational, its\n"
        "Bezier patch counts, flip_normal, its trims (loop count, area of the trimmed\n"
        "(u, v) domain) and the box of its control points; plus the box of the listed\n"
        "surfaces."},
       run_info},
      {{"classify",
        {"SURFACE"},
        {{"--points", "CSV",
          "classify the points listed in CSV: a header row naming the columns\n"
          "surface, u, v (any order; other columns ignored), '#' lines are comments"},
         {"--tolerance", "T", "region map: smallest cell, relative to each Bezier patch (default 1e-4)"},
         {"--out", "DIR", "region map: write classification.json, regions.svg, parabolic.obj to DIR"},
         faces_option()},
        "certified curvature class of surface points",
        "With --points CSV, prints one CSV row per input point on standard output:\n"
        "  surface,u,v,x,y,z,K,label,certificate\n"
        "where label is convex, concave, saddle, parabolic, developable, flat or degenerate\n"
        "and certificate says which arithmetic proved it (interval or exact). Labels are\n"
        "never guessed: every sign is decided rigorously. With --faces, every row must\n"
        "name a selected face."},
       run_classify_selected},
      {{"example",
        {"NAME"},
        {},
        "write an exact analytic example surface as JSON",
        "Prints the analytic surface NAME as surface JSON on standard output. NAME is one of:\n"
        "  " +
            join(example_names(), ", ") +
            "\nWith --flip-normals the surface is written with flip_normal true."},
       run_example},
      {{"mesh",
        {"SURFACE"},
        {{"--chordal", "T", "chordal tolerance relative to the control-box diagonal (default 1e-3)"},
         {"--out", "DIR", "write mesh.ply, parabolic.obj and mesh.json to DIR"}},
        "tagged triangle mesh, split along the parabolic curves",
        "Tessellates SURFACE into a triangle mesh (CGAL Surface_mesh) with certified\n"
        "curvature labels per vertex and one region per face, split along K = 0, and\n"
        "cross-checks it against the symbolic region map. Prints a summary, or with\n"
        "--out DIR writes mesh.ply (per-face region colour, per-vertex K), parabolic.obj\n"
        "and mesh.json."},
       run_mesh},
  };
  return table;
}

}  // namespace regionmill::cli
