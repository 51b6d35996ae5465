// The independent toolpath check (toolpath_check.h). It repeats on purpose what the
// planner's stages also do (a mesh of the surfaces with its own chord sizing, a tree over
// it, point-segment distances, winding numbers, a thread pool): sharing them would let
// one mistake pass both. Only the kernel's surface evaluation and trim clipping are shared.
#include <regionmill/verify/toolpath_check.h>

#include <regionmill/verify/detail/toolpath_check.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/trim_clip.h>

namespace regionmill {

using detail::ToolPosition;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = K::Point_3;
using Segment3 = K::Segment_3;
using Triangle3 = K::Triangle_3;
using TriangleIterator = std::vector<Triangle3>::const_iterator;
using TrianglePrimitive = CGAL::AABB_triangle_primitive<K, TriangleIterator>;
using TriangleTree = CGAL::AABB_tree<CGAL::AABB_traits<K, TrianglePrimitive>>;

Point3 cgal(const Vec3& p) {
  return Point3(p.x(), p.y(), p.z());
}

/// Runs fn(thread, index) for index in [0, count) on `threads` workers.
template <class Fn>
void parallel_for(std::size_t count, unsigned threads, Fn fn) {
  threads = std::max(
      1u, std::min<unsigned>(threads, static_cast<unsigned>(std::max<std::size_t>(count, 1))));
  std::atomic<std::size_t> next{0};
  auto work = [&](unsigned t) {
    for (std::size_t i = next++; i < count; i = next++) fn(t, i);
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& th : pool) th.join();
}

// ---- trims: a small winding number of our own (the check shares no code it need not) ----

bool inside_loops(const std::vector<TrimLoop>& loops, const Vec2& p) {
  int w = 0;
  for (const TrimLoop& loop : loops) {
    const std::size_t n = loop.uv.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2& a = loop.uv[k];
      const Vec2& b = loop.uv[(k + 1) % n];
      const double side = (b.x() - a.x()) * (p.y() - a.y()) - (p.x() - a.x()) * (b.y() - a.y());
      if (a.y() <= p.y()) {
        if (b.y() > p.y() && side > 0) ++w;
      } else if (b.y() <= p.y() && side < 0) {
        --w;
      }
    }
  }
  return w > 0;
}

// ---- ray entries: smallest t in [0, tmax] with x + t d inside a solid, or kInf ----

/// Ball of squared radius r2 around c; d is a unit vector.
double sphere_entry(const Vec3& x, const Vec3& d, const Vec3& c, double r2, double tmax) {
  const Vec3 w = x - c;
  const double b = w.dot(d), cc = w.squaredNorm() - r2;
  if (cc <= 0) return 0;
  if (b >= 0) return kInf;
  const double disc = b * b - cc;
  if (disc < 0) return kInf;
  // c > 0 and b < 0: the nearer root without cancellation.
  const double t = cc / (-b + std::sqrt(disc));
  return t <= tmax ? t : kInf;
}

/// Solid cylinder { p0 + s a + q : 0 <= s <= len, q . a = 0, |q| <= r }, a unit.
double cylinder_entry(const Vec3& x, const Vec3& d, const Vec3& p0, const Vec3& a, double r,
                      double len, double tmax) {
  const Vec3 w = x - p0;
  const double wa = w.dot(a), da = d.dot(a);
  double lo = 0, hi = tmax;
  if (std::fabs(da) < 1e-15) {
    if (wa < 0 || wa > len) return kInf;
  } else {
    double t1 = -wa / da, t2 = (len - wa) / da;
    if (t1 > t2) std::swap(t1, t2);
    lo = std::max(lo, t1);
    hi = std::min(hi, t2);
    if (lo > hi) return kInf;
  }
  const Vec3 wp = w - wa * a, dp = d - da * a;
  const double A = dp.squaredNorm(), B = wp.dot(dp), C = wp.squaredNorm() - r * r;
  if (A < 1e-30) return C <= 0 ? lo : kInf;
  const double disc = B * B - A * C;
  if (disc < 0) return kInf;
  // Roots of A t^2 + 2 B t + C = 0 without cancellation: q / A and C / q.
  const double sq = std::sqrt(disc);
  const double q = B > 0 ? -B - sq : -B + sq;
  const double r1 = q / A, r2 = q != 0 ? C / q : 0.0;
  lo = std::max(lo, std::min(r1, r2));
  hi = std::min(hi, std::max(r1, r2));
  return lo <= hi ? lo : kInf;
}

/// A piece of a swept tool solid, for the scallop rays.
struct Piece {
  bool capsule = true;  ///< capsule: p0, p1 centres; else cylinder: p0 base, axis, length
  Vec3 p0, p1, axis;
  double radius = 0, length = 0;
  Vec3 lo, hi;  ///< box
  int pass = -1, point = -1;
};

double piece_entry(const Piece& p, const Vec3& x, const Vec3& d, double tmax) {
  if (!p.capsule) return cylinder_entry(x, d, p.p0, p.axis, p.radius, p.length, tmax);
  const double r2 = p.radius * p.radius;
  double t = std::min(sphere_entry(x, d, p.p0, r2, tmax), sphere_entry(x, d, p.p1, r2, tmax));
  if (t == 0) return 0;
  const Vec3 e = p.p1 - p.p0;
  const double l = e.norm();
  if (l > 1e-15 * p.radius)  // relative: a part 1e-14 across has capsules that short
    t = std::min(t, cylinder_entry(x, d, p.p0, e / l, p.radius, l, tmax));
  return t;
}

Piece capsule_piece(const Vec3& c0, const Vec3& c1, double r, int pass, int point) {
  Piece p;
  p.capsule = true;
  p.p0 = c0;
  p.p1 = c1;
  p.radius = r;
  p.lo = c0.cwiseMin(c1).array() - r;
  p.hi = c0.cwiseMax(c1).array() + r;
  p.pass = pass;
  p.point = point;
  return p;
}

Piece cylinder_piece(const Vec3& base, const Vec3& a, double r, double len, int pass, int point) {
  Piece p;
  p.capsule = false;
  p.p0 = base;
  p.axis = a;
  p.radius = r;
  p.length = len;
  // A disk of radius r normal to a spans r sqrt(1 - a_i^2) along axis i.
  const Vec3 ext = r * (Vec3::Ones() - a.cwiseProduct(a)).cwiseMax(0.0).cwiseSqrt();
  const Vec3 top = base + len * a;
  p.lo = base.cwiseMin(top) - ext;
  p.hi = base.cwiseMax(top) + ext;
  p.pass = pass;
  p.point = point;
  return p;
}

double squared_distance_point_box(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).squaredNorm();
}

