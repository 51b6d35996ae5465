#include <regionmill/toolpath/toolpath.h>

namespace regionmill {

const char* to_string(ToolKind k) {
  return k == ToolKind::Flat ? "flat" : "ball";
}

const char* to_string(PassReason r) {
  switch (r) {
    case PassReason::Convex:
      return "convex";
    case PassReason::Concave:
      return "concave";
    case PassReason::Saddle:
      return "saddle";
    case PassReason::NearParabolic:
      return "near-parabolic";
    case PassReason::Developable:
      return "developable";
    case PassReason::Flat:
      return "flat";
    case PassReason::Parabolic:
      return "parabolic";
    case PassReason::Undecided:
      return "undecided";
    case PassReason::Unreachable:
      return "unreachable";
    case PassReason::Interference:
      return "interference";
    case PassReason::Inaccessible:
      return "inaccessible";
  }
  return "undecided";
}

double Pass::length() const {
  double l = 0;
  for (std::size_t i = 1; i < cl.size(); ++i) l += (cl[i].tip - cl[i - 1].tip).norm();
  return l;
}

double Pass::cc_length() const {
  double l = 0;
  for (std::size_t i = 1; i < cc.size(); ++i) l += (cc[i] - cc[i - 1]).norm();
  return l;
}

}  // namespace regionmill
