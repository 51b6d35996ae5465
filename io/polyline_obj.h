#pragma once
// Polylines as Wavefront OBJ (v / l records), e.g. parabolic.obj.
#include <string>
#include <vector>

#include <regionmill/classification/region_map.h>

namespace regionmill {

/// Each curve becomes one `l` record (closed curves repeat their first vertex); a
/// comment line before it names its kind and surfaces.
std::string write_parabolic_obj(const std::vector<ParabolicCurve>& curves);

}  // namespace regionmill
