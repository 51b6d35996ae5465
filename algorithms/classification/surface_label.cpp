#include <regionmill/classification/surface_label.h>

namespace regionmill {

const char* to_string(SurfaceLabel l) {
  switch (l) {
    case SurfaceLabel::Convex:
      return "convex";
    case SurfaceLabel::Concave:
      return "concave";
    case SurfaceLabel::Saddle:
      return "saddle";
    case SurfaceLabel::Parabolic:
      return "parabolic";
    case SurfaceLabel::Developable:
      return "developable";
    case SurfaceLabel::Flat:
      return "flat";
    case SurfaceLabel::Degenerate:
      return "degenerate";
  }
  return "degenerate";
}

}  // namespace regionmill
