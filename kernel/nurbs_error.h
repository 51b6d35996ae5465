#pragma once
// Typed error for invalid NURBS data: thrown by constructors, so an invalid
// knot vector, curve or surface can never exist.
#include <stdexcept>
#include <string>

#include <regionmill/kernel/error.h>

namespace regionmill {

/// Most control points one curve or surface may have. A larger net is a corrupt or
/// hostile file rather than a model (a 3162 x 3162 net already holds 10^7 points, about
/// 320 MB with weights), and the bound keeps every index i * count_v + j within an int.
constexpr long long kMaxControlPoints = 10'000'000;

/// Largest magnitude of a knot: a parameter of 1e15 still resolves spans of 1e-1; beyond
/// it a span's own width is lost in rounding (knots spanning +-1e308 made NaN parameters).
constexpr double kMaxKnot = 1e15;

/// What rule a NURBS definition broke.
enum class NurbsRule {
  Degree,            ///< degree < 1 or above kMaxDegree
  Count,             ///< control point / weight / knot counts do not match
  KnotOrder,         ///< knots decrease
  KnotMultiplicity,  ///< a knot repeats more than degree+1 times
  KnotClamping,      ///< end knots are not repeated degree+1 times
  NonFinite,         ///< NaN or infinity in knots, points or weights
  Weight,            ///< a weight is <= 0
  Parameter,         ///< a parameter lies outside the domain
  Size,              ///< more than kMaxControlPoints control points
  Magnitude,         ///< a knot beyond kMaxKnot
};

const char* to_string(NurbsRule rule);

/// Thrown when a NURBS object would be invalid. `what()` names the rule, the
/// index and the offending value.
class NurbsError : public ArgumentError {
 public:
  NurbsError(NurbsRule rule, const std::string& message)
      : ArgumentError(std::string(to_string(rule)) + ": " + message), rule_(rule) {}
  NurbsRule rule() const noexcept { return rule_; }

 private:
  NurbsRule rule_;
};

}  // namespace regionmill