double squared_distance_point_segment(const Vec3& x, const Vec3& p, const Vec3& q) {
  const Vec3 d = q - p;
  const double l2 = d.squaredNorm();
  const double f = l2 > 0 ? std::clamp((x - p).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (x - (p + f * d)).squaredNorm();
}

/// Bounding-volume hierarchy over the pieces, each bounded by the capsule of radius
/// `radius` around its axis segment (a cylinder lies inside the capsule around its axis).
/// A ray x + t n with t <= best can only enter a piece whose axis segment is within
/// radius + best of x, so once a near piece has been found (the nearer child is visited
/// first) the search shrinks to the few pieces that touch x: the boxes of whole solids
/// would keep every tool position within a radius of x.
class PieceTree {
 public:
  explicit PieceTree(const std::vector<Piece>& pieces) : pieces_(pieces) {
    if (pieces.empty()) return;
    order_.resize(pieces.size());
    for (std::size_t k = 0; k < pieces.size(); ++k) order_[k] = static_cast<int>(k);
    nodes_.reserve(4 * pieces.size() / kLeaf + 2);
    nodes_.emplace_back();
    build(0, 0, static_cast<int>(pieces.size()));
  }

  /// Smallest entry of the ray x + t d, 0 <= t <= tmax, over the pieces, or kInf;
  /// `entered` (when given) gets the index of a piece entered there (-1: none).
  double entry(const Vec3& x, const Vec3& d, double tmax, int* entered = nullptr) const {
    if (entered) *entered = -1;
    if (nodes_.empty()) return kInf;
    double best = tmax;
    bool found = false;
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[static_cast<std::size_t>(stack[--top])];
      const double reach = n.radius + best;
      if (squared_distance_point_box(x, n.lo, n.hi) > reach * reach) continue;
      if (n.count > 0) {
        for (int k = n.first; k < n.first + n.count; ++k) {
          const Piece& p = pieces_[static_cast<std::size_t>(order_[static_cast<std::size_t>(k)])];
          const Vec3 q = p.capsule ? p.p1 : Vec3(p.p0 + p.length * p.axis);
          const double r = p.radius + best;
          if (squared_distance_point_segment(x, p.p0, q) > r * r) continue;
          const double t = piece_entry(p, x, d, best);
          if (t <= best) {
            best = t;
            found = true;
            if (entered) *entered = order_[static_cast<std::size_t>(k)];
            if (best == 0) return 0;
          }
        }
        continue;
      }
      // Nearer child last on the stack: visited first.
      const Node &a = nodes_[static_cast<std::size_t>(n.left)],
                 &b = nodes_[static_cast<std::size_t>(n.left + 1)];
      const double da = squared_distance_point_box(x, a.lo, a.hi),
                   db = squared_distance_point_box(x, b.lo, b.hi);
      if (top + 2 > 128) continue;  // depth is ~log2(n / kLeaf); never reached
      if (da < db) {
        stack[top++] = n.left + 1;
        stack[top++] = n.left;
      } else {
        stack[top++] = n.left;
        stack[top++] = n.left + 1;
      }
    }
    return found ? best : kInf;
  }

 private:
  static constexpr int kLeaf = 4;
  struct Node {
    Vec3 lo, hi;               ///< box of the axis segments
    double radius = 0;         ///< largest piece radius below
    int left = -1;             ///< children left, left + 1 (inner nodes)
    int first = 0, count = 0;  ///< range of order_ (leaves)
  };

  Vec3 end_of(const Piece& p) const { return p.capsule ? p.p1 : Vec3(p.p0 + p.length * p.axis); }

  /// Fills nodes_[slot] with the subtree of order_[first, last).
  void build(int slot, int first, int last) {
    Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf), clo = lo, chi = hi;
    double radius = 0;
    for (int k = first; k < last; ++k) {
      const Piece& p = pieces_[static_cast<std::size_t>(order_[static_cast<std::size_t>(k)])];
      const Vec3 q = end_of(p);
      lo = lo.cwiseMin(p.p0.cwiseMin(q));
      hi = hi.cwiseMax(p.p0.cwiseMax(q));
      const Vec3 c = 0.5 * (p.p0 + q);
      clo = clo.cwiseMin(c);
      chi = chi.cwiseMax(c);
      radius = std::max(radius, p.radius);
    }
    Node& n = nodes_[static_cast<std::size_t>(slot)];
    n.lo = lo;
    n.hi = hi;
    n.radius = radius;
    if (last - first <= kLeaf) {
      n.first = first;
      n.count = last - first;
      return;
    }
    int axis = 0;
    const Vec3 ext = chi - clo;
    if (ext[1] > ext[axis]) axis = 1;
    if (ext[2] > ext[axis]) axis = 2;
    const int mid = first + (last - first) / 2;
    std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + last,
                     [&](int a, int b) {
                       const Piece &pa = pieces_[static_cast<std::size_t>(a)],
                                   &pb = pieces_[static_cast<std::size_t>(b)];
                       return (pa.p0 + end_of(pa))[axis] < (pb.p0 + end_of(pb))[axis];
                     });
    // Children side by side: left, left + 1 (n is not used after the vector grows).
    const int left = static_cast<int>(nodes_.size());
    nodes_[static_cast<std::size_t>(slot)].left = left;
    nodes_.emplace_back();
    nodes_.emplace_back();
    build(left, first, mid);
    build(left + 1, mid, last);
  }

  const std::vector<Piece>& pieces_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

// ---- tool positions along the moves ----

Vec3 lerp_axis(const ClPoint& a, const ClPoint& b, double f) {
  const Vec3 x = (1 - f) * a.axis + f * b.axis;
  const double n = x.norm();
  return n > 1e-12 ? Vec3(x / n) : a.axis;
}

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// How a move A -> B is split (see the header for the spacing): m sub-positions (flat:
/// tool positions and cylinders; ball: holder cylinders) and, for the ball, mc capsules
/// (each a tool position). Doubles: for a tiny h or radius they exceed any integer type,
/// and estimate_check_work() must see that before anything is allocated.
struct MoveSplit {
  double m = 1, mc = 0;
};

/// The chord of a circle of radius rho whose sagitta is e: 2 sqrt(e (2 rho - e)), a
/// little under the small-angle sqrt(8 rho e), whose sagitta is e (1 + e / (2 rho)).
double chord_for_sagitta(double rho, double e) {
  return e < rho ? 2 * std::sqrt(e * (2 * rho - e)) : 2 * rho;
}

MoveSplit split_move(const ClPoint& A, const ClPoint& B, bool flat, double r, double e) {
  const double len = (B.tip - A.tip).norm(), theta = angle_between(A.axis, B.axis);
  MoveSplit s;
  if (flat) {
    const double kappa = len > 0 ? theta / len : 0.0;
    const double delta = chord_for_sagitta(1 / std::max(1 / r, kappa), e);
    s.m = std::ceil(std::max({1.0, len / delta, r * theta / chord_for_sagitta(r, e)}));
  } else {
    const double delta = chord_for_sagitta(r, e);
    s.m = std::ceil(std::max({1.0, len / delta, r * theta / delta}));
    // Over a capsule of angle t = theta / mc the centre path leaves the chord of its ends
    // by the arc's sagitta, r t^2 / 8, plus what the interpolated axis (normalised linear
    // interpolation: uneven in angle) moves along the arc: to first order in t, at most
    // r t tan^2(theta / 2) / (2 mc). Both within e:
    // mc^2 >= r (theta^2 / 8 + theta tan^2(theta / 2) / 2) / e.
    const double tn = std::tan(0.5 * std::min(theta, 3.1));
    s.mc = std::ceil(std::max(1.0, std::sqrt(r * (theta * theta / 8 + theta * tn * tn / 2) / e)));
    s.mc = std::min(s.mc, 100000.0);
  }
  s.m = std::min(s.m, 100000.0);  // a pathological move must not exhaust memory
  return s;
}

/// Sub-positions of every move and the swept pieces; see the header for the spacing.
void build_moves(const ToolpathDescription& tp, double e, std::vector<ToolPosition>& positions,
                 std::vector<Piece>& pieces) {
  for (std::size_t pi = 0; pi < tp.passes.size(); ++pi) {
    const CheckPass& pass = tp.passes[pi];
    const bool flat = pass.tool == ToolKind::Flat;
    const double r = flat ? tp.flat.radius : tp.ball.radius;
    const int pid = static_cast<int>(pi);
    auto position = [&](const Vec3& tip, const Vec3& axis, int point, double f) {
      // Ball positions for the gouge are the capsules (exact sphere sweep), below.
      if (flat) positions.push_back({tip, axis, flat, r, pid, point, f, tip});
      // The holder is clipped at one radius above the centre (flat: above the tip).
      const Vec3 base = flat ? tip : Vec3(tip + r * axis);
      pieces.push_back(cylinder_piece(base, axis, r, r, pid, point));
    };
    const std::vector<ClPoint>& cl = pass.cl;
    if (cl.empty()) continue;
    for (std::size_t k = 0; k + 1 < cl.size(); ++k) {
      const ClPoint &A = cl[k], &B = cl[k + 1];
      const int point = static_cast<int>(k);
      const MoveSplit split = split_move(A, B, flat, r, e);
      const long m = static_cast<long>(split.m);
      if (!flat) {
        const long mc = static_cast<long>(split.mc);
        Vec3 c0 = A.tip + r * A.axis, a0 = A.axis;
        for (long j = 1; j <= mc; ++j) {
          const double f = static_cast<double>(j) / static_cast<double>(mc);
          const Vec3 a1 = lerp_axis(A, B, f);
          const Vec3 c1 = (1 - f) * A.tip + f * B.tip + r * a1;
          pieces.push_back(capsule_piece(c0, c1, r, pid, point));
          const double f0 = static_cast<double>(j - 1) / static_cast<double>(mc);
          positions.push_back({c0 - r * a0, a0, false, r, pid, point, f0, c1});
          c0 = c1;
          a0 = a1;
        }
      }
      for (long j = 0; j < m; ++j) {
        const double f = static_cast<double>(j) / static_cast<double>(m);
        position((1 - f) * A.tip + f * B.tip, lerp_axis(A, B, f), point, f);
      }
    }
    const ClPoint& last = cl.back();
    position(last.tip, last.axis, static_cast<int>(cl.size() - 1), 0);
    if (!flat) {
      const Vec3 c = last.tip + r * last.axis;
      if (cl.size() == 1) pieces.push_back(capsule_piece(c, c, r, pid, 0));
      positions.push_back(
          {last.tip, last.axis, false, r, pid, static_cast<int>(cl.size() - 1), 0, c});
    }
  }
}

