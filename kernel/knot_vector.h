#pragma once
// A validated, clamped knot vector of a given degree.
#include <utility>
#include <vector>

namespace regionmill {

/// Highest degree accepted anywhere (bounds stack buffers and work).
constexpr int kMaxDegree = 64;

/// Clamped knot vector t_0 <= ... <= t_{m}: end knots repeated degree+1 times,
/// interior multiplicities <= degree+1 (degree+1 inside means a discontinuity;
/// degree means C0).
class KnotVector {
 public:
  /// @throws NurbsError (Degree, Count, NonFinite, KnotOrder, KnotMultiplicity,
  ///         KnotClamping) naming the offending index and value.
  KnotVector(int degree, std::vector<double> knots);

  int degree() const { return p_; }
  const std::vector<double>& knots() const { return t_; }
  double operator[](int i) const { return t_[static_cast<std::size_t>(i)]; }
  int size() const { return static_cast<int>(t_.size()); }
  /// Number of basis functions (control points) = size - degree - 1.
  int count() const { return size() - p_ - 1; }
  /// Parameter domain [t_p, t_{n}].
  double front() const { return t_[static_cast<std::size_t>(p_)]; }
  double back() const { return t_[static_cast<std::size_t>(count())]; }
  bool contains(double u) const { return u >= front() && u <= back(); }

  /// Span index s with t_s <= u < t_{s+1} (the last non-empty span for u = back()); for u
  /// outside the domain the first or last non-empty span. Callers keep u finite (the
  /// evaluations check their parameters; this, on their hot path, does not).
  int find_span(double u) const;
  /// Multiplicity of the value u among the knots (0 if not a knot).
  int multiplicity(double u) const;
  /// Distinct knot values in the domain, front() and back() included.
  std::vector<double> breakpoints() const;
  /// Number of non-empty spans (Bezier pieces).
  int span_count() const { return static_cast<int>(breakpoints().size()) - 1; }

 private:
  int p_;
  std::vector<double> t_;
};

}  // namespace regionmill
