#pragma once
// Certified classification of parameter points of one surface.
//
// Every label is decided rigorously: first a double evaluation with a static
// forward error bound, then interval arithmetic, then exact rationals (the
// control points, weights, knots and (u, v) are doubles, hence exact
// rationals, so every sign is decidable). A label is never guessed.
#include <memory>
#include <optional>
#include <vector>

#include "algorithms/curvature_numerators.h"
#include "algorithms/surface_label.h"
#include "kernel/certified_sign.h"
#include "kernel/nurbs_surface.h"

namespace regionmill {

struct PointLabel {
  SurfaceLabel label;
  /// The stage that decided the sign of K (and of L' for K > 0); labels that
  /// depend on an exact zero test of the whole patch say Exact.
  Certificate certificate;
  /// Gaussian curvature in double, for information (NaN where n = 0).
  double K;
};

/// Stateful classifier: caches the exact shape (generic/developable/flat) of the
/// patches it has needed and counts which stage decided. Not thread-safe; use one per thread.
class PointClassifier {
 public:
  /// @param flip_normal use -n: swaps convex and concave.
  explicit PointClassifier(const NurbsSurface& surface, bool flip_normal = false);
  explicit PointClassifier(std::shared_ptr<const NurbsSurface> surface, bool flip_normal = false);

  /// @throws NurbsError (Parameter) when (u, v) is outside the domain or not finite.
  /// Points on an interior knot line take the patch that KnotVector::find_span picks
  /// (the one on the greater side).
  PointLabel classify(double u, double v);
  /// Certified sign of K alone.
  /// @throws NurbsError (Parameter)
  CertifiedSign kappa_sign(double u, double v);
  /// Shape of patch (a, b), decided exactly and cached.
  PatchShape patch_shape(int a, int b);

  const SignStats& stats() const { return stats_; }
  const NurbsSurface& surface() const { return *surface_; }

 private:
  std::shared_ptr<const NurbsSurface> surface_;
  bool flip_;
  std::vector<int> span_to_patch_u_, span_to_patch_v_;
  std::vector<std::optional<PatchShape>> shapes_;
  SignStats stats_;
};

/// One-off classification (builds a classifier).
/// @throws NurbsError (Parameter)
PointLabel classify_point(const NurbsSurface& surface, double u, double v, bool flip_normal = false);

}  // namespace regionmill
