// The only TU with CGAL's AABB tree. Candidates come from a box query (the box P +- r,
// rounded outward, contains every point at distance < r, so no primitive is missed;
// single-primitive trees are fine: CGAL's traversal handles them as a leaf);
// the decision is Epick's Compare_squared_distance_3, filtered and exact for double
// input. r^2 is generally not a double: it is bracketed by two doubles lo <= r^2 <= hi,
// and only a squared distance inside [lo, hi) (essentially never) goes to exact rationals.
#include <regionmill/gouge/gouge_classifier.h>

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Cartesian_converter.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include <regionmill/kernel/error.h>

namespace regionmill {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using EK = CGAL::Simple_cartesian<CGAL::Exact_rational>;
using Point = K::Point_3;
using Segment = K::Segment_3;
using Triangle = K::Triangle_3;
using SegPrim = CGAL::AABB_segment_primitive<K, std::vector<Segment>::const_iterator>;
using SegTree = CGAL::AABB_tree<CGAL::AABB_traits<K, SegPrim>>;
using TriPrim = CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>;
using TriTree = CGAL::AABB_tree<CGAL::AABB_traits<K, TriPrim>>;

Point point(const Vec3& v) {
  if (!std::isfinite(v.x()) || !std::isfinite(v.y()) || !std::isfinite(v.z())) {
    throw ArgumentError("GougeClassifier: coordinate is not finite");
  }
  return Point(v.x(), v.y(), v.z());
}

// lo <= r^2 <= hi, both doubles, equal when r * r is exact (the FMA residual is 0).
struct SquaredRadius {
  double lo, hi, r;
  explicit SquaredRadius(double rr) : r(rr) {
    if (!(rr >= 0) || !std::isfinite(rr))
      throw ArgumentError("GougeClassifier: r must be finite and >= 0");
    const double r2 = rr * rr;
    const double e = std::fma(rr, rr, -r2);
    lo = hi = r2;
    if (e > 0) hi = std::nextafter(r2, std::numeric_limits<double>::infinity());
    if (e < 0) lo = std::nextafter(r2, -std::numeric_limits<double>::infinity());
  }
};

// Exact decision "squared distance < r^2" for one primitive.
template <class Prim>
bool closer(const Point& p, const Prim& s, const SquaredRadius& q) {
  const auto cmp = K().compare_squared_distance_3_object();
  if (q.lo == q.hi) return cmp(p, s, q.lo) == CGAL::SMALLER;
  if (cmp(p, s, q.lo) == CGAL::SMALLER) return true;
  if (cmp(p, s, q.hi) != CGAL::SMALLER) return false;
  const CGAL::Cartesian_converter<K, EK> to_exact;
  const CGAL::Exact_rational r(q.r);
  return EK().compare_squared_distance_3_object()(to_exact(p), to_exact(s), r * r) == CGAL::SMALLER;
}

// Traversal of the tree with the box as query: internal nodes are pruned by box overlap
// (double comparisons, exact), leaves are decided by the exact predicate, and the
// traversal stops at the first primitive that is closer.
template <class Tree>
struct ExactNear {
  using Node = CGAL::AABB_node<typename Tree::AABB_traits>;
  const Point& p;
  const SquaredRadius& q;
  bool found = false;
  std::size_t candidates = 0;
  ExactNear(const Point& pp, const SquaredRadius& qq) : p(pp), q(qq) {}
  bool go_further() const { return !found; }
  void intersection(const CGAL::Bbox_3& box, const typename Tree::Primitive& prim) {
    const auto& d = prim.datum();
    if (!CGAL::do_overlap(box, d.bbox())) return;
    ++candidates;
    if (closer(p, d, q)) found = true;
  }
  bool do_intersect(const CGAL::Bbox_3& box, const Node& node) const {
    return CGAL::do_overlap(box, node.bbox());
  }
};

}  // namespace

struct GougeClassifier::Impl {
  std::vector<Segment> segments;
  std::vector<Triangle> triangles;
  SegTree seg_tree;
  TriTree tri_tree;

  static CGAL::Bbox_3 box(const Point& p, double r) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    return CGAL::Bbox_3(std::nextafter(p.x() - r, -inf), std::nextafter(p.y() - r, -inf),
                        std::nextafter(p.z() - r, -inf), std::nextafter(p.x() + r, inf),
                        std::nextafter(p.y() + r, inf), std::nextafter(p.z() + r, inf));
  }

  GougeQueryResult query(const Vec3& pv, double r, bool want_clearance) const {
    const Point p = point(pv);
    const SquaredRadius q(r);
    GougeQueryResult res;
    const CGAL::Bbox_3 b = box(p, r);
    if (!segments.empty()) {
      ExactNear<SegTree> t(p, q);
      seg_tree.traversal(b, t);
      res.closer = t.found;
      res.candidates += t.candidates;
    }
    if (!triangles.empty() && !res.closer) {
      ExactNear<TriTree> t(p, q);
      tri_tree.traversal(b, t);
      res.closer = t.found;
      res.candidates += t.candidates;
    }
    res.clearance = std::numeric_limits<double>::quiet_NaN();
    if (want_clearance) {
      double d2 = std::numeric_limits<double>::infinity();
      if (!segments.empty()) d2 = std::min(d2, CGAL::to_double(seg_tree.squared_distance(p)));
      if (!triangles.empty()) d2 = std::min(d2, CGAL::to_double(tri_tree.squared_distance(p)));
      res.clearance = std::sqrt(d2);
    }
    return res;
  }
};

