#pragma once
// report.html of `regionmill report` (docs/report.md): one self-contained HTML
// file (inline CSS, inline SVG, no scripts, nothing fetched from the network) that shows
// the certified classification of a model and, when milled, its toolpath. Every number
// in it is read back out of the JSON documents it is made from (classification.json,
// report.json of `mill`, a mesh.json-like summary of the 3-D view's mesh, a model
// summary), each table names the fields it shows, and the documents are embedded
// verbatim in <script type="application/json"> blocks.
//
// The writer computes nothing itself: the numbers come from the documents, the pictures
// from the SVG writers (io/regions_svg.h, io/toolpath_svg.h) and write_mesh_view_svg.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/model.h>

namespace regionmill {

/// The documents a report is made from; the optional ones are empty when absent.
struct ReportDocuments {
  /// Model summary (format "regionmill-report-model"): file, units, file_surfaces,
  /// faces[], flip_normals, generator, surfaces[] with index, name, degree,
  /// control_points, patches, flip_normal; control_box.{min,max,diagonal}.
  std::string model_json;
  std::string classification_json;  ///< write_classification_json, as `classify --out`
  std::string regions_svg;          ///< write_regions_svg
  std::string mesh_json;            ///< optional: the 3-D view's mesh (mesh.json's field names)
  std::string mesh_svg;             ///< optional: write_mesh_view_svg
  std::string toolpath_json;        ///< optional: write_toolpath_json, as `mill --out`
  std::string toolpath_svg;         ///< optional: write_toolpath_svg
  /// The command that wrote the report ("regionmill report", "regionmill classify
  /// --report", ...): named where the report says what it does not contain (no 3-D
  /// views without mesh_json / mesh_svg, no toolpath without toolpath_json).
  std::string made_by = "regionmill report";
};

/// The report. Sections whose documents are absent are replaced by a paragraph saying
/// so (ids "no-3d-views", "no-toolpath"), never by empty pictures or tables.
/// @throws nlohmann::json::exception (a std::exception) for documents that
/// are not JSON or lack a field the report shows.
std::string write_report_html(const ReportDocuments& documents);

/// The model summary document of ReportDocuments::model_json.
/// @param faces per model surface its index in the file
/// @param flip_normals whether --flip-normals was given
/// @param generator the program and version that made the report
std::string write_report_model_json(const Model& model, const std::string& file,
                                    std::size_t file_surfaces,
                                    const std::vector<std::size_t>& faces, bool flip_normals,
                                    const std::string& generator = "regionmill");

/// One triangle of the 3-D view, with its fill colour ("#rrggbb").
struct MeshViewTriangle {
  std::array<Vec3, 3> p;
  std::string colour;
};

struct MeshViewOptions {
  int view_size = 520;  ///< px, width and height of one view
  /// Directions from the model towards the eye, one view each (normalised by the writer).
  std::vector<Vec3> views = {Vec3(1, -1.4, 1.1), Vec3(-1, 1.4, -0.9)};
  std::vector<std::string> view_names = {"from front, above", "from behind, below"};
  std::string curve_colour = "#111111";
  std::string title;
  /// Legend entries (colour "#rrggbb", text) drawn below the views.
  std::vector<std::pair<std::string, std::string>> legend;
};

/// Orthographic views of the triangles (all at one scale, each fitted to the model's
/// projected box), painter's algorithm (primitives sorted back to
/// front by the depth of their centroid), flat shading by |n . light|, with the polylines
/// (the parabolic curves) drawn as dark segments sorted among the faces, nudged towards
/// the eye so that the visible ones lie on top of the faces they run on.
/// @throws ArgumentError for view_size <= 0, no views, or a colour that is not
///         "#rrggbb"
std::string write_mesh_view_svg(const std::vector<MeshViewTriangle>& triangles,
                                const std::vector<std::vector<Vec3>>& polylines,
                                const MeshViewOptions& options = {});

}  // namespace regionmill
