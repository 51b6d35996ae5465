#pragma once
// A face's trimmed (u, v) domain indexed for iso lines: the planner asks thousands of
// iso lines and points of one face whether they lie on it, and scanning every loop edge
// per question made that quadratic on faces with long loops.
#include <utility>
#include <vector>

#include <regionmill/kernel/direction.h>
#include <regionmill/kernel/model.h>

namespace regionmill {

/// The loop edges of one surface filed in slabs along u and along v: a question about
/// the line v = w (or u = w) reads only the edges whose v (u) range meets the slab of w.
/// The answers are those of inside_trims(), clip_iso_line() and band_shadow() in
/// trim_loops.h, exactly (the same arithmetic on the same edges; the edges left out
/// provably contribute nothing). Unlike TrimClipper's grid of boxes (triangles and
/// patches against the loops), slabs answer lines.
///
/// Keeps a reference to `surface`, which must outlive it.
class TrimmedDomain {
 public:
  /// @throws ArgumentError when a loop point is not finite
  explicit TrimmedDomain(const ModelSurface& surface);

  /// inside_trims(surface, uv).
  bool contains(const Vec2& uv) const;
  /// Winding number of the loops around uv (winding_number(surface.trims, uv)).
  int winding_number(const Vec2& uv) const;
  /// clip_iso_line(surface, direction, iso, lo, hi).
  std::vector<std::pair<double, double>> clip_iso_line(Direction direction, double iso, double lo,
                                                       double hi) const;
  /// band_shadow(surface, direction, w0, w1, lo, hi).
  /// @throws ArgumentError unless w0 <= w1
  std::vector<std::pair<double, double>> band_shadow(Direction direction, double w0, double w1,
                                                     double lo, double hi) const;

  const ModelSurface& surface() const { return *surface_; }

 private:
  struct Edge {
    Vec2 a, b;
  };
  /// Cells of equal width over [lo, lo + n / scale] on one axis; cell k's edges are
  /// index[offset[k] .. offset[k + 1]); `first[e]` is edge e's first cell.
  struct Slabs {
    double lo = 0, hi = 0, scale = 0;
    int n = 0;
    std::vector<int> offset, index, first;
    int cell(double w) const;
  };
  const ModelSurface* surface_;
  std::vector<Edge> edges_;
  Slabs slabs_[2];  ///< along u (axis 0) and v (axis 1)

  /// Calls f(edge) once for every edge whose range on `axis` may meet [w0, w1] (all
  /// that do, and some that do not).
  template <class F>
  void edges_over(int axis, double w0, double w1, F&& f) const;
};

}  // namespace regionmill
