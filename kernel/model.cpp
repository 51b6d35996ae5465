#include <regionmill/kernel/model.h>

#include <regionmill/kernel/error.h>

namespace regionmill {

Box3 Model::control_box() const {
  if (surfaces.empty()) throw ArgumentError("Model::control_box: the model has no surfaces");
  Box3 b = surfaces.front().surface.control_box();
  for (const ModelSurface& s : surfaces) {
    const Box3 c = s.surface.control_box();
    b.lo = b.lo.cwiseMin(c.lo);
    b.hi = b.hi.cwiseMax(c.hi);
  }
  return b;
}

}  // namespace regionmill