/// The tool positions and swept pieces build_moves() makes, counted without making them.
ToolpathCheckWork count_moves(const ToolpathDescription& tp, double e) {
  ToolpathCheckWork w;
  for (const CheckPass& pass : tp.passes) {
    if (pass.cl.empty()) continue;
    const bool flat = pass.tool == ToolKind::Flat;
    const double r = flat ? tp.flat.radius : tp.ball.radius;
    for (std::size_t k = 0; k + 1 < pass.cl.size(); ++k) {
      const MoveSplit s = split_move(pass.cl[k], pass.cl[k + 1], flat, r, e);
      w.swept_pieces += s.m + s.mc;
      w.tool_positions += flat ? s.m : s.mc;
    }
    // The last CL point: a cylinder and a position (ball: a capsule too when alone).
    w.swept_pieces += !flat && pass.cl.size() == 1 ? 2 : 1;
    w.tool_positions += 1;
  }
  return w;
}

// ---- gouge depth of a triangle ----

bool segment_meets_box(const Vec3& p, const Vec3& q, const Vec3& lo, const Vec3& hi) {
  double t0 = 0, t1 = 1;
  const Vec3 d = q - p;
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(d[i]) < 1e-300) {
      if (p[i] < lo[i] || p[i] > hi[i]) return false;
      continue;
    }
    double a = (lo[i] - p[i]) / d[i], b = (hi[i] - p[i]) / d[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

/// Largest of (corner - o) . a over the box corners.
double max_height(const Vec3& lo, const Vec3& hi, const Vec3& o, const Vec3& a) {
  const Vec3 mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  return (mid - o).dot(a) + half.dot(a.cwiseAbs());
}

double segment_triangle_squared_distance(const Vec3& p, const Vec3& q, const Triangle3& t) {
  const Point3 a = cgal(p), b = cgal(q);
  if ((q - p).squaredNorm() == 0) return CGAL::squared_distance(a, t);
  const Segment3 s(a, b);
  if (CGAL::do_intersect(s, t)) return 0;
  double d = std::min(CGAL::squared_distance(a, t), CGAL::squared_distance(b, t));
  for (int i = 0; i < 3; ++i)
    d = std::min(d, CGAL::squared_distance(s, Segment3(t.vertex(i), t.vertex((i + 1) % 3))));
  return d;
}

/// The flat end's depth function min(s, r - |q|) on a triangle: feasibility of level t
/// is "the triangle clipped to s >= t comes within r - t of the axis" (2-D distance from
/// the axis to the clipped triangle projected along it), monotone in t: bisection.
class FlatDepth {
 public:
  /// @param top the tool's length above the tip, 0 for unbounded
  FlatDepth(const Vec3& tip, const Vec3& axis, double r, double top)
      : tip_(tip), a_(axis), r_(r), top_(top) {
    e1_ = a_.unitOrthogonal();
    e2_ = a_.cross(e1_);
  }

  /// Largest depth > thr on the triangle, or -1 when the depth is <= thr everywhere.
  double depth(const Triangle3& t, double thr, double resolution) const {
    double s[3];
    Vec2 q[3];
    double smax = -kInf;
    for (int i = 0; i < 3; ++i) {
      const Vec3 w = Vec3(t.vertex(i).x(), t.vertex(i).y(), t.vertex(i).z()) - tip_;
      s[i] = w.dot(a_);
      q[i] = Vec2(w.dot(e1_), w.dot(e2_));
      smax = std::max(smax, s[i]);
    }
    if (smax <= thr || !feasible(s, q, thr)) return -1;
    double lo = thr, hi = std::min(r_, smax);
    if (feasible(s, q, hi)) return hi;
    while (hi - lo > resolution) {
      const double mid = 0.5 * (lo + hi);
      (feasible(s, q, mid) ? lo : hi) = mid;
    }
    return lo;
  }

 private:
  /// Clips the polygon (s, q) to s >= level (sign +1) or s <= level (sign -1).
  static int clip(const double* s, const Vec2* q, int n, double level, double sign, double* so,
                  Vec2* qo) {
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      const bool in_i = sign * (s[i] - level) >= 0, in_j = sign * (s[j] - level) >= 0;
      if (in_i) {
        so[m] = s[i];
        qo[m++] = q[i];
      }
      if (in_i != in_j) {
        const double f = (level - s[i]) / (s[j] - s[i]);
        so[m] = level;
        qo[m++] = q[i] + f * (q[j] - q[i]);
      }
    }
    return m;
  }

  bool feasible(const double* s, const Vec2* q, double level) const {
    double s1[4], s2[5];
    Vec2 q1[4], q2[5];
    int n = clip(s, q, 3, level, 1, s1, q1);
    const Vec2* poly = q1;
    if (top_ > 0 && n > 0) {  // a tool of finite length: its top face too
      n = clip(s1, q1, n, top_ - level, -1, s2, q2);
      poly = q2;
    }
    if (n == 0) return false;
    const double reach = r_ - level;
    if (reach < 0) return false;
    return distance_to_polygon(poly, n) <= reach;
  }

  static double distance_to_polygon(const Vec2* p, int n) {
    double area = 0;
    for (int i = 0; i < n; ++i) {
      const Vec2 &a = p[i], &b = p[(i + 1) % n];
      area += a.x() * b.y() - a.y() * b.x();
    }
    bool inside = n >= 3 && area != 0;
    double best = kInf;
    for (int i = 0; i < n; ++i) {
      const Vec2 &a = p[i], &b = p[(i + 1) % n];
      const Vec2 e = b - a;
      // The origin is inside a convex polygon when it is on the inner side of every edge.
      if ((e.x() * (-a.y()) - e.y() * (-a.x())) * area < 0) inside = false;
      const double l2 = e.squaredNorm();
      const double f = l2 > 0 ? std::clamp(-a.dot(e) / l2, 0.0, 1.0) : 0.0;
      best = std::min(best, (a + f * e).norm());
    }
    return inside ? 0.0 : best;
  }

  Vec3 tip_, a_, e1_, e2_;
  double r_, top_;
};

/// Distance along the ray o + s a (s >= 0) to the exit of the box, 0 when it misses.
double exit_distance(const Vec3& o, const Vec3& a, const Vec3& lo, const Vec3& hi) {
  double t0 = 0, t1 = kInf;
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(a[i]) < 1e-300) {
      if (o[i] < lo[i] || o[i] > hi[i]) return 0;
      continue;
    }
    double x = (lo[i] - o[i]) / a[i], y = (hi[i] - o[i]) / a[i];
    if (x > y) std::swap(x, y);
    t0 = std::max(t0, x);
    t1 = std::min(t1, y);
  }
  return t1 >= t0 ? t1 : 0;
}

/// AABB traversal with a tool solid: visits the nodes and triangles that may hold a
/// point deeper than `thr`, and keeps the deepest.
struct GougeTraversal {
  const std::vector<Triangle3>* triangles;
  const ToolPosition* tool;
  Vec3 start, end;  ///< the axis piece: ball centre (flat: tip) to the box exit
  double thr = 0, resolution = 0;
  const FlatDepth* flat = nullptr;
  double best = -1;
  std::size_t best_triangle = 0;
  /// Only whether some point is deeper than thr is asked: the first one found answers.
  bool first_above_thr = false;

  /// A depth of a whole radius cannot grow: the surface crosses the axis.
  bool go_further() const { return best < tool->radius && !(first_above_thr && best > thr); }

  template <class Query, class Primitive>
  void intersection(const Query&, const Primitive& primitive) {
    test(*primitive.id(), static_cast<std::size_t>(primitive.id() - triangles->begin()));
  }

