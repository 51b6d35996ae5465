// The interference checker (tool_interference.h). Its bounding-volume hierarchy (Bvh,
// GridTree) is its own, not CGAL's AABB_tree as in the gouge stage, because CGAL's is
// slower here. Measured with CGAL's tree over the same triangles (AABB_triangle_primitive,
// a traversal traits class making the same node and triangle tests; the same toolpaths),
// interleaved runs of `mill`, interference phase, own -> CGAL: teapot (R 0.16, h 0.008;
// 241288 triangles, 69584 positions) 0.55 -> 0.82 s; Ventilator.stp face 23 (R 0.4,
// h 0.02; 908169 triangles) 1.77 -> 2.18 s; hammer.iges (R 80, h 10; 103315 triangles,
// 1.87 million positions, so mostly queries) 3.28 -> 4.96 s. CGAL's tree is built on one
// core from a copy of all the triangles (here each patch is meshed straight into its
// subtree, on all cores), and its nodes keep no half diagonal for the round test that
// starts every node visit.
#include <regionmill/toolpath/tool_interference.h>

#include <regionmill/kernel/parallel_for.h>
#include <regionmill/kernel/trim_clip.h>
#include <regionmill/kernel/trim_loops.h>
#include <regionmill/mesh/chord_sizing.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_map>
#include <unordered_set>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/number_text.h>

namespace regionmill {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = K::Point_3;
using Triangle3 = K::Triangle_3;
using Segment3 = K::Segment_3;

constexpr double kInf = std::numeric_limits<double>::infinity();

Point3 cgal(const Vec3& p) {
  return {p.x(), p.y(), p.z()};
}
Vec3 vec(const Point3& p) {
  return {p.x(), p.y(), p.z()};
}

/// Distance along p + s d (s >= 0, unit d) to the exit of the box; 0 when outside.
double exit_distance(const Vec3& p, const Vec3& d, const Vec3& lo, const Vec3& hi) {
  double t1 = kInf;
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(d[i]) < 1e-300) continue;
    t1 = std::min(t1, std::max((lo[i] - p[i]) / d[i], (hi[i] - p[i]) / d[i]));
  }
  return std::isfinite(t1) ? std::max(t1, 0.0) : 0.0;
}

double squared_segment_triangle(const Segment3& s, const Triangle3& t) {
  if (CGAL::do_intersect(s, t)) return 0;
  double d = std::min(CGAL::squared_distance(s.source(), t), CGAL::squared_distance(s.target(), t));
  for (int i = 0; i < 3; ++i)
    d = std::min(d, CGAL::squared_distance(s, Segment3(t.vertex(i), t.vertex((i + 1) % 3))));
  return d;
}

/// Does the triangle meet { tip + s a + q : s0 < s < s1, |q| < rad }? Clip to the slab,
/// project along a, and measure the polygon's distance from the axis.
bool triangle_meets_cylinder(const Triangle3& t, const Vec3& tip, const Vec3& a, const Vec3& e1,
                             const Vec3& e2, double s0, double s1, double rad) {
  // Polygon in (s, x, y) coordinates.
  struct P3 {
    double s, x, y;
  };
  P3 poly[8], tmp[8];
  int n = 3;
  Vec3 d[3];
  for (int i = 0; i < 3; ++i) {
    d[i] = vec(t.vertex(i)) - tip;
    poly[i].s = d[i].dot(a);
  }
  // Wholly on one side of the slab (most candidates: the milled surface under the face):
  // the clipping below would leave nothing.
  if (std::max({poly[0].s, poly[1].s, poly[2].s}) <= s0 ||
      std::min({poly[0].s, poly[1].s, poly[2].s}) >= s1)
    return false;
  for (int i = 0; i < 3; ++i) poly[i].x = d[i].dot(e1), poly[i].y = d[i].dot(e2);
  auto clip = [&](double level, bool keep_above) {
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const P3& p = poly[i];
      const P3& q = poly[(i + 1) % n];
      const bool pin = keep_above ? p.s > level : p.s < level;
      const bool qin = keep_above ? q.s > level : q.s < level;
      if (pin) tmp[m++] = p;
      if (pin != qin) {
        const double f = (level - p.s) / (q.s - p.s);
        tmp[m++] = {level, p.x + f * (q.x - p.x), p.y + f * (q.y - p.y)};
      }
    }
    n = m;
    std::copy(tmp, tmp + m, poly);
  };
  clip(s0, true);
  if (n == 0) return false;
  clip(s1, false);
  if (n == 0) return false;
  // The origin inside the projected polygon (either orientation), or an edge near it.
  bool pos = false, neg = false;
  const double r2 = rad * rad;
  for (int i = 0; i < n; ++i) {
    const P3& p = poly[i];
    const P3& q = poly[(i + 1) % n];
    const double cr = p.x * q.y - p.y * q.x;
    pos |= cr > 0;
    neg |= cr < 0;
    const double dx = q.x - p.x, dy = q.y - p.y, l2 = dx * dx + dy * dy;
    double f = l2 > 0 ? -(p.x * dx + p.y * dy) / l2 : 0;
    f = std::clamp(f, 0.0, 1.0);
    const double cx = p.x + f * dx, cy = p.y + f * dy;
    if (cx * cx + cy * cy < r2) return true;
  }
  return !(pos && neg);  // all edges turn one way around the origin: it is inside
}

/// A node of the bounding-volume hierarchy over the check mesh: its box, the box's half
/// diagonal (for the round test), and either two children (the left one next in the
/// array, the right one at `right`) or `count` triangles from `first` (in the top tree
/// over the patches, count -1: the patch `right_or_first`). 64 bytes.
struct alignas(64) BvhNode {
  double lo[3], hi[3];
  double half;  ///< |hi - lo| / 2
  int right_or_first;
  int count;  ///< 0: inner node, -1: a patch (Bvh's top tree)
};

/// The shrunk tool solid of one query, with its exact triangle test and a conservative
/// box test (a box it rejects holds no point of the solid).
struct ToolSolid {
  // The solid: points within `rad` of the segment [p, q] (capsule), or, for the flat
  // end, the cylinder tip + s a + q, s0 < s < s1, |q| < rad (inside that capsule, with
  // p = tip + s0 a and q = tip + s1 a).
  bool flat = false;
  Vec3 p, q, tip, a, e1, e2;
  double s0 = 0, s1 = 0, rad = 0;
  /// The capsule where no triangle is within rad of p (the caller knows: the ball alone
  /// is clear): boxes wholly below p along the segment are skipped. Their triangles'
  /// nearest segment point is p, and hits() decides them by the very test that found
  /// the ball clear, so the answer is the same.
  bool above_p = false;
  // Derived once per query for the box tests.
  Vec3 d, inv_d;
  double len2 = 0, inv_len2 = 0, len = 0;

  void prepare() {
    d = q - p;
    len2 = d.squaredNorm();
    len = std::sqrt(len2);
    inv_len2 = len2 > 0 ? 1 / len2 : 0;
    for (int i = 0; i < 3; ++i) inv_d[i] = std::fabs(d[i]) < 1e-300 ? 0.0 : 1 / d[i];
  }

  /// Does the triangle meet the solid? (The test decides; the box tests only prune.)
  bool hits(const Triangle3& t) const {
    if (flat) return triangle_meets_cylinder(t, tip, a, e1, e2, s0, s1, rad);
    // Where the whole triangle lies below the start (along the segment) or above its
    // end, the nearest point of the segment is that end: one point distance. Most
    // candidates are the milled surface around the contact, below the ball centre.
    double lo_s = kInf, hi_s = -kInf, near2 = kInf, diam2 = 0;
    Vec3 v[3];
    for (int i = 0; i < 3; ++i) v[i] = vec(t.vertex(i));
    for (int i = 0; i < 3; ++i) {
      const double si = (v[i] - p).dot(d);
      lo_s = std::min(lo_s, si);
      hi_s = std::max(hi_s, si);
      const double f = len2 > 0 ? std::clamp(si / len2, 0.0, 1.0) : 0.0;
      near2 = std::min(near2, (v[i] - (p + f * d)).squaredNorm());
      diam2 = std::max(diam2, (v[i] - v[(i + 1) % 3]).squaredNorm());
    }
    // Cheap exclusion (most candidates: the milled surface around the contact, just
    // outside the ball). g = squared distance to the segment has a 2-Lipschitz
    // gradient, so at x = sum l_i v_i on the triangle g(x) >= sum l_i g(v_i) -
    // sum l_i |v_i - x|^2 >= min g(v_i) - R^2, R <= diam / sqrt(3) the radius of the
    // vertices' enclosing circle (Jung). The margin covers the rounding of the sums.
    if (near2 - diam2 / 3 >= rad * rad * (1 + 1e-12) + 1e-300) return false;
    // Cheap inclusion (most hits: a vertex inside the solid). near2 is a vertex's
    // distance from a point of the segment, so the triangle's from the segment is no
    // larger; the relative margin 1e-9 is far above the rounding of either computation.
    if (near2 < rad * rad * (1 - 1e-9)) return true;
    // Cheap exclusion for large triangles (where R above is too large): the points of
    // the segment that decide below (p, q, or the whole segment) farther from the
    // triangle's plane than rad, on one side. The margins: the cross and dot products'
    // rounding (1e-12 relative to their factors' lengths), and a relative 1e-9 above rad,
    // far above the rounding of the exact test.
    {
      const Vec3 e1 = v[1] - v[0], e2 = v[2] - v[0];
      const Vec3 nv = e1.cross(e2);
      const double scale = std::sqrt(e1.squaredNorm() * e2.squaredNorm());
      const double need = rad * (1 + 1e-9) * (nv.norm() + 1e-12 * scale);
      // |nv . (x - v0)| less its rounding: the plane distance of x times |nv|, or less.
      auto off_plane = [&](const Vec3& x, double& side) {
        const Vec3 w = x - v[0];
        side = nv.dot(w);
        return std::fabs(side) - 1e-12 * scale * w.norm() > need;
      };
      double sp = 0, sq = 0;
      if (hi_s <= 0      ? off_plane(p, sp)
          : lo_s >= len2 ? off_plane(q, sq)
                         : off_plane(p, sp) && off_plane(q, sq) && (sp > 0) == (sq > 0))
        return false;
    }
    if (hi_s <= 0) return CGAL::squared_distance(cgal(p), t) < rad * rad;
    if (lo_s >= len2) return CGAL::squared_distance(cgal(q), t) < rad * rad;
    return squared_segment_triangle(Segment3(cgal(p), cgal(q)), t) < rad * rad;
  }

