#include <regionmill/kernel/bezier_patch.h>

#include <regionmill/kernel/nurbs_error.h>

namespace regionmill {

int nonempty_span(const KnotVector& kv, int a) {
  int k = 0;
  for (int s = kv.degree(); s < kv.count(); ++s) {
    if (!(kv[s] < kv[s + 1])) continue;
    if (k == a) return s;
    ++k;
  }
  throw NurbsError(NurbsRule::Parameter, "Bezier span index " + std::to_string(a) +
                                             " out of range (" + std::to_string(k) + " spans)");
}

}  // namespace regionmill
