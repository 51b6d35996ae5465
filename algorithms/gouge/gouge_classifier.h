#pragma once
// Gouge queries against the parabolic set: is a cutter-contact point P within
// distance r of a primitive? (And rays against the triangles: the one spatial hierarchy
// of the planner's stages answers both.) Built once over segment primitives (the mesh's parabolic
// polylines) and, in strict mode, triangles (the concave and saddle faces); queried
// many times. An AABB tree gathers candidates (the primitives meeting the box P +- r,
// rounded outward); each is decided by the kernel's exact predicate, so the answer is
// exact for the double inputs: a distance of exactly r is "not closer".
//
// The CGAL types stay in the .cpp (pimpl) so that users of this header compile fast.
#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/vec.h>

namespace regionmill {

struct GougeQueryResult {
  /// Some primitive is at squared distance < r^2 (exact).
  bool closer = false;
  /// Approximate distance to the nearest primitive (rounded constructions, for reports);
  /// only filled when asked for, else NaN.
  double clearance = 0;
  /// Primitives whose box test passed and went to the exact predicate.
  std::size_t candidates = 0;
};

struct GougeClassifierOptions {
  /// Also compute GougeQueryResult::clearance (a closest-point query per point: slower).
  bool clearance = false;
  /// Threads for query_batch; 0 means std::thread::hardware_concurrency(). Batches below
  /// 4096 points run on the calling thread (thread start-up would dominate).
  unsigned threads = 0;
};

class GougeClassifier {
 public:
  /// @param segments primitives; degenerate segments (a == b) are points and are kept.
  /// @param triangles strict-mode primitives (may be empty).
  /// @throws ArgumentError when a coordinate is not finite
  explicit GougeClassifier(std::vector<std::array<Vec3, 2>> segments,
                           std::vector<std::array<Vec3, 3>> triangles = {});
  ~GougeClassifier();
  GougeClassifier(GougeClassifier&&) noexcept;
  GougeClassifier& operator=(GougeClassifier&&) noexcept;

  /// Exact: is some primitive at squared distance < r^2 (r^2 taken exactly, not rounded)?
  /// @throws ArgumentError when r < 0 or P or r is not finite
  bool closer_than(const Vec3& p, double r) const;
  GougeQueryResult query(const Vec3& p, double r, bool clearance = false) const;
  /// One result per point; thread-parallel (the tree is read-only after construction).
  std::vector<GougeQueryResult> query_batch(const std::vector<Vec3>& points, double r,
                                            const GougeClassifierOptions& options = {}) const;
  /// The same decision by an exact scan over all primitives (reference for tests and benchmarks).
  bool brute_force_closer_than(const Vec3& p, double r) const;

  /// Triangles the ray origin + t dir, t > 0, meets (exact predicates; a ray through
  /// an edge or vertex meets every triangle there). Segments are not counted.
  /// @throws ArgumentError when a coordinate is not finite or dir is zero
  std::size_t ray_triangle_hits(const Vec3& origin, const Vec3& dir) const;
  /// Whether that ray meets some triangle.
  /// @throws ArgumentError as ray_triangle_hits
  bool ray_meets_triangle(const Vec3& origin, const Vec3& dir) const;

  std::size_t segment_count() const;
  std::size_t triangle_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace regionmill