  /// May the node's box hold a point of the solid? False only when it provably does
  /// not; the relative margins 1e-12 cover the rounding of these few operations.
  /// Inlined into the traversal loops: the query's constants stay in registers.
  [[gnu::always_inline]] inline bool may_meet(const BvhNode& n) const {
    if (len2 == 0) {
      // The ball alone: its centre's exact distance from the box.
      double d2 = 0;
      for (int i = 0; i < 3; ++i) {
        const double e = std::max({n.lo[i] - p[i], 0.0, p[i] - n.hi[i]});
        d2 += e * e;
      }
      return d2 <= rad * rad * (1 + 1e-12);
    }
    // Round, not square: the box's centre farther from the segment than rad plus its
    // half diagonal cannot meet the capsule (nor the flat end's cylinder inside it).
    // Tight for the small boxes near the leaves, which the dilated-box test below admits
    // wherever the tool's bounding cube, not the tool, reaches the surface (a ball
    // resting on a slanted face). Cheapest first: no division.
    const Vec3 c(0.5 * (n.lo[0] + n.hi[0]), 0.5 * (n.lo[1] + n.hi[1]), 0.5 * (n.lo[2] + n.hi[2]));
    const double f = std::clamp((c - p).dot(d) * inv_len2, 0.0, 1.0);
    const double reach = rad + n.half;
    if ((c - (p + f * d)).squaredNorm() > reach * reach * (1 + 1e-12)) return false;
    if (above_p) {
      // The box's extent along d: all of it at s <= 0, every vertex's s_i = (v_i - p) . d
      // in hits() is <= 0 too; the margin (relative 1e-9) covers both roundings.
      const double cs = (c - p).dot(d);
      const double ext =
          0.5 * ((n.hi[0] - n.lo[0]) * std::fabs(d.x()) + (n.hi[1] - n.lo[1]) * std::fabs(d.y()) +
                 (n.hi[2] - n.lo[2]) * std::fabs(d.z()));
      // (The margin's square root only where the box may be below.)
      if (cs + ext <= 0 && cs + ext + 1e-9 * ((c - p).norm() + n.half) * len <= 0) return false;
    }
    if (flat) {
      // The box's extent along the axis: wholly at s <= s0 (the milled surface under the
      // flat end's face) or s >= s1, it misses the open slab s0 < s < s1.
      const Vec3 h(0.5 * (n.hi[0] - n.lo[0]), 0.5 * (n.hi[1] - n.lo[1]), 0.5 * (n.hi[2] - n.lo[2]));
      const double cs = (c - tip).dot(a);
      const double ext =
          h.x() * std::fabs(a.x()) + h.y() * std::fabs(a.y()) + h.z() * std::fabs(a.z());
      const double margin = 1e-12 * (std::fabs(cs) + ext + std::fabs(s0) + std::fabs(s1));
      if (cs + ext + margin <= s0 || cs - ext - margin >= s1) return false;
    }
    // The segment against the box dilated by rad (slab test).
    const double r = rad * (1 + 1e-12);
    double t0 = 0, t1 = 1;
    for (int i = 0; i < 3; ++i) {
      const double lo = n.lo[i] - r, hi = n.hi[i] + r;
      if (inv_d[i] == 0) {
        if (p[i] < lo || p[i] > hi) return false;
        continue;
      }
      double u = (lo - p[i]) * inv_d[i], w = (hi - p[i]) * inv_d[i];
      if (u > w) std::swap(u, w);
      // Widened by a relative 1e-12: the products round where a division would not.
      const double slack = 1e-12 * (std::fabs(u) + std::fabs(w));
      t0 = std::max(t0, u - slack);
      t1 = std::min(t1, w + slack);
      if (t0 > t1) return false;
    }
    return true;
  }
};

struct PatchGrid {
  int surface;
  double u0, u1, v0, v1;
  int nu, nv;
  SpanSecondDerivatives d2;
};

/// One patch grid's part of the hierarchy: its nodes depth first (child and triangle
/// indices local to the patch) and its triangles in leaf order.
struct PatchTree {
  std::vector<BvhNode> nodes;
  std::vector<Triangle3> tris;
  /// Per inner node, the first triangle of its right subtree (Bvh::any()'s hint).
  std::vector<int> split;
};

/// Bounding-volume hierarchy over the check mesh, built from the mesh's structure
/// without sorting triangles: per patch grid a subtree of halved cell rectangles
/// (GridTree), over the patches a small top tree of median splits. Every tree is stored
/// depth first (the left child next). The patches keep their own nodes and triangles,
/// as made: nothing is copied (fresh memory is dear: first touches cost more than the
/// build). Replaces CGAL's AABB_tree here: the nodes carry their round bound, the
/// queries' per-node test starts with it and needs no division, and the traversal is a
/// loop over flat arrays.
class Bvh {
 public:
  static constexpr int kLeaf = 4;

  /// A triangle: its patch and its index there.
  struct Ref {
    int patch = -1, tri = -1;
  };

  /// Takes the patches' subtrees (those with triangles) and builds the top tree.
  void assemble(std::vector<PatchTree>&& parts) {
    top_.clear();
    parts_.clear();
    size_ = 0;
    for (PatchTree& p : parts)
      if (!p.nodes.empty()) {
        size_ += static_cast<long>(p.tris.size());
        parts_.push_back(std::move(p));
      }
    parts.clear();
    if (parts_.empty()) return;
    for (PatchTree& p : parts_) {
      // Children follow their parent: backwards, each node's first triangle is known
      // from its left child's (the next node).
      std::vector<int> first(p.nodes.size());
      p.split.assign(p.nodes.size(), 0);
      for (std::size_t k = p.nodes.size(); k-- > 0;) {
        const BvhNode& n = p.nodes[k];
        if (n.count > 0) {
          first[k] = n.right_or_first;
        } else {
          first[k] = first[k + 1];
          p.split[k] = first[static_cast<std::size_t>(n.right_or_first)];
        }
      }
    }
    patch_at_.assign(parts_.size(), 0);
    leaves_ = 0;
    std::vector<int> ids(parts_.size());
    for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = static_cast<int>(k);
    top_.reserve(2 * ids.size());
    top_split_.reserve(2 * ids.size());
    top(ids, 0, static_cast<int>(ids.size()));
  }

  long size() const { return size_; }
  const Triangle3& at(Ref r) const {
    return parts_[static_cast<std::size_t>(r.patch)].tris[static_cast<std::size_t>(r.tri)];
  }
  /// Is r a triangle of this mesh?
  bool valid(Ref r) const {
    return r.patch >= 0 && r.patch < static_cast<int>(parts_.size()) && r.tri >= 0 &&
           r.tri < static_cast<int>(parts_[static_cast<std::size_t>(r.patch)].tris.size());
  }

  /// A triangle that meets the solid (the first found); patch -1 when none does.
  /// `hint` (any value; an invalid one is ignored) only orders the search: the path to
  /// its triangle first, then outwards from there (the subtrees met backing up are ever
  /// larger neighbourhoods of it), so that a triangle near one that met a similar solid
  /// is found first. Where none meets the solid, every admitted node is visited anyway.
  Ref any(const ToolSolid& s, Ref hint) const {
    if (top_.empty()) return {};
    const bool hinted = valid(hint);
    const int hint_at = hinted ? patch_at_[static_cast<std::size_t>(hint.patch)] : -1;
    // Depth <= log2(patches) + 1 here, <= log2(nu) + log2(nv) + 2 <= 26 in a patch.
    int stack[64];
    int top = 0, i = 0;
    for (;;) {
      const BvhNode& n = top_[static_cast<std::size_t>(i)];
      if (n.count < 0) {
        // A patch: its own tree (its root is this node's box).
        const PatchTree& p = parts_[static_cast<std::size_t>(n.right_or_first)];
        const int t = any(p, s, hinted && n.right_or_first == hint.patch ? hint.tri : -1);
        if (t >= 0) return {n.right_or_first, t};
      } else if (s.may_meet(n)) {
        if (hint_at >= top_split_[static_cast<std::size_t>(i)]) {
          stack[top++] = i + 1;
          i = n.right_or_first;
        } else {
          stack[top++] = n.right_or_first;
          ++i;
        }
        continue;
      }
      if (top == 0) return {};
      i = stack[--top];
    }
  }

  /// Does some triangle meet the solid? Every triangle tested, no pruning.
  bool any_exhaustive(const ToolSolid& s) const {
    for (const PatchTree& p : parts_)
      for (const Triangle3& t : p.tris)
        if (s.hits(t)) return true;
    return false;
  }

  static void finish(BvhNode& b) {
    const double dx = b.hi[0] - b.lo[0], dy = b.hi[1] - b.lo[1], dz = b.hi[2] - b.lo[2];
    // Rounding of the square root: never below the true half diagonal.
    b.half = 0.5 * std::sqrt(dx * dx + dy * dy + dz * dz) * (1 + 1e-15);
  }
  static BvhNode join(const BvhNode& x, const BvhNode& y) {
    BvhNode b;
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = std::min(x.lo[k], y.lo[k]);
      b.hi[k] = std::max(x.hi[k], y.hi[k]);
    }
    b.count = 0;
    finish(b);
    return b;
  }

 private:
  std::vector<BvhNode> top_;  ///< leaves: count -1, right_or_first the patch
  std::vector<PatchTree> parts_;
  /// Per node of top_, the first place (in the leaves' order) of its right subtree; per
  /// patch, its place: any() follows a hint's path with them.
  std::vector<int> top_split_, patch_at_;
  int leaves_ = 0;
  long size_ = 0;

  /// One patch's tree: the index of a triangle that meets the solid, or -1.
  /// `hint`: a triangle of the patch to search near first, or -1.
  static int any(const PatchTree& p, const ToolSolid& s, int hint) {
    int stack[64];
    int top = 0, i = 0;
    for (;;) {
      const BvhNode& n = p.nodes[static_cast<std::size_t>(i)];
      if (s.may_meet(n)) {
        if (n.count == 0) {
          if (hint >= p.split[static_cast<std::size_t>(i)]) {
            stack[top++] = i + 1;
            i = n.right_or_first;
          } else {
            stack[top++] = n.right_or_first;
            ++i;
          }
          continue;
        }
        for (int k = n.right_or_first; k < n.right_or_first + n.count; ++k)
          if (s.hits(p.tris[static_cast<std::size_t>(k)])) return k;
      }
      if (top == 0) return -1;
      i = stack[--top];
    }
  }

  /// The top tree over parts_[ids[begin, end)]: median splits on the longest axis of the
  /// patch roots' box centres, depth first into top_.
  int top(std::vector<int>& ids, int begin, int end) {
    const int at = static_cast<int>(top_.size());
    if (end - begin == 1) {
      const int k = ids[static_cast<std::size_t>(begin)];
      BvhNode b = parts_[static_cast<std::size_t>(k)].nodes[0];
      b.right_or_first = k;
      b.count = -1;
      top_.push_back(b);
      top_split_.push_back(0);
      patch_at_[static_cast<std::size_t>(k)] = leaves_++;
      return at;
    }
    auto centre = [&](int k, int axis) {
      const BvhNode& r = parts_[static_cast<std::size_t>(k)].nodes[0];
      return r.lo[axis] + r.hi[axis];
    };
    double clo[3] = {kInf, kInf, kInf}, chi[3] = {-kInf, -kInf, -kInf};
    for (int i = begin; i < end; ++i)
      for (int k = 0; k < 3; ++k) {
        clo[k] = std::min(clo[k], centre(ids[static_cast<std::size_t>(i)], k));
        chi[k] = std::max(chi[k], centre(ids[static_cast<std::size_t>(i)], k));
      }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
    const int mid = begin + (end - begin) / 2;
    std::nth_element(ids.begin() + begin, ids.begin() + mid, ids.begin() + end,
                     [&](int x, int y) { return centre(x, axis) < centre(y, axis); });
    top_.emplace_back();
    top_split_.emplace_back();
    top(ids, begin, mid);
    top_split_[static_cast<std::size_t>(at)] = leaves_;
    const int right = top(ids, mid, end);
    BvhNode b = join(top_[static_cast<std::size_t>(at + 1)], top_[static_cast<std::size_t>(right)]);
    b.right_or_first = right;
    top_[static_cast<std::size_t>(at)] = b;
    return at;
  }
};

