#include <regionmill/kernel/nurbs_error.h>

namespace regionmill {

const char* to_string(NurbsRule rule) {
  switch (rule) {
    case NurbsRule::Degree:
      return "invalid degree";
    case NurbsRule::Count:
      return "count mismatch";
    case NurbsRule::KnotOrder:
      return "decreasing knots";
    case NurbsRule::KnotMultiplicity:
      return "knot multiplicity too high";
    case NurbsRule::KnotClamping:
      return "knot vector not clamped";
    case NurbsRule::NonFinite:
      return "non-finite value";
    case NurbsRule::Weight:
      return "non-positive weight";
    case NurbsRule::Parameter:
      return "parameter outside the domain";
    case NurbsRule::Size:
      return "too many control points";
    case NurbsRule::Magnitude:
      return "value beyond the supported magnitude";
  }
  return "invalid NURBS";
}

}  // namespace regionmill
