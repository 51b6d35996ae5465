#pragma once
// A model: the surfaces of one input file, in file order.
#include <string>
#include <vector>

#include "kernel/nurbs_surface.h"

namespace regionmill {

struct ModelSurface {
  std::string name;
  NurbsSurface surface;
  /// Reverse the normal n = S_u x S_v so that it points to the side the tool comes from.
  bool flip_normal = false;
};

struct Model {
  std::string units = "mm";
  std::vector<ModelSurface> surfaces;
  /// Box of all control points. @pre !surfaces.empty()
  Box3 control_box() const;
};

}  // namespace regionmill