/// A patch grid's subtree (into a PatchTree): the cell rectangle halved recursively
/// across its longer side in 3-D (measured on the grid points), down to leaves of at
/// most two cells, <= Bvh::kLeaf triangles (one cell a leaf where clipping to the trims
/// makes more). `cell(i, j, out)` appends cell (i, j)'s triangles: they are made in leaf
/// order, so none is moved afterwards, and empty rectangles (trimmed away) get no node.
template <class Cell>
class GridTree {
 public:
  GridTree(const std::vector<Vec3>& pts, int nu, int nv, Cell& cell, PatchTree& out)
      : pts_(pts), nv_(nv), cell_(cell), out_(out) {
    if (nu > 0 && nv > 0) build(0, nu, 0, nv);
  }

 private:
  const std::vector<Vec3>& pts_;
  int nv_;
  Cell& cell_;
  PatchTree& out_;

  const Vec3& at(int i, int j) const { return pts_[static_cast<std::size_t>(i * (nv_ + 1) + j)]; }

  int leaf(std::size_t first, std::size_t end) {
    BvhNode b;
    for (int k = 0; k < 3; ++k) b.lo[k] = kInf, b.hi[k] = -kInf;
    for (std::size_t t = first; t < end; ++t)
      for (int v = 0; v < 3; ++v) {
        const Point3& p = out_.tris[t].vertex(v);
        for (int k = 0; k < 3; ++k) {
          b.lo[k] = std::min(b.lo[k], p[k]);
          b.hi[k] = std::max(b.hi[k], p[k]);
        }
      }
    b.right_or_first = static_cast<int>(first);
    b.count = static_cast<int>(end - first);
    Bvh::finish(b);
    out_.nodes.push_back(b);
    return static_cast<int>(out_.nodes.size()) - 1;
  }

  /// An inner node at `at` over its children (the left one at at + 1).
  void inner(int at, int right) {
    BvhNode b = Bvh::join(out_.nodes[static_cast<std::size_t>(at + 1)],
                          out_.nodes[static_cast<std::size_t>(right)]);
    b.right_or_first = right;
    out_.nodes[static_cast<std::size_t>(at)] = b;
  }

  /// The subtree over cells [i0, i1) x [j0, j1); its root's index, -1 when it has no
  /// triangle.
  int build(int i0, int i1, int j0, int j1) {
    std::vector<Triangle3>& tris = out_.tris;
    if ((i1 - i0) * (j1 - j0) <= 2) {
      const std::size_t first = tris.size();
      std::size_t mid = first;
      for (int i = i0; i < i1; ++i)
        for (int j = j0; j < j1; ++j) {
          cell_(i, j, tris);
          if (i == i0 && j == j0) mid = tris.size();
        }
      const std::size_t end = tris.size();
      if (end == first) return -1;
      if (end - first <= static_cast<std::size_t>(Bvh::kLeaf) || mid == first || mid == end)
        return leaf(first, end);
      const int at = static_cast<int>(out_.nodes.size());
      out_.nodes.emplace_back();
      leaf(first, mid);
      inner(at, leaf(mid, end));
      return at;
    }
    bool across_i;
    if (i1 - i0 == 1) {
      across_i = false;
    } else if (j1 - j0 == 1) {
      across_i = true;
    } else {
      // The rectangle's extent along i and along j: chords at its sides and middle.
      const int im = (i0 + i1) / 2, jm = (j0 + j1) / 2;
      double ei = 0, ej = 0;
      for (int j : {j0, jm, j1}) ei = std::max(ei, (at(i1, j) - at(i0, j)).squaredNorm());
      for (int i : {i0, im, i1}) ej = std::max(ej, (at(i, j1) - at(i, j0)).squaredNorm());
      across_i = ei >= ej;
    }
    const int at = static_cast<int>(out_.nodes.size());
    out_.nodes.emplace_back();
    int left, right;
    if (across_i) {
      const int m = (i0 + i1) / 2;
      left = build(i0, m, j0, j1);
      right = build(m, i1, j0, j1);
    } else {
      const int m = (j0 + j1) / 2;
      left = build(i0, i1, j0, m);
      right = build(i0, i1, m, j1);
    }
    if (left < 0 && right < 0) {
      out_.nodes.pop_back();
      return -1;
    }
    if (left < 0 || right < 0) {
      // One half trimmed away: the other takes this node's place.
      out_.nodes.erase(out_.nodes.begin() + at);
      for (std::size_t k = static_cast<std::size_t>(at); k < out_.nodes.size(); ++k)
        if (out_.nodes[k].count == 0) --out_.nodes[k].right_or_first;
      return at;
    }
    inner(at, right);
    return at;
  }
};

}  // namespace

struct InterferenceChecker::Impl {
  InterferenceOptions o;
  double chordal = 0;
  std::map<int, std::unique_ptr<TrimClipper>> clippers;  ///< per trimmed surface, while meshing
  Bvh tree;
  Vec3 lo, hi;

  /// The knot-span patches of the model with their sampled second derivatives.
  static std::vector<PatchGrid> patches(const Model& m) {
    std::vector<PatchGrid> g;
    for (std::size_t si = 0; si < m.surfaces.size(); ++si) {
      const NurbsSurface& s = m.surfaces[si].surface;
      const std::vector<double> bu = s.knots_u().breakpoints(), bv = s.knots_v().breakpoints();
      for (std::size_t a = 0; a + 1 < bu.size(); ++a)
        for (std::size_t b = 0; b + 1 < bv.size(); ++b)
          g.push_back({static_cast<int>(si), bu[a], bu[a + 1], bv[b], bv[b + 1], 0, 0,
                       span_second_derivatives(s, bu[a], bu[a + 1], bv[b], bv[b + 1])});
    }
    return g;
  }

  /// Grid sizes for the chordal error c (the tessellation's sizing, chord_sizing.h);
  /// the number of triangles.
  static double size(std::vector<PatchGrid>& g, double c) {
    double n = 0;
    for (PatchGrid& x : g) {
      x.nu = chord_segments(x.u1 - x.u0, x.d2.bound_u(), c, 1, 4096);
      x.nv = chord_segments(x.v1 - x.v0, x.d2.bound_v(), c, 1, 4096);
      n += 2.0 * x.nu * x.nv;
    }
    return n;
  }

