#pragma once
// How one parameter direction of a model surface relates to the parameter of the
// surface it was converted from (io/cad_reader.h: the angle of an OCCT face and the
// rational B-spline's parameter).
#include <limits>
#include <vector>

namespace regionmill {

/// A rigorous enclosure [lo, hi] of a real number (lo <= hi).
struct Enclosure {
  double lo = 0, hi = 0;
  bool contains(double x) const { return lo <= x && x <= hi; }
  /// Meets the closed interval [a, b].
  bool meets(double a, double b) const { return lo <= b && hi >= a; }
};

/// One direction's map between the model parameter and the source's. Empty `breaks`:
/// identity. Otherwise the source parameter is an angle, `breaks` are the knots of the
/// rational quadratic arcs, and inside a span [a, b]
///     tan((theta - (a + b) / 2) / 2) = tan((b - a) / 4) * (2 s - 1),   s = (t - a) / (b - a)
/// relates the angle theta and the model parameter t (the tangent-half-angle form of the
/// rational arc); t = theta at every break.
struct ParameterMap {
  std::vector<double> breaks;
  /// The source's range of the face along this direction, and the model domain's ends;
  /// NaN when not known. Outside the domain, only the part of the source's range that
  /// overhangs it is taken onto the domain's ends.
  double occt_lo = std::numeric_limits<double>::quiet_NaN();
  double occt_hi = std::numeric_limits<double>::quiet_NaN();
  double domain_lo = std::numeric_limits<double>::quiet_NaN();
  double domain_hi = std::numeric_limits<double>::quiet_NaN();

  bool identity() const { return breaks.empty(); }
  /// Source parameter -> model parameter: exact at the knots (the domain's ends
  /// included); the source's range overhanging the domain goes to the domain's ends;
  /// any other parameter beyond the breaks is returned as it is, outside the domain.
  double to_model(double occt) const;
  /// Model parameter -> source parameter: exact at the knots; beyond the breaks
  /// returned as it is.
  double to_occt(double model) const;
  /// A rigorous enclosure of the exact value of to_model at `occt` (the tangents
  /// evaluated in 256-bit arithmetic, rounded outwards): to_model rounds, this does not.
  Enclosure to_model_enclosure(double occt) const;
  /// The same for every point of [lo, hi] (to_model is non-decreasing).
  /// @throws ArgumentError unless lo <= hi
  Enclosure to_model_enclosure(double lo, double hi) const;
};

}  // namespace regionmill