  /// The tool's penetration by triangle t (index `index`), kept if the deepest yet.
  void test(const Triangle3& t, std::size_t index) {
    const double level = std::max(thr, best);
    double d;
    if (flat) {
      d = flat->depth(t, level, resolution);
    } else {
      // The same ball test on the triangle's box first (most candidates end here).
      const Vec3 mid = 0.5 * (start + tool->c1);
      const double half = 0.5 * (tool->c1 - start).norm(), reach = tool->radius - level + half;
      const CGAL::Bbox_3 b = t.bbox();
      const Vec3 lo(b.xmin(), b.ymin(), b.zmin()), hi(b.xmax(), b.ymax(), b.zmax());
      const bool near = squared_distance_point_box(mid, lo, hi) < reach * reach;
      const bool high = max_height(lo, hi, start, tool->axis) > 0;
      if (!near && !high) return;
      // A triangle wholly below the plane through start normal to the axis is nearer to
      // start than to any other point of the holder, so the holder need not be measured.
      Vec3 v[3];
      bool above = false;
      for (int i = 0; i < 3; ++i) {
        v[i] = Vec3(t.vertex(i).x(), t.vertex(i).y(), t.vertex(i).z());
        above |= (v[i] - start).dot(tool->axis) > 0;
      }
      // The squared distance g(x) from the sphere's path [start, c1] (and from the
      // holder's axis [start, end]) over the triangle: at x = sum l_i v_i it is at least
      // sum l_i g(v_i) - sum l_i |v_i - x|^2 (g's gradient is 2-Lipschitz), hence at
      // least its least vertex value less R^2, R <= diameter / sqrt(3) the radius of the
      // vertices' smallest enclosing circle. Small triangles, beside the tool or well
      // inside it, are settled by the vertices.
      double vertex2 = kInf, diam2 = 0;
      for (int i = 0; i < 3; ++i) {
        vertex2 = std::min(vertex2, squared_distance_point_segment(v[i], start, tool->c1));
        if (above) vertex2 = std::min(vertex2, squared_distance_point_segment(v[i], start, end));
        diam2 = std::max(diam2, (v[(i + 1) % 3] - v[i]).squaredNorm());
      }
      const double in = tool->radius - level;
      if (in > 0 && first_above_thr && vertex2 < in * in * (1 - 1e-9)) {
        // Only "deeper than thr?" is asked: a vertex well inside answers (its depth a
        // lower bound of the triangle's; the margin keeps the distance's answer).
        best = tool->radius - std::sqrt(vertex2);
        best_triangle = index;
        return;
      }
      if (in > 0 && vertex2 - diam2 / 3 >= in * in * (1 + 1e-12)) return;
      // dist(segment, triangle) >= dist(midpoint, triangle) - half length: one point
      // distance settles most of the rest.
      if (!high) {
        const double dm = std::sqrt(CGAL::squared_distance(cgal(mid), t));
        if (dm - half >= tool->radius - level) return;
      }
      double d2 = segment_triangle_squared_distance(start, tool->c1, t);
      if (above && d2 > 0) d2 = std::min(d2, segment_triangle_squared_distance(start, end, t));
      d = tool->radius - std::sqrt(d2);
    }
    if (d > level) {
      best = d;
      best_triangle = index;
    }
  }

  template <class Query, class Node>
  bool do_intersect(const Query&, const Node& node) const {
    const CGAL::Bbox_3& b = node.bbox();
    const Vec3 lo(b.xmin(), b.ymin(), b.zmin()), hi(b.xmax(), b.ymax(), b.zmax());
    const double level = std::max(thr, best);
    const double reach = tool->radius - level;
    if (reach <= 0) return false;
    if (flat) {
      if (max_height(lo, hi, tool->tip, tool->axis) <= level) return false;
      return segment_meets_box(start + level * tool->axis, end, lo.array() - reach,
                               hi.array() + reach);
    }
    if (squared_distance_point_box(start, lo, hi) < reach * reach) return true;
    // dist(segment, box) >= dist(midpoint, box) - half length: a ball test, much
    // tighter than the segment against the box grown into a cube.
    const Vec3 mid = 0.5 * (start + tool->c1);
    const double half = 0.5 * (tool->c1 - start).norm();
    if (squared_distance_point_box(mid, lo, hi) < (reach + half) * (reach + half)) return true;
    return max_height(lo, hi, start, tool->axis) > 0 &&
           segment_meets_box(start, end, lo.array() - reach, hi.array() + reach);
  }
};

// ---- per-surface planning of the sample and mesh grids ----

struct SurfaceStats {
  double lu = 0, lv = 0;             ///< largest 3-D length of u / v iso lines
  double muu = 0, muv = 0, mvv = 0;  ///< largest |S_uu|, |S_uv|, |S_vv|
  double u0 = 0, u1 = 1, v0 = 0, v1 = 1;
  int spans_u = 1, spans_v = 1;
};

/// The unit normal S_u x S_v / |S_u x S_v| at a sample, or nothing where it is not
/// defined. On a collapsed domain edge (a pole: S_u or S_v is zero up to rounding, and
/// S_u x S_v is rounding noise pointing anywhere) it is the limit from inside the face:
/// near an edge v = v0 where S_u vanishes, S_u ~ (v - v0) S_uv.
std::optional<Vec3> sample_normal(const SurfaceDerivatives& der, const SurfaceStats& st, double u,
                                  double v) {
  // A partial below 1e-10 of the face's mean speed in that direction is rounding noise.
  const bool no_u = !(der.su.norm() > 1e-10 * st.lu / (st.u1 - st.u0));
  const bool no_v = !(der.sv.norm() > 1e-10 * st.lv / (st.v1 - st.v0));
  Vec3 n, a, b;
  if (!no_u && !no_v) {
    a = der.su, b = der.sv;
    n = a.cross(b);
  } else if (no_u && !no_v && (v == st.v0 || v == st.v1)) {
    a = der.suv, b = der.sv;
    n = (v == st.v0 ? 1.0 : -1.0) * a.cross(b);
  } else if (no_v && !no_u && (u == st.u0 || u == st.u1)) {
    a = der.su, b = der.suv;
    n = (u == st.u0 ? 1.0 : -1.0) * a.cross(b);
  } else {
    return std::nullopt;
  }
  const double nn = n.norm();
  if (!(nn > 1e-14 * a.norm() * b.norm()) || !std::isfinite(nn)) return std::nullopt;
  return Vec3(n / nn);
}

SurfaceStats surface_stats(const NurbsSurface& s) {
  SurfaceStats st;
  st.u0 = s.knots_u().front();
  st.u1 = s.knots_u().back();
  st.v0 = s.knots_v().front();
  st.v1 = s.knots_v().back();
  st.spans_u = s.knots_u().span_count();
  st.spans_v = s.knots_v().span_count();
  const int gu = std::max(17, 4 * st.spans_u + 1), gv = std::max(17, 4 * st.spans_v + 1);
  std::vector<SurfaceDerivatives> d(static_cast<std::size_t>(gu * gv));
  for (int i = 0; i < gu; ++i)
    for (int j = 0; j < gv; ++j) {
      // Clamped: u0 + (u1 - u0) * 1 can round past u1 (a Ventilator face did).
      const double u = std::min(st.u1, st.u0 + (st.u1 - st.u0) * i / (gu - 1)),
                   v = std::min(st.v1, st.v0 + (st.v1 - st.v0) * j / (gv - 1));
      const SurfaceDerivatives& x = d[static_cast<std::size_t>(i * gv + j)] = s.derivatives(u, v);
      st.muu = std::max(st.muu, x.suu.norm());
      st.muv = std::max(st.muv, x.suv.norm());
      st.mvv = std::max(st.mvv, x.svv.norm());
    }
  for (int j = 0; j < gv; ++j) {
    double l = 0;
    for (int i = 0; i + 1 < gu; ++i)
      l += (d[static_cast<std::size_t>((i + 1) * gv + j)].s -
            d[static_cast<std::size_t>(i * gv + j)].s)
               .norm();
    st.lu = std::max(st.lu, l);
  }
  for (int i = 0; i < gu; ++i) {
    double l = 0;
    for (int j = 0; j + 1 < gv; ++j)
      l += (d[static_cast<std::size_t>(i * gv + j + 1)].s -
            d[static_cast<std::size_t>(i * gv + j)].s)
               .norm();
    st.lv = std::max(st.lv, l);
  }
  return st;
}

/// Grid intervals per direction so that the linear interpolation error, estimated as
/// (|S_uu| du^2 + 2 |S_uv| du dv + |S_vv| dv^2) / 8 <= (|S_uu| + |S_uv|) du^2 / 8 + (...) dv^2 / 8,
/// is within chordal / 2 (a factor 2 for the coarse estimate of the second derivatives).
std::pair<long, long> mesh_grid(const SurfaceStats& st, double chordal) {
  const double bu = (st.muu + st.muv) * (st.u1 - st.u0) * (st.u1 - st.u0);
  const double bv = (st.mvv + st.muv) * (st.v1 - st.v0) * (st.v1 - st.v0);
  const long mu =
      std::max<long>(2L * st.spans_u, static_cast<long>(std::ceil(std::sqrt(bu / (4 * chordal)))));
  const long mv =
      std::max<long>(2L * st.spans_v, static_cast<long>(std::ceil(std::sqrt(bv / (4 * chordal)))));
  return {std::min<long>(mu, 20000), std::min<long>(mv, 20000)};
}

struct ScallopAccumulator {
  long samples = 0, boundary = 0, trimmed = 0, degenerate = 0, uncovered = 0,
       uncovered_boundary = 0, over = 0;
  double max = -1;
  SurfaceSpot max_at, uncovered_at;
  std::vector<double> values;
  struct Failing {
    SurfaceSpot at;
    Vec3 n;
    double scallop;  ///< +inf when uncovered
    bool boundary;
    double area;  ///< the sample's share of the surface's area
  };
  std::vector<Failing> failing;
};

// One run of the check: its inputs, what each phase leaves for the next, the result.
}  // namespace