  Impl(const Model& m, const InterferenceOptions& opt) : o(opt) {
    chordal = o.mesh_chordal > 0 ? o.mesh_chordal : o.tolerance / 2;
    std::vector<PatchGrid> g = patches(m);
    // Two triangles per patch at least: past that, a coarser chordal error cannot help.
    if (2.0 * static_cast<double>(g.size()) > static_cast<double>(o.max_triangles))
      throw LimitError("interference check: the model's " + std::to_string(g.size()) +
                       " knot-span patches need at least " + std::to_string(2 * g.size()) +
                       " triangles, more than max_triangles " + std::to_string(o.max_triangles));
    while (size(g, chordal) > static_cast<double>(o.max_triangles)) chordal *= 1.25;
    // Trim clippers first (read only afterwards), then the patches on all cores, each
    // meshed straight into its subtree of the hierarchy (GridTree).
    for (const PatchGrid& x : g) {
      const ModelSurface& ms = m.surfaces[static_cast<std::size_t>(x.surface)];
      if (!ms.trims.empty() && !clippers.count(x.surface))
        clippers.emplace(x.surface, std::make_unique<TrimClipper>(ms));
    }
    std::vector<PatchTree> parts(g.size());
    std::vector<Vec3> part_lo(g.size(), Vec3::Constant(kInf)),
        part_hi(g.size(), Vec3::Constant(-kInf));
    parallel_for(g.size(), 0, [&](unsigned, std::size_t gi) {
      const PatchGrid& x = g[gi];
      Vec3& lo = part_lo[gi];
      Vec3& hi = part_hi[gi];
      const ModelSurface& ms = m.surfaces[static_cast<std::size_t>(x.surface)];
      std::vector<Vec3> pts(static_cast<std::size_t>((x.nu + 1) * (x.nv + 1)));
      auto param = [](double a, double b, int i, int n) {
        return i == n ? b : a + (b - a) * static_cast<double>(i) / static_cast<double>(n);
      };
      for (int i = 0; i <= x.nu; ++i)
        for (int j = 0; j <= x.nv; ++j) {
          const Vec3 p =
              ms.surface.evaluate(param(x.u0, x.u1, i, x.nu), param(x.v0, x.v1, j, x.nv));
          pts[static_cast<std::size_t>(i * (x.nv + 1) + j)] = p;
          lo = lo.cwiseMin(p);
          hi = hi.cwiseMax(p);
        }
      auto at = [&](int i, int j) {
        return cgal(pts[static_cast<std::size_t>(i * (x.nv + 1) + j)]);
      };
      // Trimmed faces: the cells' triangles clipped to the trims in (u, v), so that the
      // mesh is the trimmed face and no phantom material beyond it (a blade root's cells
      // would otherwise reach into the neighbouring faces' tool space).
      const TrimClipper* clip = ms.trims.empty() ? nullptr : clippers.find(x.surface)->second.get();
      // The triangles of cell (i, j).
      auto cell = [&](int i, int j, std::vector<Triangle3>& triangles) {
        auto push = [&](const Point3& a, const Point3& b, const Point3& c) {
          const Triangle3 t(a, b, c);
          if (!t.is_degenerate()) triangles.push_back(t);
        };
        const int corner[2][3][2] = {{{0, 0}, {1, 0}, {1, 1}}, {{0, 0}, {1, 1}, {0, 1}}};
        for (const auto& tri : corner) {
          if (clip) {
            UVTriangle uv;
            for (int k = 0; k < 3; ++k)
              uv[static_cast<std::size_t>(k)] = Vec2(param(x.u0, x.u1, i + tri[k][0], x.nu),
                                                     param(x.v0, x.v1, j + tri[k][1], x.nv));
            const TrimClipper::Side side = clip->side(uv);
            if (side == TrimClipper::Side::outside) continue;
            if (side == TrimClipper::Side::crossed) {
              for (const UVTriangle& q : clip->clip(uv)) {
                std::array<Point3, 3> p;
                for (int k = 0; k < 3; ++k) {
                  const Vec3 e = ms.surface.evaluate(q[static_cast<std::size_t>(k)].x(),
                                                     q[static_cast<std::size_t>(k)].y());
                  p[static_cast<std::size_t>(k)] = cgal(e);
                }
                push(p[0], p[1], p[2]);
              }
              continue;
            }
          }
          push(at(i + tri[0][0], j + tri[0][1]), at(i + tri[1][0], j + tri[1][1]),
               at(i + tri[2][0], j + tri[2][1]));
        }
      };
      parts[gi].tris.reserve(static_cast<std::size_t>(2 * x.nu * x.nv));
      parts[gi].nodes.reserve(static_cast<std::size_t>(x.nu * x.nv));
      GridTree<decltype(cell)>(pts, x.nu, x.nv, cell, parts[gi]);
    });
    lo = Vec3::Constant(kInf);
    hi = Vec3::Constant(-kInf);
    for (std::size_t gi = 0; gi < g.size(); ++gi) {
      lo = lo.cwiseMin(part_lo[gi]);
      hi = hi.cwiseMax(part_hi[gi]);
    }
    clippers.clear();
    tree.assemble(std::move(parts));
  }

  /// How far beyond the box grown by the radius the solids run: 1 model unit, or the
  /// mesh box's diagonal where that is smaller. (A fixed 1 made a part 1e-12 across
  /// check a holder 1e12 times its size, whose top sweeps the model at every turn.)
  double margin() const { return std::min(1.0, (hi - lo).norm()); }

  /// The top of the holder axis starting at p along a, for a holder of radius `rad`:
  /// where the axis leaves the mesh's box grown by rad (the holder's side still sweeps
  /// the box after its axis has left the box itself).
  double reach(const Vec3& p, const Vec3& a, double below, double rad) const {
    const double grow = rad + margin();
    double r = exit_distance(p, a, lo.array() - grow, hi.array() + grow);
    if (o.tool_length > 0) r = std::min(r, std::max(0.0, o.tool_length - below));
    return r;
  }

  /// Does some triangle meet the solid? The hierarchy, or (exhaustive) every triangle.
  bool any(const ToolSolid& h, InterferenceChecker::Blocker* slot = nullptr) const {
    if (o.exhaustive) return tree.any_exhaustive(h);
    // The triangle that blocked this slot's last query first (the same cone direction at
    // the previous position of a pass): along a pass the same triangles block.
    if (slot) {
      const Bvh::Ref r{slot->patch, slot->triangle};
      if (tree.valid(r) && h.hits(tree.at(r))) return true;
    }
    // The triangles that made this thread's last colliding queries collide, first: the
    // cone search's neighbouring axes and a pass's next positions are mostly blocked by
    // the same ones, and a triangle that meets the solid answers without a traversal.
    // Any triangle of this mesh that meets it decides the same answer (the hierarchy
    // only prunes), so entries left by another checker are harmless, only range checked.
    thread_local std::array<Bvh::Ref, 4> recent;
    for (std::size_t k = 0; k < recent.size(); ++k)
      if (tree.valid(recent[k]) && h.hits(tree.at(recent[k]))) {
        std::rotate(recent.begin(), recent.begin() + static_cast<std::ptrdiff_t>(k),
                    recent.begin() + static_cast<std::ptrdiff_t>(k) + 1);
        if (slot) *slot = {recent[0].patch, recent[0].tri};
        return true;
      }
    // The search starts next to the slot's (or the last) blocker, which missed: a triangle
    // next to it mostly meets the solid (the blocker's slot at the next position).
    const Bvh::Ref hit = tree.any(h, slot ? Bvh::Ref{slot->patch, slot->triangle} : recent[0]);
    if (hit.patch < 0) return false;
    std::rotate(recent.begin(), recent.end() - 1, recent.end());
    recent[0] = hit;
    if (slot) *slot = {hit.patch, hit.tri};
    return true;
  }

  bool capsule(const Vec3& p, const Vec3& q, double rad, bool above_p = false,
               InterferenceChecker::Blocker* slot = nullptr) const {
    if (tree.size() == 0 || !(rad > 0)) return false;
    ToolSolid h;
    h.p = p, h.q = q, h.rad = rad;
    h.above_p = above_p;
    h.prepare();
    return any(h, slot);
  }
};

InterferenceChecker::InterferenceChecker(const Model& model, const InterferenceOptions& options) {
  if (model.surfaces.empty()) throw ArgumentError("interference check: empty model");
  if (!(options.tolerance > 0) || !std::isfinite(options.tolerance))
    throw ArgumentError("interference check: tolerance must be > 0");
  if (options.mesh_chordal < 0 || options.tool_length < 0 || !(options.max_tilt >= 0) ||
      options.max_tilt > 1.5707963267948966 || options.tilt_steps < 1 || options.azimuths < 1 ||
      options.max_triangles < 2)
    throw ArgumentError("interference check: option out of range");
  impl_ = std::make_unique<Impl>(model, options);
}

InterferenceChecker::~InterferenceChecker() = default;
InterferenceChecker::InterferenceChecker(InterferenceChecker&&) noexcept = default;
InterferenceChecker& InterferenceChecker::operator=(InterferenceChecker&&) noexcept = default;

double InterferenceChecker::tolerance() const {
  return impl_->o.tolerance;
}
double InterferenceChecker::mesh_chordal() const {
  return impl_->chordal;
}
long InterferenceChecker::triangles() const {
  return impl_->tree.size();
}

bool InterferenceChecker::flat_collides(const Vec3& tip, const Vec3& axis, double radius) const {
  // The cylinder from t above the tip (the face may touch the surface) to the reach.
  const Impl& m = *impl_;
  const double t = m.o.tolerance;
  if (m.tree.size() == 0 || !(radius > t)) return false;
  return cylinder_collides(tip, axis, t, m.reach(tip, axis, 0, radius), radius);
}

bool InterferenceChecker::ball_collides(const Vec3& centre, const Vec3& axis, double radius) const {
  const Impl& m = *impl_;
  const double top = m.reach(centre, axis, 2 * radius, radius);
  return m.capsule(centre, centre + top * axis, radius - m.o.tolerance);
}

bool InterferenceChecker::holder_collides(const Vec3& centre, const Vec3& axis, double radius,
                                          Blocker* blocker) const {
  const Impl& m = *impl_;
  const double top = m.reach(centre, axis, 2 * radius, radius);
  return m.capsule(centre, centre + top * axis, radius - m.o.tolerance, true, blocker);
}

bool InterferenceChecker::cylinder_collides(const Vec3& base, const Vec3& axis, double from,
                                            double to, double radius) const {
  const Impl& m = *impl_;
  if (m.tree.size() == 0 || !(radius > m.o.tolerance) || !(to > from)) return false;
  ToolSolid h;
  h.flat = true;
  h.tip = base, h.a = axis;
  h.e1 = axis.unitOrthogonal();
  h.e2 = axis.cross(h.e1);
  h.s0 = from;
  h.s1 = to;
  h.rad = radius - m.o.tolerance;
  h.p = base + from * axis, h.q = base + to * axis;
  h.prepare();
  return m.any(h);
}

double InterferenceChecker::max_reach(const Vec3& tip, double radius) const {
  const Impl& m = *impl_;
  // The solids run to the box grown by radius + margin (Impl::reach): its farthest corner.
  const double grow = radius + m.margin();
  double far2 = 0;
  for (int c = 0; c < 8; ++c) {
    Vec3 corner;
    for (int i = 0; i < 3; ++i) corner[i] = (c >> i & 1) ? m.hi[i] + grow : m.lo[i] - grow;
    far2 = std::max(far2, (corner - tip).squaredNorm());
  }
  const double far = std::sqrt(far2) * (1 + 1e-12);
  return m.o.tool_length > 0 ? std::min(far, m.o.tool_length) : far;
}

bool InterferenceChecker::sphere_collides(const Vec3& centre, double radius) const {
  return impl_->capsule(centre, centre, radius - impl_->o.tolerance);
}

namespace {

/// The cosines and sines of the cone's tilts and azimuths (clear_axis()), computed once
/// per thread and options: the same values as computed in place.
struct ConeTable {
  int tilt_steps = 0, azimuths = 0;
  double max_tilt = -1;
  std::vector<double> cos_th, sin_th;  ///< [k], tilt k
  std::vector<double> cos_ph, sin_ph;  ///< [s + azimuths], azimuth s in [-azimuths, azimuths]

