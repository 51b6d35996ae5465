#pragma once
// A model: the surfaces of one input file, in file order.
#include <optional>
#include <string>
#include <vector>

#include <regionmill/kernel/analytic_form.h>
#include <regionmill/kernel/nurbs_surface.h>

namespace regionmill {

/// A closed trimming polygon in the surface's (u, v) domain. Loops are oriented so
/// that the trimmed face lies to their left: outer boundaries counter-clockwise,
/// holes clockwise. The last point is not repeated.
struct TrimLoop {
  std::vector<Vec2> uv;
  bool outer = true;
};

struct ModelSurface {
  std::string name;
  NurbsSurface surface;
  /// Reverse the normal n = S_u x S_v so that it points to the side the tool comes from.
  bool flip_normal = false;
  /// Trimming loops; empty means the whole (u, v) rectangle is the face.
  std::vector<TrimLoop> trims;
  /// Where the surface came from, for messages and reports (e.g. "STEP #29
  /// B_SPLINE_SURFACE_WITH_KNOTS", "IGES entity 128 at DE 17"); empty for native formats.
  std::string origin;
  /// The exact definition `surface` is a rational copy of (CAD faces on elementary
  /// surfaces; set by the CAD reader only). Its closed form decides the face's labels.
  std::optional<AnalyticForm> analytic;
};

/// The range of model sizes the toolpath stages and the CLI work in: the smallest
/// control-box diagonal (tolerances, mesh and tool sizes are fractions of it; a model of
/// every control point at one place has size 0) and the largest coordinate magnitude
/// (areas, squared distances and the planner's curvature bounds, products of up to eight
/// coordinates, leave the double range beyond: a part 1e150 across had null areas, one
/// 1e50 across planned without end). Point labels and the region map are certified at any
/// scale (exact fallback); only their areas overflow beyond about 1e75.
constexpr double kMinModelSize = 1e-30;
constexpr double kMaxModelCoordinate = 1e30;

struct Model {
  std::string units = "mm";
  std::vector<ModelSurface> surfaces;
  /// The surfaces' flip_normal make every normal point out of the solid they bound: the
  /// orientation of a B-rep (STEP, BREP). false: the normals are as the surfaces happen
  /// to be parametrised (IGES surfaces, .bpt, surface JSON).
  bool oriented = false;
  /// Box of all control points.
  /// @throws ArgumentError when there are no surfaces
  Box3 control_box() const;
};

/// Is the model within [kMinModelSize, kMaxModelCoordinate]? Else what is wrong, in words.
/// @pre the model has surfaces
std::optional<std::string> model_size_problem(const Model& model);

}  // namespace regionmill