namespace detail {

struct ToolpathCheck {
  const Model& model;
  const ToolpathDescription& tp;
  const ToolpathCheckOptions& o;
  double h = 0;            ///< the scallop limit
  int nsurf = 0;           ///< surfaces in the model
  std::vector<int> faces;  ///< the faces checked for scallop
  unsigned threads = 1;
  ToolpathCheckResult res;
  // check_inputs, build_tool_moves
  std::vector<ToolPosition> positions;
  std::vector<Piece> pieces;
  double rmin = 0, rmax = 0;
  std::unique_ptr<PieceTree> grid;
  // choose_sample_spacing (surface statistics computed on first use)
  std::vector<SurfaceStats> stats;
  std::vector<bool> have;
  double d = 0;
  // sample_scallop: samples within the limit, and the failing ones (decided later)
  std::vector<double> values;
  std::vector<ScallopAccumulator::Failing> failing;
  double sum = 0, best = -1;
  // build_gouge_mesh, measure_gouge
  std::vector<Triangle3> triangles;
  std::vector<int> triangle_surface;
  Vec3 box_lo = Vec3::Constant(kInf), box_hi = Vec3::Constant(-kInf);
  std::unique_ptr<TriangleTree> tree;

  ToolpathCheck(const Model& m, const ToolpathDescription& t, const ToolpathCheckOptions& opt)
      : model(m), tp(t), o(opt), stats(m.surfaces.size()), have(m.surfaces.size(), false) {}

  ToolpathCheckResult run() {
    const auto started = std::chrono::steady_clock::now();
    check_inputs();
    start_result();
    check_work();
    build_tool_moves();
    choose_sample_spacing();
    sample_scallop();
    res.seconds_scallop =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    auto lap = [t0 = std::chrono::steady_clock::now()]() mutable {
      const auto t1 = std::chrono::steady_clock::now();
      const double dt = std::chrono::duration<double>(t1 - t0).count();
      t0 = t1;
      return dt;
    };
    build_gouge_mesh();
    res.seconds_mesh = lap();
    measure_gouge();
    res.seconds_gouge = lap();
    decide_failures();
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return std::move(res);
  }

  /// @throws ArgumentError for an empty model, options out of range, passes naming
  ///         surfaces or tools the model or toolpath lacks
  void check_inputs() {
    if (model.surfaces.empty()) throw ArgumentError("check_toolpath: the model has no surfaces");
    h = o.scallop > 0 ? o.scallop : tp.scallop;
    if (!(h > 0) || !std::isfinite(h))
      throw ArgumentError("check_toolpath: the scallop height must be > 0");
    if (!(o.samples_per_stepover > 0) || o.max_samples < 1 || o.target_samples < 0 ||
        !(o.subsample_error > 0) || !(o.gouge_relative > 0) || o.gouge_tolerance < 0 ||
        o.search_radius < 0 || o.tool_length < 0 || o.mesh_chordal < 0 ||
        o.max_mesh_triangles < 2 || o.max_uncovered_fraction < 0 || o.max_positions < 1)
      throw ArgumentError("check_toolpath: an option is out of range");
    nsurf = static_cast<int>(model.surfaces.size());
    if (tp.has_flat && !(tp.flat.radius > 0))
      throw ArgumentError("check_toolpath: flat radius must be > 0");
    if (tp.has_ball && !(tp.ball.radius > 0))
      throw ArgumentError("check_toolpath: ball radius must be > 0");
    for (std::size_t i = 0; i < tp.passes.size(); ++i) {
      const CheckPass& p = tp.passes[i];
      if (p.surface < 0 || p.surface >= nsurf)
        throw ArgumentError("check_toolpath: pass " + std::to_string(i) + " names surface " +
                            std::to_string(p.surface) + ", the model has " + std::to_string(nsurf));
      if ((p.tool == ToolKind::Flat && !tp.has_flat) || (p.tool == ToolKind::Ball && !tp.has_ball))
        throw ArgumentError("check_toolpath: pass " + std::to_string(i) +
                            " uses a tool the toolpath lacks");
      for (std::size_t k = 0; k < p.cl.size(); ++k)
        if (!p.cl[k].tip.allFinite() || !p.cl[k].axis.allFinite() ||
            !(std::abs(p.cl[k].axis.norm() - 1) <= 1e-9)) {
          std::ostringstream m;
          m.precision(17);
          m << "check_toolpath: pass " << i << ", CL point " << k
            << ": tip and axis must be finite and the axis a unit vector (its length is "
            << p.cl[k].axis.norm() << ")";
          throw ArgumentError(m.str());
        }
    }
    faces = tp.faces;
    if (faces.empty())
      for (int k = 0; k < nsurf; ++k) faces.push_back(k);
    for (int f : faces)
      if (f < 0 || f >= nsurf)
        throw ArgumentError("check_toolpath: face " + std::to_string(f) + " is not in the model");
    for (std::size_t k = 0; k < tp.flipped_surfaces.size(); ++k) {
      const int f = tp.flipped_surfaces[k];
      if (f < 0 || f >= nsurf || (k > 0 && !(tp.flipped_surfaces[k - 1] < f)))
        throw ArgumentError("check_toolpath: flipped surfaces must be model surfaces, ascending");
    }
  }

  void start_result() {
    res.scallop_limit = h;
    res.gouge_tolerance = o.gouge_tolerance > 0 ? o.gouge_tolerance : o.gouge_relative * h;
    res.search_radius = o.search_radius > 0 ? o.search_radius : 10 * h;
    res.move_error = o.subsample_error * h;
    res.allowed_uncovered = o.max_uncovered_fraction;
    threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  }

  /// @throws LimitError when the moves would make more than max_positions tool positions
  ///         and swept pieces (they grow like 1 / sqrt(h r) per unit of path length)
  void check_work() {
    const ToolpathCheckWork w = count_moves(tp, res.move_error);
    if (!(w.total() <= static_cast<double>(o.max_positions))) {
      char msg[300];
      std::snprintf(msg, sizeof msg,
                    "check_toolpath: the moves would make about %.3g tool positions and swept "
                    "pieces (limit %ld, ToolpathCheckOptions::max_positions): a larger scallop "
                    "height or tool radius makes fewer",
                    w.total(), o.max_positions);
      throw LimitError(msg);
    }
  }

  /// The swept pieces and tool positions of every move, and the tree over the pieces.
  void build_tool_moves() {
    // Swept pieces and tool positions.
    build_moves(tp, res.move_error, positions, pieces);
    res.tool_positions = static_cast<long>(positions.size());
    res.primitives = static_cast<long>(pieces.size());
    rmin = kInf, rmax = 0;
    if (tp.has_flat) rmin = std::min(rmin, tp.flat.radius), rmax = std::max(rmax, tp.flat.radius);
    if (tp.has_ball) rmin = std::min(rmin, tp.ball.radius), rmax = std::max(rmax, tp.ball.radius);
    if (!std::isfinite(rmin)) rmin = rmax = std::max(h, 1e-3 * model.control_box().diagonal());
    grid = std::make_unique<PieceTree>(pieces);
  }

  const SurfaceStats& stats_of(int k) {
    if (!have[static_cast<std::size_t>(k)]) {
      stats[static_cast<std::size_t>(k)] =
          surface_stats(model.surfaces[static_cast<std::size_t>(k)].surface);
      have[static_cast<std::size_t>(k)] = true;
    }
    return stats[static_cast<std::size_t>(k)];
  }

  /// Sample spacing from the step-over of a ball of the smallest radius on a plane,
  /// coarsened to the sample budget.
  void choose_sample_spacing() {
    const double stepover = 2 * std::sqrt(std::max(2 * rmin * h - h * h, h * h));
    d = stepover / o.samples_per_stepover;
    auto count_for = [&](double spacing) {
      double n = 0;
      for (int f : faces) {
        const SurfaceStats& st = stats_of(f);
        n += (std::ceil(st.lu / spacing) + 1) * (std::ceil(st.lv / spacing) + 1);
      }
      return n;
    };
    const double target = o.target_samples > 0 ? static_cast<double>(o.target_samples) : 0.0;
    if (target > 0 || count_for(d) > static_cast<double>(o.max_samples)) {
      const double want = target > 0 ? std::min(target, static_cast<double>(o.max_samples))
                                     : static_cast<double>(o.max_samples);
      // Counts scale like 1/d^2; a few corrections settle the +1 terms.
      for (int it = 0; it < 6; ++it) d *= std::sqrt(std::max(count_for(d), 1.0) / want);
      while (count_for(d) > static_cast<double>(o.max_samples)) d *= 1.05;
    }
    res.sample_spacing = d;
  }

