#include <regionmill/kernel/model.h>

#include <algorithm>
#include <sstream>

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

std::optional<std::string> model_size_problem(const Model& model) {
  const Box3 box = model.control_box();
  const double big = std::max(box.lo.cwiseAbs().maxCoeff(), box.hi.cwiseAbs().maxCoeff());
  std::ostringstream m;
  if (big > kMaxModelCoordinate) {
    m << "the model has a control point coordinate of magnitude " << big << ", beyond the "
      << kMaxModelCoordinate << " its toolpath stages work to (scale the model)";
    return m.str();
  }
  if (!(box.diagonal() >= kMinModelSize)) {
    // The extent, not the diagonal: a subnormal box's squared diagonal is 0.
    m << "the model's control box is " << (box.hi - box.lo).cwiseAbs().maxCoeff()
      << " model units across, below the " << kMinModelSize
      << " its tolerances need (scale the model, or check that its control points do not all "
         "coincide)";
    return m.str();
  }
  return std::nullopt;
}

}  // namespace regionmill