  static const ConeTable& of(const InterferenceOptions& o) {
    thread_local ConeTable t;
    if (t.tilt_steps != o.tilt_steps || t.azimuths != o.azimuths || !(t.max_tilt == o.max_tilt)) {
      const double pi = 3.14159265358979323846;
      t.tilt_steps = o.tilt_steps, t.azimuths = o.azimuths, t.max_tilt = o.max_tilt;
      t.cos_th.assign(static_cast<std::size_t>(o.tilt_steps + 1), 0.0);
      t.sin_th = t.cos_th;
      for (int k = 1; k <= o.tilt_steps; ++k) {
        const double th = o.max_tilt * k / o.tilt_steps;
        t.cos_th[static_cast<std::size_t>(k)] = std::cos(th);
        t.sin_th[static_cast<std::size_t>(k)] = std::sin(th);
      }
      t.cos_ph.assign(static_cast<std::size_t>(2 * o.azimuths + 1), 0.0);
      t.sin_ph = t.cos_ph;
      for (int s = -o.azimuths; s <= o.azimuths; ++s) {
        const double ph = 2 * pi * s / o.azimuths;
        t.cos_ph[static_cast<std::size_t>(s + o.azimuths)] = std::cos(ph);
        t.sin_ph[static_cast<std::size_t>(s + o.azimuths)] = std::sin(ph);
      }
    }
    return t;
  }
};

/// clear_ball_axis() over tests with the checker's answers (`ball(c, a)`: ball and
/// holder along a collide; `sphere(c)`: the ball alone does; `holder(c, a, slot)`:
/// ball(c, a) where sphere(c) is false, `slot` the axis's place in the search, 0 the
/// hint, 1 + (k - 1) * azimuths + j the cone's tilt k and azimuth j), so that the
/// resolver can answer repeated positions from its memo and keep each slot's blocker;
/// `cone_blocked(start, record)`: with record false, is every axis of the cone searched
/// from azimuth `start` known blocked here (false: unknown); true records that it is.
template <class Ball, class Sphere, class Holder, class ConeMemo>
std::optional<Vec3> clear_axis(const InterferenceOptions& o, const Vec3& centre, const Vec3& normal,
                               const Vec3& hint, Ball&& ball, Sphere&& sphere, Holder&& holder,
                               ConeMemo&& cone_blocked) {
  // The capsule along the normal first: clear (the common case), it answers alone; the
  // ball alone is tested only when it is not (the capsule contains the ball).
  if (!ball(centre, normal)) return normal;
  if (sphere(centre)) return std::nullopt;
  const double cos_max = std::cos(o.max_tilt) - 1e-12;
  // From here on the ball alone is clear: the holder tests skip the ball's half below.
  if (hint.dot(normal) >= cos_max && !holder(centre, hint, 0)) return hint;
  // The cone, least tilt first.
  // The grid of the cone is fixed (azimuth 0 towards +z, else any fixed direction off
  // the normal): `verify` tests the same tool-axis model. Least tilt first; within a
  // tilt, the azimuths nearest the hint's first (a smooth axis).
  Vec3 e1 = Vec3::UnitZ() - Vec3::UnitZ().dot(normal) * normal;
  if (e1.norm() < 1e-6) e1 = normal.unitOrthogonal();
  e1.normalize();
  const Vec3 e2 = normal.cross(e1);
  const Vec3 hp = hint - hint.dot(normal) * normal;
  const double pi = 3.14159265358979323846;
  const double hint_phase = hp.norm() > 1e-9 ? std::atan2(hp.dot(e2), hp.dot(e1)) : 0.0;
  const int start = static_cast<int>(std::lround(hint_phase / (2 * pi) * o.azimuths));
  // Asked again where every axis of this cone was blocked (the same centre, normal and
  // start: the same axes, bit for bit): blocked again.
  if (cone_blocked(start, false)) return std::nullopt;
  const ConeTable& tab = ConeTable::of(o);
  for (int k = 1; k <= o.tilt_steps; ++k) {
    const double cos_th = tab.cos_th[static_cast<std::size_t>(k)];
    const double sin_th = tab.sin_th[static_cast<std::size_t>(k)];
    for (int j = 0; j < o.azimuths; ++j) {
      // start, start + 1, start - 1, start + 2, ...
      const int s = start + (j + 1) / 2 * (j % 2 == 1 ? 1 : -1);
      const std::size_t ts = static_cast<std::size_t>(s + o.azimuths);
      const Vec3 a = cos_th * normal + sin_th * (tab.cos_ph[ts] * e1 + tab.sin_ph[ts] * e2);
      const int slot = 1 + (k - 1) * o.azimuths + ((s % o.azimuths) + o.azimuths) % o.azimuths;
      if (!holder(centre, a, slot)) return a;
    }
  }
  cone_blocked(start, true);
  return std::nullopt;
}

}  // namespace

std::optional<Vec3> InterferenceChecker::clear_ball_axis(const Vec3& centre, double radius,
                                                         const Vec3& normal,
                                                         const Vec3& hint) const {
  return clear_axis(
      impl_->o, centre, normal, hint,
      [&](const Vec3& c, const Vec3& a) { return ball_collides(c, a, radius); },
      [&](const Vec3& c) { return sphere_collides(c, radius); },
      [&](const Vec3& c, const Vec3& a, int) { return holder_collides(c, a, radius); },
      [](int, bool) { return false; });
}

const InterferenceOptions& InterferenceChecker::options() const {
  return impl_->o;
}

namespace {

/// A tool position along a pass: interpolated linearly between CL points.
struct Sample {
  Vec2 uv;
  Vec3 cc;
  ClPoint cl;
};

Sample lerp(const Pass& p, std::size_t k, double f) {
  if (f <= 0) return {p.uv[k], p.cc[k], p.cl[k]};
  const std::size_t m = k + 1;
  Sample s;
  s.uv = (1 - f) * p.uv[k] + f * p.uv[m];
  s.cc = (1 - f) * p.cc[k] + f * p.cc[m];
  s.cl.tip = (1 - f) * p.cl[k].tip + f * p.cl[m].tip;
  Vec3 a = (1 - f) * p.cl[k].axis + f * p.cl[m].axis;
  s.cl.axis = a.norm() > 1e-12 ? Vec3(a.normalized()) : p.cl[k].axis;
  return s;
}

/// State of a position: flat clear, ball (normal axis clear / tilted), or inaccessible.
enum class State { FlatClear, Ball, Inaccessible };

struct Resolver {
  const Tool& flat;
  const Tool& ball;
  const InterferenceChecker& ck;
  const SurfacePointFn* evaluate = nullptr;
  const std::vector<double>* isos = nullptr;  ///< sorted iso values of this pass's family
  double stepover_ball = 0;                   ///< the ball end's step-over for strips handed to it
  double spacing_flat = 0, spacing_ball = 0;
  InterferenceReport rep;
  std::vector<Pass> out, inaccessible;

  /// The checker's answers at positions already asked about (the same ball centre and
  /// axis, bit for bit): a ball pass that meets the model is asked along the planned axis
  /// by the first scan, then per sample again when it is resolved, and the ball alone
  /// at the same centres by the accessibility refinement and by clear_axis(). A memo
  /// returns the same answers without the queries.
  struct Key {
    std::array<double, 7> x;  ///< centre, axis, and for the cone the first azimuth
    bool operator==(const Key& o) const { return x == o.x; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::size_t h = 1469598103934665603ull;
      for (double v : k.x) {
        std::uint64_t b;
        std::memcpy(&b, &v, sizeof b);
        h = (h ^ b) * 1099511628211ull;
        h ^= h >> 29;
      }
      return h;
    }
  };
  std::unordered_map<Key, bool, KeyHash> holder_memo, sphere_memo;
  /// Positions (centre, normal) where every axis of the cone was found blocked, searched
  /// from the first azimuth `start` (the azimuths' directions are computed from it).
  std::unordered_set<Key, KeyHash> blocked_cones;
  /// Per slot of the axis search (clear_axis()), the triangle that blocked it last.
  std::vector<InterferenceChecker::Blocker> blockers;

  /// ck.ball_collides(centre, axis, ball.radius), memoised; `ball_clear`: the ball
  /// alone is known clear there (ck.holder_collides(), the same answer).
  bool holder_collides(const Vec3& centre, const Vec3& axis, bool ball_clear = false,
                       int slot = -1) {
    InterferenceChecker::Blocker* b = nullptr;
    if (slot >= 0) {
      if (blockers.empty())
        blockers.resize(
            static_cast<std::size_t>(1 + ck.options().tilt_steps * ck.options().azimuths));
      b = &blockers[static_cast<std::size_t>(slot)];
    }
    // The cone's axes go without the memo: asked again at the same position, a blocked
    // one is answered by its slot's triangle as fast as by a lookup, and most are asked
    // once (the memo's inserts cost more than its hits saved).
    if (slot > 0) return ck.holder_collides(centre, axis, ball.radius, b);
    const Key k{{centre.x(), centre.y(), centre.z(), axis.x(), axis.y(), axis.z()}};
    const auto it = holder_memo.find(k);
    if (it != holder_memo.end()) return it->second;
    const bool r = ball_clear ? ck.holder_collides(centre, axis, ball.radius, b)
                              : ck.ball_collides(centre, axis, ball.radius);
    holder_memo.emplace(k, r);
    return r;
  }
  /// ck.sphere_collides(centre, ball.radius), memoised.
  bool ball_alone_collides(const Vec3& centre) {
    const Key k{{centre.x(), centre.y(), centre.z(), 0, 0, 0}};
    const auto it = sphere_memo.find(k);
    if (it != sphere_memo.end()) return it->second;
    const bool r = ck.sphere_collides(centre, ball.radius);
    sphere_memo.emplace(k, r);
    return r;
  }
  std::optional<Vec3> clear_ball_axis(const Vec3& centre, const Vec3& normal, const Vec3& hint) {
    return clear_axis(
        ck.options(), centre, normal, hint,
        [&](const Vec3& c, const Vec3& a) { return holder_collides(c, a); },
        [&](const Vec3& c) { return ball_alone_collides(c); },
        [&](const Vec3& c, const Vec3& a, int slot) { return holder_collides(c, a, true, slot); },
        [&](int start, bool record) {
          const Key k{{centre.x(), centre.y(), centre.z(), normal.x(), normal.y(), normal.z(),
                       static_cast<double>(start)}};
          if (record) return blocked_cones.insert(k).second;
          return blocked_cones.count(k) > 0;
        });
  }

  /// The ball-end position at a sample of a pass (ball CL from the planner, or a flat
  /// CL handed over: tip at the CC point, axis the normal).
  struct BallPose {
    bool ok = false;
    bool tilted = false;
    ClPoint cl;
  };

  BallPose ball_pose(const Sample& s, bool from_flat, const Vec3& hint) {
    ++rep.positions_checked;
    const Vec3 axis = s.cl.axis;
    const Vec3 centre =
        from_flat ? Vec3(s.cc + ball.radius * axis) : Vec3(s.cl.tip + ball.radius * axis);
    const std::optional<Vec3> a = clear_ball_axis(centre, axis, hint);
    BallPose p;
    if (!a) return p;
    p.ok = true;
    p.tilted = (*a - axis).norm() > 1e-12;
    p.cl.axis = *a;
    p.cl.tip = centre - ball.radius * *a;
    return p;
  }