  /// Scallop height at every sample of a (u, v) grid per face (a ray along the normal
  /// into the swept tool pieces); samples over the limit or uncovered are kept failing.
  void sample_scallop() {
    struct Row {
      int surface;
      long i, nu, nv;
    };
    std::vector<Row> rows;
    for (int f : faces) {
      const SurfaceStats& st = stats_of(f);
      const long nu = std::max(1L, static_cast<long>(std::ceil(st.lu / d)));
      const long nv = std::max(1L, static_cast<long>(std::ceil(st.lv / d)));
      for (long i = 0; i <= nu; ++i) rows.push_back({f, i, nu, nv});
    }
    std::vector<ScallopAccumulator> acc(threads);
    // Areas per row, added up in row order: the same sums whatever the threads did.
    // Per row: area, flat, ball, and the scallops' sum (added up in row order below).
    std::vector<std::array<double, 4>> row_area(rows.size(), {0, 0, 0, 0});
    const double tmax = res.search_radius;
    ProgressCounter done(o.progress, "scallop", static_cast<long>(rows.size()));
    parallel_for(rows.size(), threads, [&](unsigned t, std::size_t r) {
      const ProgressStep step(done);
      ScallopAccumulator& a = acc[t];
      double& area = row_area[r][0];
      double& area_flat = row_area[r][1];
      double& area_ball = row_area[r][2];
      double& row_sum = row_area[r][3];
      const Row& row = rows[r];
      const ModelSurface& ms = model.surfaces[static_cast<std::size_t>(row.surface)];
      const SurfaceStats& st = stats[static_cast<std::size_t>(row.surface)];
      const bool flip =
          ((ms.flip_normal != tp.flip_normals) != o.flip_normals) !=
          std::binary_search(tp.flipped_surfaces.begin(), tp.flipped_surfaces.end(), row.surface);
      const double u = row.i == row.nu ? st.u1
                                       : st.u0 + (st.u1 - st.u0) * static_cast<double>(row.i) /
                                                     static_cast<double>(row.nu);
      for (long j = 0; j <= row.nv; ++j) {
        const double v = j == row.nv ? st.v1
                                     : st.v0 + (st.v1 - st.v0) * static_cast<double>(j) /
                                                   static_cast<double>(row.nv);
        if (!ms.trims.empty() && !inside_loops(ms.trims, Vec2(u, v))) {
          ++a.trimmed;
          continue;
        }
        const SurfaceDerivatives der = ms.surface.derivatives(u, v);
        std::optional<Vec3> normal = sample_normal(der, st, u, v);
        if (!normal) {
          ++a.degenerate;
          continue;
        }
        const Vec3 n = flip ? Vec3(-*normal) : *normal;
        const bool edge_u = row.i == 0 || row.i == row.nu, edge_v = j == 0 || j == row.nv;
        const bool boundary = edge_u || edge_v;
        ++a.samples;
        a.boundary += boundary;
        // The trapezoidal rule's weight: |S_u x S_v| du dv, halved on each domain edge.
        const double w = der.su.cross(der.sv).norm() * (st.u1 - st.u0) /
                         static_cast<double>(row.nu) * (st.v1 - st.v0) /
                         static_cast<double>(row.nv) * (edge_u ? 0.5 : 1) * (edge_v ? 0.5 : 1);
        if (std::isfinite(w)) area += w;
        int entered = -1;
        const double s = grid->entry(der.s, n, tmax, &entered);
        if (!std::isfinite(s) || s > h) {
          // Decided after the gouge mesh exists: uncovered / over the limit, or exempt.
          a.failing.push_back({{row.surface, u, v, der.s}, n, s, boundary, w});
          continue;
        }
        if (entered >= 0 && std::isfinite(w)) {
          const Piece& pc = pieces[static_cast<std::size_t>(entered)];
          (tp.passes[static_cast<std::size_t>(pc.pass)].tool == ToolKind::Flat ? area_flat
                                                                               : area_ball) += w;
        }
        a.values.push_back(s);
        row_sum += s;
        if (s > a.max) {
          a.max = s;
          a.max_at = {row.surface, u, v, der.s};
        }
      }
    });
    for (ScallopAccumulator& a : acc) {
      res.samples += a.samples;
      res.boundary_samples += a.boundary;
      res.skipped_trimmed += a.trimmed;
      res.skipped_degenerate += a.degenerate;
      if (a.max > best) {
        best = a.max;
        res.max_scallop_at = a.max_at;
      }
      values.insert(values.end(), a.values.begin(), a.values.end());
      failing.insert(failing.end(), a.failing.begin(), a.failing.end());
    }
    for (const auto& [area, flat, ball, row_sum] : row_area) {
      res.area += area;
      res.area_flat += flat;
      res.area_ball += ball;
      sum += row_sum;
    }
    // Rows ran in parallel: sort the failing samples for a reproducible "first uncovered".
    std::sort(failing.begin(), failing.end(), [](const auto& x, const auto& y) {
      return std::tie(x.at.surface, x.at.u, x.at.v) < std::tie(y.at.surface, y.at.u, y.at.v);
    });
  }

  /// The gouge mesh: exact surface points on grids fine for the chordal estimate.
  void build_gouge_mesh() {
    std::vector<int> gouge_faces = faces;
    if (o.gouge_all_faces) {
      gouge_faces.clear();
      for (int k = 0; k < nsurf; ++k) gouge_faces.push_back(k);
    }
    double chordal = o.mesh_chordal > 0 ? o.mesh_chordal : res.gouge_tolerance / 4;
    auto triangles_for = [&](double c) {
      double n = 0;
      for (int f : gouge_faces) {
        const auto [mu, mv] = mesh_grid(stats_of(f), c);
        n += 2.0 * static_cast<double>(mu) * static_cast<double>(mv);
      }
      return n;
    };
    while (triangles_for(chordal) > static_cast<double>(o.max_mesh_triangles)) chordal *= 1.25;
    res.mesh_chordal = chordal;
    for (int f : gouge_faces) {
      const ModelSurface& ms = model.surfaces[static_cast<std::size_t>(f)];
      const SurfaceStats& st = stats_of(f);
      // Plain variables, not a structured binding: lambdas capture them (clang < 16).
      const auto grid_size = mesh_grid(st, chordal);
      const long mu = grid_size.first, mv = grid_size.second;
      std::vector<Vec3> pts(static_cast<std::size_t>((mu + 1) * (mv + 1)));
      parallel_for(static_cast<std::size_t>(mu + 1), threads, [&](unsigned, std::size_t i) {
        const double u =
            static_cast<long>(i) == mu
                ? st.u1
                : st.u0 + (st.u1 - st.u0) * static_cast<double>(i) / static_cast<double>(mu);
        for (long j = 0; j <= mv; ++j) {
          const double v =
              j == mv ? st.v1
                      : st.v0 + (st.v1 - st.v0) * static_cast<double>(j) / static_cast<double>(mv);
          pts[i * static_cast<std::size_t>(mv + 1) + static_cast<std::size_t>(j)] =
              ms.surface.evaluate(u, v);
        }
      });
      for (const Vec3& p : pts) {
        box_lo = box_lo.cwiseMin(p);
        box_hi = box_hi.cwiseMax(p);
      }
      auto at = [&](long i, long j) { return pts[static_cast<std::size_t>(i * (mv + 1) + j)]; };
      // Trimmed faces: the cells' triangles clipped to the trim loops in (u, v) (kernel's
      // TrimClipper, shared like surface evaluation: it defines the face), so that the mesh
      // is the face's material, no more (phantom gouges) and no less (missed ones).
      const std::unique_ptr<TrimClipper> clip =
          ms.trims.empty() ? nullptr : std::make_unique<TrimClipper>(ms);
      auto uv_at = [&](long i, long j) {
        return Vec2(
            i == mu ? st.u1
                    : st.u0 + (st.u1 - st.u0) * static_cast<double>(i) / static_cast<double>(mu),
            j == mv ? st.v1
                    : st.v0 + (st.v1 - st.v0) * static_cast<double>(j) / static_cast<double>(mv));
      };
      auto push = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
        const Triangle3 t(cgal(a), cgal(b), cgal(c));
        if (t.is_degenerate()) return;
        triangles.push_back(t);
        triangle_surface.push_back(f);
      };
      for (long i = 0; i < mu; ++i)
        for (long j = 0; j < mv; ++j) {
          const long corner[2][3][2] = {{{0, 0}, {1, 0}, {1, 1}}, {{0, 0}, {1, 1}, {0, 1}}};
          for (const auto& tri : corner) {
            if (clip) {
              const UVTriangle uv{uv_at(i + tri[0][0], j + tri[0][1]),
                                  uv_at(i + tri[1][0], j + tri[1][1]),
                                  uv_at(i + tri[2][0], j + tri[2][1])};
              const TrimClipper::Side side = clip->side(uv);
              if (side == TrimClipper::Side::outside) continue;
              if (side == TrimClipper::Side::crossed) {
                for (const UVTriangle& q : clip->clip(uv))
                  push(ms.surface.evaluate(q[0].x(), q[0].y()),
                       ms.surface.evaluate(q[1].x(), q[1].y()),
                       ms.surface.evaluate(q[2].x(), q[2].y()));
                continue;
              }
            }
            push(at(i + tri[0][0], j + tri[0][1]), at(i + tri[1][0], j + tri[1][1]),
                 at(i + tri[2][0], j + tri[2][1]));
          }
        }
    }
    res.mesh_triangles = static_cast<long>(triangles.size());
    tree = std::make_unique<TriangleTree>(triangles.begin(), triangles.end());
    if (!triangles.empty()) tree->build();
  }

