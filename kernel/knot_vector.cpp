#include <regionmill/kernel/knot_vector.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <regionmill/kernel/nurbs_error.h>

namespace regionmill {

namespace {
std::string at(int i, double x) {
  std::ostringstream s;
  s.precision(17);
  s << "knot[" << i << "] = " << x;
  return s.str();
}
}  // namespace

KnotVector::KnotVector(int degree, std::vector<double> knots) : p_(degree), t_(std::move(knots)) {
  if (p_ < 1 || p_ > kMaxDegree)
    throw NurbsError(NurbsRule::Degree, "degree " + std::to_string(p_) + " (must be 1.." +
                                            std::to_string(kMaxDegree) + ")");
  // Checked before anything is indexed with an int: a longer vector is no model.
  if (static_cast<long long>(t_.size()) - p_ - 1 > kMaxControlPoints)
    throw NurbsError(NurbsRule::Size,
                     std::to_string(t_.size()) + " knots for degree " + std::to_string(p_) +
                         " give " + std::to_string(t_.size() - p_ - 1) +
                         " control points (at most " + std::to_string(kMaxControlPoints) + ")");
  const int m = static_cast<int>(t_.size());
  if (m < 2 * (p_ + 1))
    throw NurbsError(NurbsRule::Count, std::to_string(m) + " knots for degree " +
                                           std::to_string(p_) + " (need at least " +
                                           std::to_string(2 * (p_ + 1)) + ")");
  for (int i = 0; i < m; ++i)
    if (!std::isfinite(t_[i])) throw NurbsError(NurbsRule::NonFinite, at(i, t_[i]));
  for (int i = 0; i < m; ++i)
    if (std::fabs(t_[i]) > kMaxKnot)
      throw NurbsError(NurbsRule::Magnitude, at(i, t_[i]) + " (knots must lie within +-1e15)");
  for (int i = 1; i < m; ++i)
    if (t_[i] < t_[i - 1])
      throw NurbsError(NurbsRule::KnotOrder, at(i, t_[i]) + " < " + at(i - 1, t_[i - 1]));
  for (int i = 0; i < m;) {
    int j = i;
    while (j < m && t_[j] == t_[i]) ++j;
    if (j - i > p_ + 1)
      throw NurbsError(NurbsRule::KnotMultiplicity,
                       at(i, t_[i]) + " repeats " + std::to_string(j - i) +
                           " times (at most degree+1 = " + std::to_string(p_ + 1) + ")");
    i = j;
  }
  for (int i = 1; i <= p_; ++i) {
    if (t_[i] != t_[0])
      throw NurbsError(NurbsRule::KnotClamping,
                       "first " + std::to_string(p_ + 1) + " knots must be equal; " + at(i, t_[i]));
    if (t_[m - 1 - i] != t_[m - 1])
      throw NurbsError(NurbsRule::KnotClamping, "last " + std::to_string(p_ + 1) +
                                                    " knots must be equal; " +
                                                    at(m - 1 - i, t_[m - 1 - i]));
  }
  if (!(t_[m - 1] > t_[0]))
    throw NurbsError(NurbsRule::KnotOrder, "empty domain: all knots equal " + at(0, t_[0]));
}

int KnotVector::find_span(double u) const {
  const int n = count();
  if (u >= t_[n]) {
    // Last non-empty span: t_s < t_{s+1} = back().
    int s = n - 1;
    while (s > p_ && t_[s] == t_[n]) --s;
    return s;
  }
  if (u <= t_[p_]) {
    int s = p_;
    while (t_[s + 1] == t_[s]) ++s;
    return s;
  }
  // Largest s with t_s <= u, then t_s <= u < t_{s+1}.
  auto it = std::upper_bound(t_.begin() + p_, t_.begin() + n + 1, u);
  return static_cast<int>(it - t_.begin()) - 1;
}

int KnotVector::multiplicity(double u) const {
  return static_cast<int>(std::count(t_.begin(), t_.end(), u));
}

std::vector<double> KnotVector::breakpoints() const {
  std::vector<double> b;
  for (int i = p_; i <= count(); ++i)
    if (b.empty() || t_[i] != b.back()) b.push_back(t_[i]);
  return b;
}

}  // namespace regionmill