  /// Are the positions between two ball-end poses (tip and axis interpolated, as the
  /// machine moves) clear? Checked every 0.05 rad of axis turn and every ball spacing of
  /// the tip's travel, and the upper part's sweep between those (sweep_clear()): a
  /// position moved across its iso curve (shift) is joined to its neighbours by a move
  /// across the strip, which no sample of the pass has checked.
  bool move_is_clear(const ClPoint& a, const ClPoint& b) {
    const double angle = std::acos(std::clamp(a.axis.dot(b.axis), -1.0, 1.0));
    const double travel = (b.tip - a.tip).norm();
    const int m = std::max(
        static_cast<int>(std::ceil(angle / 0.05)),
        spacing_ball > 0 ? static_cast<int>(std::min(1e6, std::ceil(travel / spacing_ball))) : 1);
    ClPoint prev = a;
    for (int j = 1; j <= m; ++j) {
      const double f = static_cast<double>(j) / m;
      ClPoint here = b;
      if (j < m) {
        here.tip = (1 - f) * a.tip + f * b.tip;
        here.axis = (1 - f) * a.axis + f * b.axis;
        if (here.axis.norm() < 1e-9) return false;  // opposite axes: no interpolation
        here.axis.normalize();
        ++rep.positions_checked;
        if (holder_collides(here.tip + ball.radius * here.axis, here.axis)) return false;
      }
      if (!sweep_clear(prev, here, false, spacing_ball, 0)) return false;
      prev = here;
    }
    return true;
  }

  /// sweep_clear()'s test of one move: Clear (nothing to test, or the cylinder misses the
  /// mesh), Meets (split the move: `mid` is its middle pose), Opposite (opposite axes, no
  /// interpolation).
  enum class Sweep { Clear, Meets, Opposite };
  Sweep sweep(const ClPoint& a, const ClPoint& b, double R, double spacing, ClPoint& mid) {
    const double dth = std::atan2(a.axis.cross(b.axis).norm(), a.axis.dot(b.axis));
    if (!(dth > 0)) return Sweep::Clear;  // a translation: the positions' spacing covers it
    const double dtip = (b.tip - a.tip).norm();
    const double L = std::max(ck.max_reach(a.tip, R), ck.max_reach(b.tip, R)) + R;
    const double lambda0 = std::max(2 * R, std::max(0.0, spacing - dtip) / dth);
    if (lambda0 >= L) return Sweep::Clear;
    Vec3 axis = a.axis + b.axis;
    if (axis.norm() < 1e-9) return Sweep::Opposite;
    axis.normalize();
    mid = {0.5 * (a.tip + b.tip), axis};
    const double sn = std::sin(dth / 2), cs = std::cos(dth / 2);
    const double lower = lambda0 * cs - dtip / 2 - R * sn, upper = L + dtip / 2 + R * sn;
    ++rep.positions_checked;
    return ck.cylinder_collides(mid.tip, mid.axis, lower, upper, R + dtip / 2 + L * dth / 2)
               ? Sweep::Meets
               : Sweep::Clear;
  }

  /// Does the tool's part more than 2 R above the tip (R its radius) stay clear while
  /// it moves from pose a to pose b (tip linear, axis on the arc between a's and b's)?
  /// A point s above the tip moves at most dtip + s dtheta, so below
  /// lambda0 = max(2 R, (spacing - dtip) / dtheta) it moves no more than the tip's own
  /// sampling allows (or is the cutting part, sampled as the tip), and above it every
  /// position of the move lies inside one cylinder around the middle pose's axis
  /// (bisecting a's and b's): radius R + dtip / 2 + L dtheta / 2 (L the solid's reach),
  /// heights from lambda0 cos(dtheta / 2) - dtip / 2 - R sin(dtheta / 2) to
  /// L + dtip / 2 + R sin(dtheta / 2). Clear: the move is. Else the middle pose is
  /// checked and both halves again (halving dtheta doubles lambda0), down to moves whose
  /// upper part moves no more than the spacing. False: a position of the move collides,
  /// or 24 halvings did not settle it.
  bool sweep_clear(const ClPoint& a, const ClPoint& b, bool flat_tool, double spacing, int depth) {
    ClPoint mid;
    const Sweep sw = sweep(a, b, flat_tool ? flat.radius : ball.radius, spacing, mid);
    if (sw != Sweep::Meets) return sw == Sweep::Clear;
    if (depth >= 24) return false;
    ++rep.positions_checked;
    const bool hit = flat_tool ? ck.flat_collides(mid.tip, mid.axis, flat.radius)
                               : holder_collides(mid.tip + ball.radius * mid.axis, mid.axis);
    if (hit) return false;
    return sweep_clear(a, mid, flat_tool, spacing, depth + 1) &&
           sweep_clear(mid, b, flat_tool, spacing, depth + 1);
  }

  /// Moves an inaccessible position across its iso curve towards the neighbours.
  void shift(const Pass& p, Sample& s, BallPose& pose, const Vec3& hint) {
    if (!evaluate || !*evaluate || !isos || isos->size() < 2) return;
    const std::vector<double>& w = *isos;
    const auto it = std::lower_bound(w.begin(), w.end(), p.iso);
    // The neighbouring iso values below and above: a planned pass's, or, for a pass the
    // check added inside a strip (densify_strips), the strip's two curves.
    const bool planned = it != w.end() && *it == p.iso;
    if (!planned && (it == w.begin() || it == w.end())) return;
    const std::size_t k = static_cast<std::size_t>(it - w.begin());
    // (Plain doubles with flags: GCC 12 warns about std::optional<double> here.)
    const bool has_below = !planned || k > 0, has_above = !planned || k + 1 < w.size();
    const double below = has_below ? w[k - 1] : 0.0;
    const double above = !has_above ? 0.0 : planned ? w[k + 1] : w[k];
    const double t = p.direction == Direction::U ? s.uv.x() : s.uv.y();
    // The position a fraction f of the way towards `to`, with its clear axis (none:
    // off the face, or no axis clears it).
    struct Try {
      Vec2 uv;
      Vec3 point, normal, centre;
      std::optional<Vec3> axis;
      bool on_face = false;
    };
    auto attempt = [&](double to, double f) {
      Try x;
      const double iso = p.iso + f * (to - p.iso);
      x.uv = p.direction == Direction::U ? Vec2(t, iso) : Vec2(iso, t);
      const auto sn = (*evaluate)(p.surface, x.uv);
      if (!sn) return x;
      x.on_face = true;
      x.point = sn->first;
      x.normal = sn->second;
      x.centre = sn->first + ball.radius * sn->second;
      ++rep.positions_checked;
      x.axis = clear_ball_axis(x.centre, sn->second, hint);
      return x;
    };
    // Per side, the point of the last fraction found blocked (the position itself first).
    Vec3 blocked_at[2] = {s.cc, s.cc};
    for (double f : {1.0 / 3, 2.0 / 3})
      for (int side : {-1, 1}) {
        if (!(side < 0 ? has_below : has_above)) continue;
        const double to = side < 0 ? below : above;
        Try x = attempt(to, f);
        if (!x.axis) {
          if (x.on_face) blocked_at[side > 0] = x.point;
          continue;
        }
        // Towards the blocked side as far as the tool gets: bisected between the last
        // fraction known blocked on this side and f, until the two points are within half
        // the ball's spacing (the band left between the cut and the blocked region then
        // holds no scallop above h that the tool could have reached).
        double blocked = f > 0.5 ? 1.0 / 3 : 0.0, reached = f;
        Vec3 blocked_point = blocked_at[side > 0];
        for (int step = 0;
             step < 6 && spacing_ball > 0 && (x.point - blocked_point).norm() > 0.5 * spacing_ball;
             ++step) {
          const double mid = 0.5 * (blocked + reached);
          const Try m = attempt(to, mid);
          if (m.axis) {
            reached = mid;
            x = m;
          } else {
            blocked = mid;
            if (m.on_face) blocked_point = m.point;
          }
        }
        ++rep.shifted;
        s.uv = x.uv;
        s.cc = x.point;
        pose.ok = true;
        pose.tilted = (*x.axis - x.normal).norm() > 1e-12;
        pose.cl.axis = *x.axis;
        pose.cl.tip = x.centre - ball.radius * *x.axis;
        // Report the tilt against this position's own normal.
        s.cl.axis = x.normal;
        return;
      }
  }

  State flat_state(const Sample& s) {
    ++rep.positions_checked;
    return ck.flat_collides(s.cl.tip, s.cl.axis, flat.radius) ? State::Ball : State::FlatClear;
  }

  /// Dense samples of a pass: the CL points and sub-positions spaced <= `spacing`.
  struct Dense {
    std::vector<Sample> s;
    std::vector<bool> original;
    std::vector<std::pair<std::size_t, double>> where;  ///< (move, fraction)
  };
  static Dense densify(const Pass& p, double spacing) {
    Dense d;
    for (std::size_t k = 0; k < p.cl.size(); ++k) {
      d.s.push_back(lerp(p, k, 0));
      d.original.push_back(true);
      d.where.push_back({k, 0.0});
      if (k + 1 == p.cl.size()) break;
      const double len =
          std::max((p.cl[k + 1].tip - p.cl[k].tip).norm(), (p.cc[k + 1] - p.cc[k]).norm());
      const int m = static_cast<int>(std::ceil(len / spacing));
      for (int j = 1; j < m; ++j) {
        const double f = static_cast<double>(j) / m;
        d.s.push_back(lerp(p, k, f));
        d.original.push_back(false);
        d.where.push_back({k, f});
      }
    }
    return d;
  }