  /// A traversal of the tree with tool position p, its axis piece [start, end].
  GougeTraversal traversal(const ToolPosition& p, const Vec3& start, const Vec3& end, double thr,
                           bool any_above) const {
    GougeTraversal tr;
    tr.triangles = &triangles;
    tr.tool = &p;
    tr.start = start;
    tr.end = end;
    tr.thr = thr;
    tr.first_above_thr = any_above;
    tr.resolution = 1e-6 * res.gouge_tolerance;
    return tr;
  }

  /// The deepest point above `thr` (-1 when none) of the mesh inside the tool solid, the
  /// holder up to reach_max (only visiting what may be deeper than thr); `any_above`:
  /// stop at the first point deeper than thr (the result is then > thr exactly when the
  /// full search's would be, but not the deepest).
  /// `blocker` (with any_above): a triangle index tried before the tree (a triangle that
  /// went deeper than thr into a similar position), then those in `more`; the one found
  /// deeper is left in *blocker. Only a shortcut: whether the depth exceeds thr is the
  /// same with any hints.
  double solid_depth(const ToolPosition& p, double reach_max, double thr, std::size_t* deepest,
                     bool any_above = false, std::size_t* blocker = nullptr,
                     std::initializer_list<std::size_t> more = {}) const {
    const Vec3 start = p.flat ? p.tip : Vec3(p.tip + p.radius * p.axis);
    const Vec3 lo = box_lo.array() - p.radius, hi = box_hi.array() + p.radius;
    double reach = std::min(reach_max, exit_distance(start, p.axis, lo, hi));
    // A finite ball-end tool: the points within radius of the axis segment, the
    // segment ending one radius below the top so that the rounded end stays inside.
    if (o.tool_length > 0)
      reach = std::min(reach, std::max(0.0, o.tool_length - (p.flat ? 0.0 : 2 * p.radius)));
    GougeTraversal tr = traversal(p, start, start + reach * p.axis, thr, any_above);
    const FlatDepth fd(p.tip, p.axis, p.radius, o.tool_length);
    if (p.flat) tr.flat = &fd;
    if (any_above && blocker) {
      if (*blocker < triangles.size()) tr.test(triangles[*blocker], *blocker);
      for (std::size_t m : more)
        if (tr.go_further() && m < triangles.size() && m != *blocker) tr.test(triangles[m], m);
    }
    if (tr.go_further()) tree->traversal(0, tr);
    if (any_above && blocker && tr.best > thr) *blocker = tr.best_triangle;
    if (deepest) *deepest = tr.best_triangle;
    return tr.best;
  }

  /// Is some mesh point deeper than thr inside the cylinder {base + s axis + q :
  /// from < s < to, q . axis = 0, |q| < radius}?
  bool cylinder_deeper(const Vec3& base, const Vec3& axis, double from, double to, double radius,
                       double thr) const {
    // The flat end's depth min(s', radius - |q|) from a tip thr below `from`, clipped
    // thr above `to`: deeper than thr exactly inside the cylinder shrunk by thr.
    ToolPosition p;
    p.flat = true;
    p.tip = base + (from - thr) * axis;
    p.axis = axis;
    p.radius = radius;
    p.c1 = p.tip;
    const double length = to - from + 2 * thr;
    GougeTraversal tr = traversal(p, p.tip, p.tip + length * axis, thr, true);
    const FlatDepth fd(p.tip, axis, radius, length);
    tr.flat = &fd;
    tree->traversal(0, tr);
    return tr.best > thr;
  }

  /// How far a tool solid of radius r may reach from `tip` along any axis: the tool
  /// length, or the farthest corner of the box its holder runs to (solid_depth()).
  double max_reach(const Vec3& tip, double r) const {
    double far2 = 0;
    for (int c = 0; c < 8; ++c) {
      Vec3 corner;
      for (int i = 0; i < 3; ++i) corner[i] = (c >> i & 1) ? box_hi[i] + r : box_lo[i] - r;
      far2 = std::max(far2, (corner - tip).squaredNorm());
    }
    const double far = std::sqrt(far2) * (1 + 1e-12) + r;
    return o.tool_length > 0 ? std::min(far, o.tool_length) : far;
  }

  /// The tool positions between two consecutive ones of a pass (a, b) where the tool's
  /// part more than 2 R above the tip sweeps farther than the sub-positions' spacing
  /// delta = sqrt(8 e R) allows: a turning axis moves a point s above the tip by up to
  /// dtip + s dtheta. Above lambda0 = max(2 R, (delta - dtip) / dtheta) every position of
  /// the move lies in one cylinder around the middle pose's axis (the bisector of a's and
  /// b's), radius R + dtip / 2 + L dtheta / 2 (L the reach), heights lambda0 cos(dtheta / 2)
  /// - dtip / 2 - R sin(dtheta / 2) to L + dtip / 2 + R sin(dtheta / 2); a surface point
  /// deeper than thr in one of them is deeper than thr in that cylinder. None: nothing to
  /// add. Else the middle pose is measured (appended to `extra` with its depth and
  /// triangle) and both halves again, down to moves whose upper part moves within delta.
  void sweep_positions(const ToolPosition& a, const ToolPosition& b, double thr, int depth,
                       std::vector<std::tuple<ToolPosition, double, std::size_t>>& extra) const {
    const double R = a.radius;
    const double dth = angle_between(a.axis, b.axis);
    if (!(dth > 0) || depth >= 24) return;
    const double dtip = (b.tip - a.tip).norm();
    const double delta = std::sqrt(8 * res.move_error * R);
    const double L = std::max(max_reach(a.tip, R), max_reach(b.tip, R)) + R;
    const double lambda0 = std::max(2 * R, std::max(0.0, delta - dtip) / dth);
    if (lambda0 >= L) return;
    Vec3 axis = a.axis + b.axis;
    if (axis.norm() < 1e-9) return;
    axis.normalize();
    const Vec3 tip = 0.5 * (a.tip + b.tip);
    const double sn = std::sin(dth / 2), cs = std::cos(dth / 2);
    if (!cylinder_deeper(tip, axis, lambda0 * cs - dtip / 2 - R * sn, L + dtip / 2 + R * sn,
                         R + dtip / 2 + L * dth / 2, thr))
      return;
    ToolPosition m = a;
    m.tip = tip;
    m.axis = axis;
    m.fraction = b.point == a.point ? 0.5 * (a.fraction + b.fraction) : 0.5 * (a.fraction + 1);
    m.c1 = m.flat ? tip : Vec3(tip + R * axis);  // the ball at the middle pose
    std::size_t tri = 0;
    const double dm = solid_depth(m, kInf, 0.0, &tri);
    sweep_positions(a, m, thr, depth + 1, extra);
    extra.emplace_back(m, dm, tri);
    sweep_positions(m, b, thr, depth + 1, extra);
  }

  /// The gouge depth per tool position, per pass and overall.
  void measure_gouge() {
    if (!triangles.empty() && !positions.empty()) {
      // Per position, the deepest point inside the tool (so that every pass's figures
      // are exact, and the overall maximum is the one measured even when it is within
      // the tolerance).
      std::vector<double> depth(positions.size(), -1);
      std::vector<std::size_t> deepest(positions.size(), 0);
      const double tol = res.gouge_tolerance;
      // After position k: the positions sweep_positions() adds before position k + 1.
      std::vector<std::vector<std::tuple<ToolPosition, double, std::size_t>>> between(
          positions.size());
      ProgressCounter done(o.progress, "gouge", static_cast<long>(positions.size()));
      parallel_for(positions.size(), threads, [&](unsigned, std::size_t k) {
        const ProgressStep step(done);
        if (k + 1 < positions.size() && positions[k + 1].pass == positions[k].pass)
          sweep_positions(positions[k], positions[k + 1], tol, 0, between[k]);
        std::size_t tri = 0;
        const double dk = solid_depth(positions[k], kInf, 0.0, &tri);
        if (!(dk > 0)) return;
        depth[k] = dk;
        deepest[k] = tri;
      });
      double gmax = 0;
      auto tally = [&](const ToolPosition& p, double dk, std::size_t tri_index) {
        if (!(dk > 0)) return;
        const Triangle3& tri = triangles[tri_index];
        const Point3 c = CGAL::centroid(tri);
        const ToolSpot at{p.pass, p.point, p.fraction, triangle_surface[tri_index],
                          Vec3(c.x(), c.y(), c.z())};
        if (dk > gmax) {
          gmax = dk;
          res.max_gouge_at = at;
        }
        if (dk <= tol) return;
        ++res.gouging_positions;
        if (res.gouging_passes.empty() || res.gouging_passes.back().pass != p.pass) {
          PassGouge g;
          g.pass = p.pass;
          g.surface = tp.passes[static_cast<std::size_t>(p.pass)].surface;
          g.tool = p.flat ? ToolKind::Flat : ToolKind::Ball;
          res.gouging_passes.push_back(g);
        }
        PassGouge& g = res.gouging_passes.back();
        ++g.positions;
        if (dk > g.max_depth) {
          g.max_depth = dk;
          g.max_at = at;
        }
      };
      for (std::size_t k = 0; k < positions.size(); ++k) {
        tally(positions[k], depth[k], deepest[k]);
        for (const auto& [p, dk, tri] : between[k]) tally(p, dk, tri);
        res.sweep_positions += static_cast<long>(between[k].size());
      }
      res.max_gouge = gmax;
    }
  }

