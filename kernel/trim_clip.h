#pragma once
// Clipping (u, v) triangles to a face's trimmed domain: the meshes that stand
// for material (the planner's interference mesh, verify's gouge mesh) must cover the
// trimmed face and nothing beyond it. Keeping whole grid cells on the trim edge adds
// phantom material up to a cell wide; dropping them removes real material.
#include <array>
#include <vector>

#include <regionmill/kernel/model.h>

namespace regionmill {

using UVTriangle = std::array<Vec2, 3>;

/// Splits (u, v) triangles by the edges of one surface's trim loops and keeps the parts
/// inside the trimmed face (positive winding number, inside the parameter rectangle).
///
/// A triangle is cut by the supporting line of every loop edge that crosses its interior
/// (and then each piece by the next edge), so the final pieces are convex and no loop
/// edge crosses one: each lies wholly inside or wholly outside the loops, decided at its
/// centroid. The kept pieces cover the triangle ∩ the loop polygon up to rounding
/// (pieces thinner than 1e-12 of the triangle are not split further). Loop edges are
/// bucketed on a grid, so a triangle far from the loops costs one lookup.
///
/// The loops are copied; the clipper does not refer to the surface after construction.
class TrimClipper {
 public:
  /// Each loop is read as a closed polygon (its last point joins its first; a repeated
  /// first point only adds an empty edge). A surface without trims gives a clipper that
  /// keeps the parts of triangles inside the parameter rectangle.
  /// @throws ArgumentError when a loop point is not finite
  explicit TrimClipper(const ModelSurface& surface);

  /// Where a triangle lies relative to the trimmed face.
  enum class Side { inside, outside, crossed };

  /// inside / outside when no loop edge or rectangle side crosses the triangle's
  /// interior (decided at its centroid), crossed otherwise; an edge passing within
  /// 1e-12 of the triangle's size of a vertex does not count as crossing. Cheap: use it to skip
  /// clip() for the many triangles away from the trims.
  Side side(const UVTriangle& t) const;

  /// The same for the axis-parallel rectangle [lo.x, hi.x] x [lo.y, hi.y] (a parameter
  /// box of a sign map or a Bezier patch). @throws ArgumentError unless lo < hi
  /// componentwise.
  Side side(const Vec2& lo, const Vec2& hi) const;

  /// The parts of `t` inside the trimmed face, as triangles (a fan of each convex piece,
  /// same orientation as `t`). {t} when t lies inside, {} when outside or degenerate.
  std::vector<UVTriangle> clip(const UVTriangle& t) const;

  bool trimmed() const { return !loops_.empty(); }

 private:
  struct Edge {
    Vec2 a, b;
  };
  std::vector<TrimLoop> loops_;
  std::vector<Edge> edges_;  ///< loop edges and the four sides of the parameter rectangle
  double u0_ = 0, u1_ = 0, v0_ = 0, v1_ = 0;  ///< parameter rectangle
  // Bucket grid over the parameter rectangle: edges per cell.
  int nb_ = 1;
  std::vector<std::vector<int>> buckets_;
  /// Loop edges filed in the buckets the box [lo, hi] meets.
  std::vector<int> candidates(const Vec2& lo, const Vec2& hi) const;
  /// A convex counter-clockwise polygon, a point inside it, its bounding box [lo, hi].
  Side side_of(const std::vector<Vec2>& convex_ccw, const Vec2& centre, const Vec2& lo,
               const Vec2& hi) const;
  bool inside(const Vec2& p) const;
};

/// One-off: the parts of `t` inside `surface`'s trimmed face (builds a TrimClipper).
std::vector<UVTriangle> clip_to_trims(const ModelSurface& surface, const UVTriangle& t);

}  // namespace regionmill