  /// Dense samples added between two clear ones where the tool's upper part may meet the
  /// mesh on the way (sweep_clear()'s cylinder meets it): the middle of the move between
  /// them, and, while that one is clear too, again in both halves, as sweep_clear()
  /// splits. `clear[i]`: sample i is clear (computed for the added ones by `is_clear`).
  /// True when some added sample is not clear.
  template <class IsClear>
  bool refine_sweeps(const Pass& p, Dense& d, std::vector<bool>& clear, bool flat_tool,
                     double spacing, IsClear&& is_clear) {
    if (d.s.size() < 2) return false;
    const double R = flat_tool ? flat.radius : ball.radius;
    Dense out;
    std::vector<bool> out_clear;
    bool added_colliding = false;
    // Samples between fractions f0 and f1 of move k (a and b the clear samples there).
    std::function<void(std::size_t, double, double, const Sample&, const Sample&, int)> split =
        [&](std::size_t k, double f0, double f1, const Sample& a, const Sample& b, int depth) {
          ClPoint middle;
          if (depth >= 24 || sweep(a.cl, b.cl, R, spacing, middle) != Sweep::Meets) return;
          const double fm = 0.5 * (f0 + f1);
          const Sample m = lerp(p, k, fm);
          const bool ok = is_clear(m);
          if (ok) split(k, f0, fm, a, m, depth + 1);
          out.s.push_back(m);
          out.original.push_back(false);
          out.where.push_back({k, fm});
          out_clear.push_back(ok);
          added_colliding = added_colliding || !ok;
          if (ok) split(k, fm, f1, m, b, depth + 1);
        };
    for (std::size_t i = 0; i < d.s.size(); ++i) {
      out.s.push_back(d.s[i]);
      out.original.push_back(d.original[i]);
      out.where.push_back(d.where[i]);
      out_clear.push_back(clear[i]);
      if (i + 1 == d.s.size() || !clear[i] || !clear[i + 1]) continue;
      const std::size_t k = d.where[i].first;
      const double f1 = d.where[i + 1].first == k ? d.where[i + 1].second : 1.0;
      split(k, d.where[i].second, f1, d.s[i], d.s[i + 1], 0);
    }
    d = std::move(out);
    clear = std::move(out_clear);
    return added_colliding;
  }

  /// Bisects the change of `state` between two dense samples; returns the sample on
  /// the `a` side nearest the change and the one on the `b` side.
  template <class F>
  std::pair<Sample, Sample> bisect(const Pass& p, std::pair<std::size_t, double> a,
                                   std::pair<std::size_t, double> b, double resolution,
                                   F&& same_as_a) {
    // Both on one move, or b at the next CL point (fraction 1 of a's move).
    const std::size_t k = a.first;
    double fa = a.second, fb = b.first == k ? b.second : 1.0;
    const double len = (k + 1 < p.cl.size()) ? (p.cc[k + 1] - p.cc[k]).norm() : 0.0;
    while ((fb - fa) * len > resolution) {
      const double f = 0.5 * (fa + fb);
      if (same_as_a(lerp(p, k, f)))
        fa = f;
      else
        fb = f;
    }
    return {lerp(p, k, fa), fb >= 1.0 ? lerp(p, k + 1, 0) : lerp(p, k, fb)};
  }

  static Pass piece_of(const Pass& p) {
    Pass q = p;
    q.uv.clear(), q.cc.clear(), q.cl.clear();
    return q;
  }
  static void push(Pass& q, const Sample& s) {
    if (!q.cl.empty() && (q.cl.back().tip - s.cl.tip).norm() == 0 &&
        (q.cl.back().axis - s.cl.axis).norm() == 0)
      return;  // a repeated boundary sample
    q.uv.push_back(s.uv);
    q.cc.push_back(s.cc);
    q.cl.push_back(s.cl);
  }
  static double running(const Pass& q, const Vec2& uv) {
    return q.direction == Direction::U ? uv.x() : uv.y();
  }
  void emit(Pass q, std::vector<Pass>& to) {
    if (q.cc.empty()) return;
    if (q.reason == PassReason::Inaccessible) q.cl.clear();  // reported, not cut
    q.t0 = running(q, q.uv.front());
    q.t1 = running(q, q.uv.back());
    to.push_back(std::move(q));
  }

  /// The position halfway between two samples handed over from the flat end (tip at the
  /// CC point, axis the normal): on the surface when it can be evaluated, else
  /// interpolated. Empty: the point is off the face.
  std::optional<Sample> halfway(const Pass& p, const Sample& a, const Sample& b) const {
    const Vec2 uv = 0.5 * (a.uv + b.uv);
    if (evaluate && *evaluate) {
      const auto sn = (*evaluate)(p.surface, uv);
      if (!sn) return std::nullopt;
      return Sample{uv, sn->first, {sn->first, sn->second}};
    }
    Sample m;
    m.uv = uv;
    m.cc = 0.5 * (a.cc + b.cc);
    m.cl.tip = 0.5 * (a.cl.tip + b.cl.tip);
    const Vec3 axis = a.cl.axis + b.cl.axis;
    m.cl.axis = axis.norm() > 1e-12 ? Vec3(axis.normalized()) : a.cl.axis;
    return m;
  }

  /// Samples handed over from the flat end are as sparse as the flat end's positions:
  /// where the ball's accessibility changes between two of them, the change is bisected
  /// to a hundredth of the ball's spacing (as for the planner's ball passes), so that
  /// the cut piece runs up to the change and the piece cut out starts there.
  std::vector<Sample> refine_access_changes(const Pass& p, const std::vector<Sample>& s) {
    if (s.size() < 2) return s;
    const double res = spacing_ball / 100;
    std::vector<Sample> out;
    out.reserve(s.size());
    Vec3 hint = s.front().cl.axis;
    bool ok_prev = false;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const BallPose here = ball_pose(s[i], true, hint);
      if (i > 0 && here.ok != ok_prev) {
        Sample a = s[i - 1], b = s[i];
        const Vec3 h0 = hint;
        while ((a.cc - b.cc).norm() > res) {
          const std::optional<Sample> m = halfway(p, a, b);
          if (!m) break;
          if (ball_pose(*m, true, h0).ok == ok_prev)
            a = *m;
          else
            b = *m;
        }
        out.push_back(a);
        out.push_back(b);
      }
      out.push_back(s[i]);
      if (here.ok) hint = here.cl.axis;
      ok_prev = here.ok;
    }
    return out;
  }