GougeClassifier::GougeClassifier(std::vector<std::array<Vec3, 2>> segments,
                                 std::vector<std::array<Vec3, 3>> triangles)
    : impl_(std::make_unique<Impl>()) {
  impl_->segments.reserve(segments.size());
  for (const auto& s : segments) impl_->segments.emplace_back(point(s[0]), point(s[1]));
  impl_->triangles.reserve(triangles.size());
  for (const auto& t : triangles)
    impl_->triangles.emplace_back(point(t[0]), point(t[1]), point(t[2]));
  if (!impl_->segments.empty()) {
    impl_->seg_tree.insert(impl_->segments.cbegin(), impl_->segments.cend());
    impl_->seg_tree.build();
    impl_->seg_tree.accelerate_distance_queries();
  }
  if (!impl_->triangles.empty()) {
    impl_->tri_tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
    impl_->tri_tree.build();
    // No Kd-tree of reference points for distance hints: it recurses without end where
    // thousands of triangles share their first vertex (a pole or apex welded to one
    // point). Only the clearance of reports asks triangles for distances.
    impl_->tri_tree.do_not_accelerate_distance_queries();
  }
}

GougeClassifier::~GougeClassifier() = default;
GougeClassifier::GougeClassifier(GougeClassifier&&) noexcept = default;
GougeClassifier& GougeClassifier::operator=(GougeClassifier&&) noexcept = default;

bool GougeClassifier::closer_than(const Vec3& p, double r) const {
  return impl_->query(p, r, false).closer;
}

GougeQueryResult GougeClassifier::query(const Vec3& p, double r, bool clearance) const {
  return impl_->query(p, r, clearance);
}

std::vector<GougeQueryResult> GougeClassifier::query_batch(const std::vector<Vec3>& points,
                                                           double r,
                                                           const GougeClassifierOptions& o) const {
  (void)SquaredRadius(r);  // validate before starting threads
  std::vector<GougeQueryResult> out(points.size());
  unsigned threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  if (points.size() < 4096) threads = 1;
  auto run = [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) out[i] = impl_->query(points[i], r, o.clearance);
  };
  if (threads == 1) {
    run(0, points.size());
    return out;
  }
  // Exceptions (non-finite points) are carried back to the caller.
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(threads);
  const std::size_t chunk = (points.size() + threads - 1) / threads;
  for (unsigned t = 0; t < threads; ++t) {
    const std::size_t b = std::min(points.size(), t * chunk),
                      e = std::min(points.size(), b + chunk);
    pool.emplace_back([&, t, b, e] {
      try {
        run(b, e);
      } catch (...) {
        errors[t] = std::current_exception();
      }
    });
  }
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return out;
}

bool GougeClassifier::brute_force_closer_than(const Vec3& pv, double r) const {
  const Point p = point(pv);
  const SquaredRadius q(r);
  for (const Segment& s : impl_->segments) {
    if (closer(p, s, q)) return true;
  }
  for (const Triangle& t : impl_->triangles) {
    if (closer(p, t, q)) return true;
  }
  return false;
}

namespace {
K::Ray_3 ray(const Vec3& origin, const Vec3& dir) {
  if (!(dir.squaredNorm() > 0)) throw ArgumentError("GougeClassifier: the ray has no direction");
  const Point o = point(origin);
  return K::Ray_3(o, K::Vector_3(dir.x(), dir.y(), dir.z()));
}
}  // namespace

std::size_t GougeClassifier::ray_triangle_hits(const Vec3& origin, const Vec3& dir) const {
  const K::Ray_3 r = ray(origin, dir);
  if (impl_->triangles.empty()) return 0;
  return impl_->tri_tree.number_of_intersected_primitives(r);
}

bool GougeClassifier::ray_meets_triangle(const Vec3& origin, const Vec3& dir) const {
  const K::Ray_3 r = ray(origin, dir);
  return !impl_->triangles.empty() && impl_->tri_tree.do_intersect(r);
}

std::size_t GougeClassifier::segment_count() const {
  return impl_->segments.size();
}
std::size_t GougeClassifier::triangle_count() const {
  return impl_->triangles.size();
}

}  // namespace regionmill