  /// The samples no tool can reach (exempt from coverage) decided, then the failures
  /// tallied into the result.
  void decide_failures() { tally_failures(find_inaccessible()); }

  /// Per failing sample: whether every tool position touching it gouges.
  std::vector<char> find_inaccessible() {
    // A sample x (normal n) is inaccessible when every tool position touching it gouges:
    // the ball of radius rho tangent at x (centre x + rho n) alone, or with its holder
    // along every axis of the cone; without a ball end, the flat end along n.
    std::vector<char> exempt(failing.size(), 0);
    if (o.exempt_inaccessible && !triangles.empty() && !failing.empty()) {
      // Blocked: penetrating deeper than the mesh can be wrong by (see the header).
      const double tol = res.access_tolerance =
          std::max(res.mesh_chordal, 1e-6 * res.gouge_tolerance);
      std::vector<Vec3> axes_local;  // (tilt, azimuth) in the frame (e1, e2, n)
      axes_local.push_back(Vec3::UnitZ());
      const double step = tp.max_tilt / std::max(1, o.access_tilt_steps);
      for (int k = 1; step > 0 && k <= o.access_tilt_steps; ++k)
        for (int j = 0; j < o.access_azimuths; ++j) {
          const double th = k * step, ph = 2 * M_PI * j / o.access_azimuths;
          axes_local.push_back(
              Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
        }
      // Per worker and per axis, the triangle that blocked it at the worker's last sample:
      // neighbouring samples (the list runs along the grid rows) are mostly blocked by
      // the same triangles, tested without a search.
      std::vector<std::vector<std::size_t>> blockers(
          threads, std::vector<std::size_t>(axes_local.size() + 1, triangles.size()));
      parallel_for(failing.size(), threads, [&](unsigned t, std::size_t k) {
        std::vector<std::size_t>& blocker = blockers[t];
        const ScallopAccumulator::Failing& f = failing[k];
        ToolPosition p;
        p.flat = !tp.has_ball;
        p.radius = tp.has_ball ? tp.ball.radius : tp.flat.radius;
        if (p.flat) {
          p.tip = f.at.point, p.axis = f.n, p.c1 = p.tip;
          exempt[k] = solid_depth(p, kInf, tol, nullptr, true) > tol;
          return;
        }
        const Vec3 c = f.at.point + p.radius * f.n;
        p.c1 = c;
        p.axis = f.n;
        p.tip = c - p.radius * f.n;
        if (solid_depth(p, 0.0, tol, nullptr, true, &blocker[0]) > tol) {  // the ball alone
          exempt[k] = 1;
          return;
        }
        // The tool-axis model of the planner (tool_interference.h): the normal and a cone
        // grid with azimuth 0 towards +z.
        Vec3 e1 = Vec3::UnitZ() - Vec3::UnitZ().dot(f.n) * f.n;
        if (e1.norm() < 1e-6) e1 = f.n.unitOrthogonal();
        e1.normalize();
        const Vec3 e2 = f.n.cross(e1);
        // Then the axis before it here (mostly the neighbouring azimuth) and the one a
        // tilt step lower.
        const std::size_t az = static_cast<std::size_t>(std::max(1, o.access_azimuths));
        for (std::size_t j = 0; j < axes_local.size(); ++j) {
          const Vec3& l = axes_local[j];
          p.axis = l.x() * e1 + l.y() * e2 + l.z() * f.n;
          p.tip = c - p.radius * p.axis;
          if (solid_depth(p, kInf, tol, nullptr, true, &blocker[j + 1],
                          {blocker[j], j > az ? blocker[j + 1 - az] : triangles.size()}) <= tol)
            return;  // a clear position
        }
        exempt[k] = 1;
      });
      res.failing_checked = static_cast<long>(failing.size());
    }
    return exempt;
  }

  /// The failing samples into the result (inaccessible, uncovered, over the limit) and
  /// the scallop statistics.
  void tally_failures(const std::vector<char>& exempt) {
    for (std::size_t k = 0; k < failing.size(); ++k) {
      const ScallopAccumulator::Failing& f = failing[k];
      if (std::isfinite(f.area)) (exempt[k] ? res.area_inaccessible : res.area_failing) += f.area;
      if (exempt[k]) {
        ++res.inaccessible;
        if (std::isfinite(f.scallop))
          res.inaccessible_max_scallop = std::max(res.inaccessible_max_scallop, f.scallop);
        continue;
      }
      if (res.failures.size() < o.max_failures_listed) res.failures.push_back({f.at, f.scallop});
      if (!std::isfinite(f.scallop)) {
        if (res.uncovered == 0) res.first_uncovered_at = f.at;
        ++res.uncovered;
        res.uncovered_boundary += f.boundary;
        continue;
      }
      ++res.over_limit;
      values.push_back(f.scallop);
      sum += f.scallop;
      if (f.scallop > best) {
        best = f.scallop;
        res.max_scallop_at = f.at;
      }
    }
    res.max_scallop = std::max(best, 0.0);
    res.uncovered_fraction =
        res.samples > 0 ? static_cast<double>(res.uncovered) / static_cast<double>(res.samples)
                        : 0.0;
    if (!values.empty()) {
      res.mean_scallop = sum / static_cast<double>(values.size());
      const std::size_t k =
          static_cast<std::size_t>(std::floor(0.99 * static_cast<double>(values.size() - 1)));
      std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
      res.p99_scallop = values[k];
    }
  }
};

void ToolpathCheckDeleter::operator()(ToolpathCheck* c) const {
  delete c;
}

ToolpathCheckPhases::ToolpathCheckPhases(const Model& model, const ToolpathDescription& tp,
                                         const ToolpathCheckOptions& o)
    : c_(new ToolpathCheck(model, tp, o)) {}

void ToolpathCheckPhases::check_inputs() {
  c_->check_inputs();
  c_->start_result();
  c_->check_work();
}
const std::vector<ToolPosition>& ToolpathCheckPhases::build_tool_moves() {
  c_->build_tool_moves();
  return c_->positions;
}
double ToolpathCheckPhases::choose_sample_spacing() {
  c_->choose_sample_spacing();
  return c_->d;
}
void ToolpathCheckPhases::sample_scallop() {
  c_->sample_scallop();
}
ToolpathCheckPhases::Sampled ToolpathCheckPhases::sampled() const {
  return {c_->best, c_->values.size(), c_->failing.size()};
}
std::size_t ToolpathCheckPhases::build_gouge_mesh() {
  c_->build_gouge_mesh();
  return c_->triangles.size();
}
void ToolpathCheckPhases::measure_gouge() {
  c_->measure_gouge();
}
void ToolpathCheckPhases::decide_failures() {
  c_->decide_failures();
}
const ToolpathCheckResult& ToolpathCheckPhases::result() const {
  return c_->res;
}

}  // namespace detail

ToolpathCheckResult check_toolpath(const Model& model, const ToolpathDescription& tp,
                                   const ToolpathCheckOptions& o) {
  return detail::ToolpathCheck(model, tp, o).run();
}

ToolpathCheckWork estimate_check_work(const ToolpathDescription& tp,
                                      const ToolpathCheckOptions& o) {
  const double h = o.scallop > 0 ? o.scallop : tp.scallop;
  if (!(h > 0) || !std::isfinite(h) || !(o.subsample_error > 0))
    throw ArgumentError("estimate_check_work: the scallop height and subsample_error must be > 0");
  if ((tp.has_flat && !(tp.flat.radius > 0)) || (tp.has_ball && !(tp.ball.radius > 0)))
    throw ArgumentError("estimate_check_work: tool radii must be > 0");
  return count_moves(tp, o.subsample_error * h);
}

}  // namespace regionmill