  /// A ball piece (planner's ball pass, or flat samples handed over): tilt or cut out.
  void resolve_ball(const Pass& p, const std::vector<Sample>& given, bool from_flat,
                    bool intermediate = false) {
    const std::vector<Sample> s =
        from_flat && spacing_ball > 0 ? refine_access_changes(p, given) : given;
    // Poses of every sample; bisection at changes of accessibility.
    std::vector<BallPose> pose(s.size());
    Vec3 hint = s.empty() ? Vec3::UnitZ() : s.front().cl.axis;
    std::vector<Sample> moved = s;
    for (std::size_t i = 0; i < s.size(); ++i) {
      pose[i] = ball_pose(s[i], from_flat, hint);
      if (!pose[i].ok) shift(p, moved[i], pose[i], hint);
      if (pose[i].ok) hint = pose[i].cl.axis;
    }
    Pass cur = piece_of(p), gap = piece_of(p);
    cur.tool = ToolKind::Ball;
    if (from_flat) cur.reason = PassReason::Interference;
    gap.tool = ToolKind::Ball;
    gap.reason = PassReason::Inaccessible;
    bool any_tilt = false;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (pose[i].ok && !cur.cl.empty() && !move_is_clear(cur.cl.back(), pose[i].cl)) {
        // The axis turns between the two and the positions in between meet the model:
        // end the pass here; the linking retracts along the axis and plunges again.
        emit(std::move(cur), out);
        cur = piece_of(p);
        cur.tool = ToolKind::Ball;
        if (from_flat) cur.reason = PassReason::Interference;
      }
      if (pose[i].ok) {
        if (!gap.cc.empty()) {
          emit(std::move(gap), inaccessible);
          gap = piece_of(p);
          gap.tool = ToolKind::Ball;
          gap.reason = PassReason::Inaccessible;
        }
        Sample q = moved[i];
        q.cl = pose[i].cl;
        push(cur, q);
        rep.tilted += pose[i].tilted;
        if (pose[i].tilted) {
          any_tilt = true;
          rep.max_tilt_used =
              std::max(rep.max_tilt_used,
                       std::acos(std::clamp(pose[i].cl.axis.dot(moved[i].cl.axis), -1.0, 1.0)));
        }
      } else {
        ++rep.inaccessible;
        if (cur.cc.size() >= 1) {
          // A single accessible point between gaps still cuts (a plunge and retract).
          emit(std::move(cur), out);
          cur = piece_of(p);
          cur.tool = ToolKind::Ball;
          if (from_flat) cur.reason = PassReason::Interference;
        }
        push(gap, s[i]);
      }
    }
    (void)any_tilt;
    emit(std::move(cur), out);
    emit(std::move(gap), inaccessible);
    if (from_flat && !intermediate) densify_strips(p, s);
  }

  /// Flat positions handed to the ball end keep the flat end's wide step-over: add ball
  /// passes across each neighbouring strip over the same running-parameter range, at
  /// fractions k / m of the way to the neighbour, m = ceil(D / s_ball) with D the strip's
  /// largest 3-D width there; this pass takes k = 1 .. floor(m / 2), whose last pass is
  /// within s_ball / 2 of the strip's middle; the neighbour's half is cut by the neighbour
  /// (flat: within its own planned step-over, which leaves at most h at the middle; handed
  /// on as well: by its own intermediate passes). ceil(m / 2) added, for odd m, a pass in
  /// the neighbour's half, and both of a strip's curves handed on cut all of it twice.
  void densify_strips(const Pass& p, const std::vector<Sample>& s) {
    if (!evaluate || !*evaluate || !isos || !(stepover_ball > 0) || s.empty()) return;
    const std::vector<double>& w = *isos;
    const auto it = std::lower_bound(w.begin(), w.end(), p.iso);
    if (it == w.end() || *it != p.iso) return;
    const std::size_t k0 = static_cast<std::size_t>(it - w.begin());
    auto at = [&](const Sample& x, double iso) {
      const double t = p.direction == Direction::U ? x.uv.x() : x.uv.y();
      const Vec2 uv = p.direction == Direction::U ? Vec2(t, iso) : Vec2(iso, t);
      return std::make_pair(uv, (*evaluate)(p.surface, uv));
    };
    for (int side : {-1, 1}) {
      if ((side < 0 && k0 == 0) || (side > 0 && k0 + 1 == w.size())) continue;
      const double other = w[side < 0 ? k0 - 1 : k0 + 1];
      // The strip's width at each sample. Where the neighbour's point is off the face (a
      // trim loop running along the neighbouring iso curve counts either side of it), the
      // width is extrapolated from a point a little short of it.
      double width = 0;
      for (const Sample& x : s)
        for (double f : {1.0, 0.999, 0.99, 0.9, 0.5})
          if (const auto q = at(x, p.iso + f * (other - p.iso)).second) {
            width = std::max(width, (q->first - x.cc).norm() / f);
            break;
          }
      const int parts = static_cast<int>(std::ceil(width / stepover_ball));
      if (parts < 2) continue;
      for (int k = 1; k <= parts / 2; ++k) {
        const double iso = p.iso + (other - p.iso) * k / parts;
        Pass q = piece_of(p);
        q.iso = iso;
        // A sample off the face (a hole or a trim between the two curves) ends the piece:
        // joining the samples on either side would move the tool straight across.
        std::vector<Sample> run;
        auto finish = [&] {
          if (run.empty()) return;
          ++rep.intermediate_passes;
          resolve_ball(q, run, true, true);
          run.clear();
        };
        // The face's edge between an on-face sample and an off-face one, bisected to a
        // hundredth of the ball's spacing: the piece runs up to it (a trim edge slanted
        // across the strip would otherwise leave the stretch before it uncut).
        auto edge = [&](Sample on, Vec2 off) {
          const double res = spacing_ball / 100;
          for (int it = 0; it < 60; ++it) {
            const Vec2 mid = 0.5 * (on.uv + off);
            const auto sm = (*evaluate)(p.surface, mid);
            if (sm) {
              // The stretch left to the edge is as long as the step just made.
              const bool close = (sm->first - on.cc).norm() <= res;
              on = {mid, sm->first, {sm->first, sm->second}};
              if (close) break;
            } else {
              off = mid;
            }
          }
          return on;
        };
        std::optional<Sample> prev_on;
        std::optional<Vec2> prev_off;
        for (const Sample& x : s) {
          const auto [uv, sn] = at(x, iso);
          if (!sn) {
            if (prev_on) run.push_back(edge(*prev_on, uv));
            finish();
            prev_on.reset();
            prev_off = uv;
            continue;
          }
          const Sample here{uv, sn->first, {sn->first, sn->second}};
          if (prev_off) run.push_back(edge(here, *prev_off));
          prev_off.reset();
          run.push_back(here);
          prev_on = here;
        }
        finish();
      }
    }
  }

  void resolve(const Pass& p) {
    resolve_pass(p);
    // Nothing repeats across passes: free the memo (every pass has its resolver).
    holder_memo = {};
    sphere_memo = {};
    blocked_cones = {};
  }

  void resolve_pass(const Pass& p) {
    if (p.cl.empty()) return;
    const bool is_flat = p.tool == ToolKind::Flat;
    const double spacing = is_flat ? spacing_flat : spacing_ball;
    Dense d = densify(p, spacing);
    const double res = spacing / 100;
    if (!is_flat) {
      // The common case first: ball and holder along the planned axis clear everywhere
      // (one query per position; the capsule contains the ball).
      bool holder = false;
      for (std::size_t i = 0; i < d.s.size() && !holder; ++i) {
        const Sample& x = d.s[i];
        ++rep.positions_checked;
        holder = holder_collides(x.cl.tip + ball.radius * x.cl.axis, x.cl.axis);
      }
      if (!holder) {
        // Every sample clear: the holder's sweeps between them too?
        std::vector<bool> clear(d.s.size(), true);
        holder = refine_sweeps(p, d, clear, false, spacing, [&](const Sample& x) {
          ++rep.positions_checked;
          return !holder_collides(x.cl.tip + ball.radius * x.cl.axis, x.cl.axis);
        });
      }
      if (!holder) {
        out.push_back(p);
        return;
      }
      // Refine the changes of the ball's own accessibility: insert the bisected samples.
      std::vector<Sample> s;
      std::vector<bool> ok(d.s.size());
      for (std::size_t i = 0; i < d.s.size(); ++i)
        ok[i] = !ball_alone_collides(d.s[i].cl.tip + ball.radius * d.s[i].cl.axis);
      for (std::size_t i = 0; i < d.s.size(); ++i) {
        s.push_back(d.s[i]);
        if (i + 1 < d.s.size() && ok[i] != ok[i + 1]) {
          const bool want = ok[i];
          auto [a, b] = bisect(p, d.where[i], d.where[i + 1], res, [&](const Sample& x) {
            return !ball_alone_collides(x.cl.tip + ball.radius * x.cl.axis) == want;
          });
          s.push_back(a);
          s.push_back(b);
        }
      }
      // Keep only the original CL points and the refined boundaries where nothing
      // changes; all dense samples where the axis is tilted (the tilt varies).
      resolve_ball(p, s, false);
      return;
    }
    std::vector<State> st(d.s.size());
    for (std::size_t i = 0; i < d.s.size(); ++i) st[i] = flat_state(d.s[i]);
    {
      // The upper part's sweeps between clear samples: samples added where it may meet
      // the mesh, with their states.
      std::vector<bool> clear(st.size());
      for (std::size_t i = 0; i < st.size(); ++i) clear[i] = st[i] == State::FlatClear;
      refine_sweeps(p, d, clear, true, spacing,
                    [&](const Sample& x) { return flat_state(x) == State::FlatClear; });
      st.resize(clear.size());
      for (std::size_t i = 0; i < clear.size(); ++i)
        st[i] = clear[i] ? State::FlatClear : State::Ball;
    }
    bool all_clear =
        std::all_of(st.begin(), st.end(), [](State x) { return x == State::FlatClear; });
    if (all_clear) {
      out.push_back(p);
      return;
    }
    // Runs of one state; boundaries bisected; flat runs keep only the original points
    // and the boundaries, ball runs go to resolve_ball with their dense samples.
    std::size_t i = 0;
    Sample carry;
    bool has_carry = false;
    while (i < d.s.size()) {
      const State state = st[i];
      std::vector<Sample> run;
      if (has_carry) run.push_back(carry);
      has_carry = false;
      std::size_t j = i;
      for (; j < d.s.size() && st[j] == state; ++j)
        if (state != State::FlatClear || d.original[j] || j == i) run.push_back(d.s[j]);
      if (j < d.s.size()) {
        auto [a, b] = bisect(p, d.where[j - 1], d.where[j], res,
                             [&](const Sample& x) { return flat_state(x) == state; });
        run.push_back(a);
        carry = b;
        has_carry = true;
      }
      if (state == State::FlatClear) {
        Pass q = piece_of(p);
        for (const Sample& x : run) push(q, x);
        emit(std::move(q), out);
      } else {
        rep.flat_to_ball += static_cast<long>(run.size());
        resolve_ball(p, run, true);
      }
      i = j;
    }
  }
};

}  // namespace

namespace {

void check_passes(const std::vector<Pass>& passes, const Tool& flat, const Tool& ball,
                  double ball_stepover) {
  for (const Tool* t : {&flat, &ball})
    if (!(t->radius > 0) || !std::isfinite(t->radius))
      throw ArgumentError(
          "resolve_interference: a tool radius must be a finite number > 0 (it is " +
          format_double(t->radius) + ")");
  if (!(ball_stepover >= 0) || !std::isfinite(ball_stepover))
    throw ArgumentError("resolve_interference: ball_stepover must be a finite number >= 0 (it is " +
                        format_double(ball_stepover) + ")");
  for (std::size_t i = 0; i < passes.size(); ++i) {
    const Pass& p = passes[i];
    if (p.cc.size() != p.cl.size() || p.uv.size() != p.cl.size())
      throw ArgumentError("resolve_interference: pass " + std::to_string(i) + " has " +
                          std::to_string(p.uv.size()) + " uv, " + std::to_string(p.cc.size()) +
                          " CC and " + std::to_string(p.cl.size()) + " CL points");
    for (std::size_t k = 0; k < p.cl.size(); ++k)
      if (!p.cl[k].tip.allFinite() || !p.cl[k].axis.allFinite() ||
          !(std::abs(p.cl[k].axis.norm() - 1) <= 1e-9))
        throw ArgumentError("resolve_interference: pass " + std::to_string(i) + ", CL point " +
                            std::to_string(k) +
                            ": tip and axis must be finite and the axis a unit vector (its "
                            "length is " +
                            format_double(p.cl[k].axis.norm()) + ")");
  }
}

}  // namespace

InterferenceResult resolve_interference(std::vector<Pass> passes, const Tool& flat,
                                        const Tool& ball, const InterferenceChecker& checker,
                                        const SurfacePointFn& evaluate, double ball_stepover,
                                        const ProgressFn& progress) {
  check_passes(passes, flat, ball, ball_stepover);
  const auto start = std::chrono::steady_clock::now();
  const double t = checker.tolerance();
  const unsigned threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  std::vector<Resolver> per_pass;
  per_pass.reserve(passes.size());
  // The iso values of every (surface, direction) family, for shifted positions.
  std::map<std::pair<int, Direction>, std::vector<double>> isos;
  for (const Pass& p : passes) isos[{p.surface, p.direction}].push_back(p.iso);
  for (auto& [key, w] : isos) {
    std::sort(w.begin(), w.end());
    w.erase(std::unique(w.begin(), w.end()), w.end());
  }
  for (std::size_t k = 0; k < passes.size(); ++k) {
    per_pass.push_back(Resolver{flat,
                                ball,
                                checker,
                                &evaluate,
                                &isos[{passes[k].surface, passes[k].direction}],
                                0,
                                0,
                                0,
                                {},
                                {},
                                {},
                                {},
                                {},
                                {},
                                {}});
    per_pass.back().spacing_flat = std::sqrt(8 * t * flat.radius);
    per_pass.back().spacing_ball = std::sqrt(8 * t * ball.radius);
    per_pass.back().stepover_ball = ball_stepover;
  }
  ProgressCounter done(progress, "interference", static_cast<long>(passes.size()));
  parallel_for(passes.size(), threads, [&](unsigned, std::size_t k) {
    per_pass[k].resolve(passes[k]);
    done.step();
  });
  InterferenceResult r;
  InterferenceReport& rep = r.report;
  rep.enabled = true;
  rep.tolerance = t;
  rep.mesh_chordal = checker.mesh_chordal();
  rep.mesh_triangles = checker.triangles();
  for (Resolver& x : per_pass) {
    for (Pass& p : x.out) r.passes.push_back(std::move(p));
    for (Pass& p : x.inaccessible) r.inaccessible.push_back(std::move(p));
    rep.positions_checked += x.rep.positions_checked;
    rep.flat_to_ball += x.rep.flat_to_ball;
    rep.tilted += x.rep.tilted;
    rep.inaccessible += x.rep.inaccessible;
    rep.shifted += x.rep.shifted;
    rep.intermediate_passes += x.rep.intermediate_passes;
    rep.max_tilt_used = std::max(rep.max_tilt_used, x.rep.max_tilt_used);
  }
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace regionmill
