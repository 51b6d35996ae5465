#include <regionmill/classification/region_map.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <unordered_map>

#include <regionmill/classification/curvature_numerators.h>
#include <regionmill/classification/surface_area.h>
#include <regionmill/kernel/bernstein_roots.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/parallel_for.h>
#include <regionmill/kernel/parameter_interval.h>
#include <regionmill/kernel/trim_clip.h>
#include <regionmill/kernel/trim_loops.h>

namespace regionmill {

const char* to_string(CurveKind k) {
  switch (k) {
    case CurveKind::Interior:
      return "interior";
    case CurveKind::Boundary:
      return "boundary";
    case CurveKind::Discontinuity:
      return "discontinuity";
  }
  return "interior";
}

const char* to_string(SingularKind k) {
  return k == SingularKind::Degenerate ? "degenerate" : "unresolved";
}

void RegionTotals::add(RegionLabel label, double area) {
  switch (label) {
    case RegionLabel::Convex:
      convex += area;
      break;
    case RegionLabel::Concave:
      concave += area;
      break;
    case RegionLabel::Saddle:
      saddle += area;
      break;
    case RegionLabel::Developable:
      developable += area;
      break;
    case RegionLabel::Flat:
      flat += area;
      break;
    case RegionLabel::Undecided:
      undecided += area;
      break;
  }
}

RegionTotals& RegionTotals::operator+=(const RegionTotals& o) {
  convex += o.convex;
  concave += o.concave;
  saddle += o.saddle;
  developable += o.developable;
  developable_bends_away += o.developable_bends_away;
  flat += o.flat;
  undecided += o.undecided;
  return *this;
}

RegionStats& RegionStats::operator+=(const RegionStats& o) {
  cells += o.cells, interval += o.interval, exact += o.exact;
  undecided += o.undecided, strips += o.strips, patches += o.patches;
  developable_patches += o.developable_patches, flat_patches += o.flat_patches;
  exact_edge_proofs += o.exact_edge_proofs, exact_skipped += o.exact_skipped;
  nodes_skipped += o.nodes_skipped;
  patches_outside += o.patches_outside, cells_outside += o.cells_outside;
  analytic_surfaces += o.analytic_surfaces, analytic_patches += o.analytic_patches;
  undecided_area_param += o.undecided_area_param;
  largest_undecided = std::max(largest_undecided, o.largest_undecided);
  return *this;
}

const char* to_string(RegionLabel l) {
  switch (l) {
    case RegionLabel::Convex:
      return "convex";
    case RegionLabel::Concave:
      return "concave";
    case RegionLabel::Saddle:
      return "saddle";
    case RegionLabel::Developable:
      return "developable";
    case RegionLabel::Flat:
      return "flat";
    case RegionLabel::Undecided:
      return "undecided";
  }
  return "undecided";
}

namespace {

using Poly = std::vector<Vec2>;

/// Clips a convex polygon to the half-plane coord(axis) >= c (keep_above) or <= c.
Poly clip(const Poly& p, int axis, double c, bool keep_above) {
  Poly out;
  const std::size_t n = p.size();
  auto inside = [&](const Vec2& q) { return keep_above ? q[axis] >= c : q[axis] <= c; };
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = p[i];
    const Vec2& b = p[(i + 1) % n];
    const bool ia = inside(a), ib = inside(b);
    if (ia) out.push_back(a);
    if (ia != ib) {
      const double t = (c - a[axis]) / (b[axis] - a[axis]);
      Vec2 x = a + t * (b - a);
      x[axis] = c;
      out.push_back(x);
    }
  }
  return out;
}

double signed_area(const Poly& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& x = p[i];
    const Vec2& y = p[(i + 1) % p.size()];
    a += x.x() * y.y() - x.y() * y.x();
  }
  return 0.5 * a;
}

double polygon_area_3d(const NurbsSurface& s, const Poly& p) {
  if (p.size() < 3) return 0;
  if (p.size() == 4 && p[0].y() == p[1].y() && p[2].y() == p[3].y() && p[0].x() == p[3].x() &&
      p[1].x() == p[2].x())
    return box_area(s, std::min(p[0].x(), p[1].x()), std::max(p[0].x(), p[1].x()),
                    std::min(p[0].y(), p[3].y()), std::max(p[0].y(), p[3].y()));
  // Small pieces (the curve strips) need only a low-order rule: |n| varies little there.
  Vec2 lo = p[0], hi = p[0];
  for (const Vec2& q : p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const double du = s.knots_u().back() - s.knots_u().front(),
               dv = s.knots_v().back() - s.knots_v().front();
  const double extent = std::max((hi.x() - lo.x()) / du, (hi.y() - lo.y()) / dv);
  const int order = extent < 1.0 / 64 ? 2 : 4;
  // Large pieces (a half patch beside a straight parabolic line) are split like
  // box_area's boxes: at most 1/8 of the domain per sub-quad for the rule to resolve |n|.
  const int split = std::clamp(static_cast<int>(std::ceil(8 * extent)), 1, 16);
  double a = 0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i)
    a += quad_area(s, {p[0], p[i], p[i + 1], p[i + 1]}, order, split);
  return a;
}

/// The sub-quad split polygon_area_3d uses for a triangle.
int triangle_split(const NurbsSurface& s, const Vec2& a, const Vec2& b, const Vec2& c) {
  const Vec2 lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
  const double du = s.knots_u().back() - s.knots_u().front(),
               dv = s.knots_v().back() - s.knots_v().front();
  const double extent = std::max((hi.x() - lo.x()) / du, (hi.y() - lo.y()) / dv);
  return std::clamp(static_cast<int>(std::ceil(8 * extent)), 1, 16);
}

/// Clips the polygon `p` (any simple polygon) to the convex counter-clockwise polygon
/// `window` (Sutherland-Hodgman: one half-plane per window edge). The result may have
/// degenerate edges where `p` leaves and re-enters; its signed area is exact.
Poly clip_to_convex(Poly p, const Poly& window) {
  const std::size_t m = window.size();
  for (std::size_t e = 0; e < m && !p.empty(); ++e) {
    const Vec2 a = window[e], b = window[(e + 1) % m];
    const Vec2 d = b - a;
    auto side = [&](const Vec2& q) { return d.x() * (q.y() - a.y()) - d.y() * (q.x() - a.x()); };
    Poly out;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec2& x = p[i];
      const Vec2& y = p[(i + 1) % p.size()];
      const double sx = side(x), sy = side(y);
      if (sx >= 0) out.push_back(x);
      if ((sx >= 0) != (sy >= 0)) out.push_back(x + (sx / (sx - sy)) * (y - x));
    }
    p = std::move(out);
  }
  return p;
}

/// 3-D area of the part of the convex piece `window` inside the trims: every loop
/// clipped to the window, integrated over a signed fan (outer loops counter-clockwise
/// add, holes clockwise subtract; the signed fan of a non-convex polygon integrates
/// exactly what the polygon covers).
double trimmed_piece_area(const NurbsSurface& s, const Poly& window,
                          const std::vector<TrimLoop>& loops) {
  double a = 0;
  for (const TrimLoop& loop : loops) {
    const Poly c = clip_to_convex(loop.uv, window);
    for (std::size_t i = 1; i + 1 < c.size(); ++i) {
      const Vec2 e1 = c[i] - c[0], e2 = c[i + 1] - c[0];
      const double cross = e1.x() * e2.y() - e1.y() * e2.x();
      if (cross == 0) continue;
      a += (cross > 0 ? 1.0 : -1.0) * quad_area(s, {c[0], c[i], c[i + 1], c[i + 1]}, 4,
                                                triangle_split(s, c[0], c[i], c[i + 1]));
    }
  }
  return std::max(a, 0.0);
}

Vec2 centroid(const Poly& p) {
  Vec2 c = Vec2::Zero();
  for (const Vec2& q : p) c += q;
  return c / static_cast<double>(p.size());
}

/// The three parts of a curve strip in the patch's local (s, t), counter-clockwise and
/// clipped to the strip's cell: below the band, the band, above the band.
struct StripPolygons {
  Poly below, band, above;
};

StripPolygons strip_polygons(const CurveStrip& st) {
  // Built in (graph variable, dependent variable) coordinates, then mapped to (s, t).
  auto make = [&](const Poly& p) {
    Poly r;
    for (const Vec2& q : clip(clip(p, 1, st.lo, true), 1, st.hi, false))
      r.push_back(st.transposed ? Vec2(q.y(), q.x()) : q);
    if (signed_area(r) < 0) std::reverse(r.begin(), r.end());
    return r;
  };
  const Vec2 c0(st.a0, st.g0), c1(st.a1, st.g1), dn(0, st.delta);
  return {make({Vec2(st.a0, st.lo), Vec2(st.a1, st.lo), c1 - dn, c0 - dn}),
          make({c0 - dn, c1 - dn, c1 + dn, c0 + dn}),
          make({c0 + dn, c1 + dn, Vec2(st.a1, st.hi), Vec2(st.a0, st.hi)})};
}

/// A segment of a parabolic curve before chaining.
struct Segment {
  int surface;
  Vec2 a, b;  ///< in the surface's (u, v)
  CurveKind kind;
  double band;
};

/// kappa restricted to the four edges of a patch (s = 0, s = 1, t = 0, t = 1), for
/// finding sign jumps across shared boundaries.
struct PatchEdges {
  int surface;
  double u0, u1, v0, v1;
  std::array<Bernstein<Interval>, 4> kappa;
  /// Point of edge e at edge parameter x in [0, 1], in the surface's (u, v).
  Vec2 uv(int e, double x) const {
    switch (e) {
      case 0:
        return Vec2(u0, lerp_in(v0, v1, x));
      case 1:
        return Vec2(u1, lerp_in(v0, v1, x));
      case 2:
        return Vec2(lerp_in(u0, u1, x), v0);
      default:
        return Vec2(lerp_in(u0, u1, x), v1);
    }
  }
};

int certain_sign(const Interval& x) {
  return x.inf() > 0 ? 1 : (x.sup() < 0 ? -1 : 0);
}

class PatchWork {
 public:
  PatchWork(const std::shared_ptr<const NurbsSurface>& s, int si, int a, int b, bool flip,
            const RegionMapOptions& o, RegionMap& out, std::vector<Segment>& segs,
            std::vector<PatchEdges>& edges, const std::vector<TrimLoop>* trims = nullptr,
            const TrimClipper* clipper = nullptr)
      : s_(*s),
        si_(si),
        a_(a),
        b_(b),
        flip_(flip),
        o_(o),
        out_(out),
        segs_(segs),
        pc_(s, a, b),
        trims_(trims),
        clipper_(clipper) {
    du_ = pc_.u1() - pc_.u0();
    dv_ = pc_.v1() - pc_.v0();
    const Bernstein2<Interval>& k = pc_.enclosure().kappa;
    edges.push_back({si,
                     pc_.u0(),
                     pc_.u1(),
                     pc_.v0(),
                     pc_.v1(),
                     {k.edge_s0(), k.edge_s1(), k.edge_t0(), k.edge_t1()}});
  }

  void run() {
    ++out_.stats.patches;
    // Exact numerators of very high degree are mapped by intervals alone (what those
    // cannot decide is undecided); linkrods.step's degree (6, 10) rational faces (kappa of
    // degree (44, 76)) cost about 20 ms a patch in integers.
    exact_ok_ = pc_.enclosure().kappa.coefficients().size() <= kExactCoefficients;
    bool certainly_generic = false;
    for (const Interval& c : pc_.enclosure().kappa.coefficients())
      certainly_generic = certainly_generic || certain_sign(c) != 0;
    // Without exact arithmetic kappa == 0 cannot be proved: such a patch is mapped
    // as a generic one (its cells then end undecided).
    const PatchShape shape = exact_ok_ || certainly_generic ? pc_.shape() : PatchShape::Generic;
    if (shape == PatchShape::Flat) {
      ++out_.stats.flat_patches;
      add_piece(box_poly(0, 1, 0, 1), RegionLabel::Flat, Certificate::Exact, false);
      return;
    }
    if (shape == PatchShape::Developable) {
      ++out_.stats.developable_patches;
      developable();
      return;
    }
    // A patch of degree 1 in u (or v) — a ruled face, common in CAD — has H_uu == 0,
    // so L' == 0 (N' == 0) and kappa = -M'^2 <= 0. Its zero set {M' = 0} is a double
    // root of kappa, which no interval (or exact) coefficient test can ever decide:
    // mapped directly, every cell along it ends undecided at the resolution limit.
    // There the sign map of M' is computed instead: kappa < 0 where M' != 0 and
    // kappa == 0 where M' == 0, so M's decided cells are saddle, its cells with
    // M' == 0 developable, its curve strips and zero edges K = 0.
    const bool ruled = identically_zero(pc_.enclosure().L) || identically_zero(pc_.enclosure().N);
    const Bernstein2<Interval>& loose = ruled ? pc_.enclosure().M : pc_.enclosure().kappa;
    auto exact = [this, ruled]() -> const Bernstein2<Exact>& {
      return ruled ? pc_.exact().M : pc_.exact().kappa;
    };
    const Bernstein2<Interval>* f = &loose;
    Bernstein2<Interval> tight;
    if (exact_ok_ && loose_enclosure(loose)) {
      // The enclosure from interval control points loses most of its digits to the
      // cancellation in L N - M^2 when K is small against the terms (nearly flat or
      // nearly developable faces: hammer.iges face 30 had no cell decided by
      // intervals). The exact coefficients, computed once for the patch and rounded
      // outwards, are an enclosure as valid and as tight as a double allows.
      tight = rounded(exact());
      f = &tight;
    }
    SignMapOptions smo = sign_map_options();
    if (!exact_ok_) smo.exact_budget = -1;
    const SignMap sm = sign_map(*f, exact, smo);
    account(sm);
    // kappa's sign from the mapped polynomial's: itself, or -(M')^2.
    auto kappa_sign = [ruled](Sign m) { return ruled && m != Sign::Zero ? Sign::Negative : m; };
    for (const SignCell& c : sm.cells) {
      const Poly p = box_poly(c.box.s0, c.box.s1, c.box.t0, c.box.t1);
      if (c.sign == SignClass::Undecided) {
        add_piece(p, RegionLabel::Undecided, Certificate::Interval, false);
        undecided_.push_back(c.box);
        continue;
      }
      add_signed(p,
                 kappa_sign(c.sign == SignClass::Positive   ? Sign::Positive
                            : c.sign == SignClass::Negative ? Sign::Negative
                                                            : Sign::Zero),
                 c.certificate);
    }
    for (CurveStrip st : sm.strips) {
      st.below = kappa_sign(st.below);
      st.above = kappa_sign(st.above);
      strip(st);
    }
    for (const ZeroEdge& z : sm.zero_edges) zero_edge(z);
    singular_points();
  }

 private:
  /// Patches whose kappa has at most this many coefficients use exact arithmetic
  /// (and get their enclosure from the exact coefficients when it is loose): up to
  /// rational degree (10, 10), kappa of degree (76, 76).
  static constexpr std::size_t kExactCoefficients = 77 * 77;

  /// Not decided by its coefficients, and some coefficient's width is large against
  /// the largest magnitude (the intervals cannot resolve the polynomial's small values).
  static bool loose_enclosure(const Bernstein2<Interval>& f) {
    const CoefficientSign cs = f.coefficient_sign();
    if (cs == CoefficientSign::Positive || cs == CoefficientSign::Negative) return false;
    double width = 0, mag = 0;
    for (const Interval& c : f.coefficients()) {
      width = std::max(width, c.sup() - c.inf());
      mag = std::max(mag, std::max(std::fabs(c.inf()), std::fabs(c.sup())));
    }
    return width > 1e-6 * mag;
  }

  /// The exact coefficients rounded outwards to intervals.
  static Bernstein2<Interval> rounded(const Bernstein2<Exact>& e) {
    std::vector<Interval> c;
    c.reserve(e.coefficients().size());
    for (const Exact& x : e.coefficients()) {
      const std::pair<double, double> r = CGAL::to_interval(x);
      c.emplace_back(r.first, r.second);
    }
    return Bernstein2<Interval>(e.degree_u(), e.degree_v(), std::move(c));
  }

  /// Every interval coefficient is [0, 0]: the exact coefficients (which the
  /// intervals contain) are all zero, so the polynomial is identically zero.
  static bool identically_zero(const Bernstein2<Interval>& f) {
    for (const Interval& c : f.coefficients())
      if (c.inf() != 0 || c.sup() != 0) return false;
    return true;
  }

  /// Local (s, t) in [0, 1]^2 to the surface's (u, v), inside the patch's box (see lerp_in).
  Vec2 uv(double s, double t) const {
    return Vec2(lerp_in(pc_.u0(), pc_.u1(), s), lerp_in(pc_.v0(), pc_.v1(), t));
  }
  Poly box_poly(double s0, double s1, double t0, double t1) const {
    return {Vec2(s0, t0), Vec2(s1, t0), Vec2(s1, t1), Vec2(s0, t1)};
  }

  SignMapOptions sign_map_options() const {
    SignMapOptions smo;
    smo.tolerance = o_.tolerance;
    smo.exact_budget = o_.exact_budget;
    smo.max_nodes = o_.max_nodes;
    if (clipper_) {
      // A cell's (u, v) box, widened by a few ulps of the patch so that rounding in
      // uv() cannot make a cell touching the face look outside it.
      smo.region = [this](const Box2& b) {
        const double eu = 1e-14 * du_, ev = 1e-14 * dv_;
        const Vec2 lo = uv(b.s0, b.t0) - Vec2(eu, ev), hi = uv(b.s1, b.t1) + Vec2(eu, ev);
        switch (clipper_->side(lo, hi)) {
          case TrimClipper::Side::inside:
            return BoxSide::Inside;
          case TrimClipper::Side::outside:
            return BoxSide::Outside;
          default:
            return BoxSide::Crossed;
        }
      };
    }
    return smo;
  }

  void account(const SignMap& sm) {
    out_.stats.cells += static_cast<long>(sm.cells.size());
    out_.stats.interval += sm.stats.cells_interval;
    out_.stats.exact += sm.stats.cells_exact;
    out_.stats.undecided += sm.stats.cells_undecided;
    out_.stats.strips += sm.stats.strips;
    out_.stats.exact_edge_proofs += sm.stats.exact_edge_proofs;
    out_.stats.exact_skipped += sm.stats.exact_skipped;
    out_.stats.nodes_skipped += sm.stats.nodes_skipped;
    out_.stats.cells_outside += sm.stats.cells_outside;
    out_.stats.undecided_area_param += sm.area(SignClass::Undecided);
    for (const SignCell& c : sm.cells)
      if (c.sign == SignClass::Undecided)
        out_.stats.largest_undecided = std::max(out_.stats.largest_undecided,
                                                std::max(c.box.s1 - c.box.s0, c.box.t1 - c.box.t0));
  }

  /// Sign of L' at a local point, certified (interval, then exact).
  std::pair<Sign, Certificate> l_sign(const Vec2& p) {
    if (l_patch_ == 0) {  // once: does L' have one certain sign on the whole patch?
      const CoefficientSign cs = pc_.enclosure().L.coefficient_sign();
      l_patch_ = cs == CoefficientSign::Positive ? 1 : (cs == CoefficientSign::Negative ? -1 : 2);
    }
    if (l_patch_ == 1 || l_patch_ == -1) return {sign_of(l_patch_), Certificate::Interval};
    {
      [[maybe_unused]] RoundingGuard<Interval> guard;
      const Interval x = pc_.enclosure().L.evaluate(Interval(p.x()), Interval(p.y()));
      if (certain_sign(x) != 0) return {sign_of(certain_sign(x)), Certificate::Interval};
    }
    if (!exact_ok_) return {Sign::Zero, Certificate::Interval};  // unknown (L' != 0 where K > 0)
    const Exact e = pc_.exact().L.evaluate(Exact(p.x()), Exact(p.y()));
    return {sign_of(e), Certificate::Exact};
  }

  /// A piece in local coordinates with the sign of kappa known.
  void add_signed(const Poly& p, Sign kappa, Certificate c) {
    if (p.size() < 3 || signed_area(p) <= 0) return;
    if (kappa == Sign::Negative) return add_piece(p, RegionLabel::Saddle, c, false);
    if (kappa == Sign::Zero)
      return add_piece(p, RegionLabel::Developable, Certificate::Exact, false);
    // K > 0: L' has one sign on the (connected) piece; its centroid is inside it.
    const auto [l, lc] = l_sign(centroid(p));
    if (l == Sign::Zero) return add_piece(p, RegionLabel::Undecided, Certificate::Interval, false);
    const bool away = (l == Sign::Negative) != flip_;
    add_piece(p, away ? RegionLabel::Convex : RegionLabel::Concave,
              lc == Certificate::Exact ? lc : c, false);
  }

  void add_piece(const Poly& local, RegionLabel label, Certificate c, bool bends_away) {
    if (local.size() < 3) return;
    RegionPiece piece;
    piece.surface = si_;
    piece.patch_u = a_;
    piece.patch_v = b_;
    for (const Vec2& q : local) piece.uv.push_back(uv(q.x(), q.y()));
    piece.label = label;
    piece.certificate = c;
    piece.bends_away = bends_away;
    if (trims_ && !trims_->empty()) {
      // A trimmed face: only the part of the piece inside its loops counts.
      Poly window = piece.uv;
      if (signed_area(window) < 0) std::reverse(window.begin(), window.end());
      piece.area = trimmed_piece_area(s_, window, *trims_);
      if (!(piece.area > 0)) return;  // wholly outside the face
    } else {
      piece.area = polygon_area_3d(s_, piece.uv);
    }
    RegionTotals& t = out_.totals;  // this patch's surface (map_patches)
    t.add(label, piece.area);
    if (label == RegionLabel::Developable && bends_away) t.developable_bends_away += piece.area;
    out_.pieces.push_back(std::move(piece));
  }

  void strip(const CurveStrip& st) {
    const StripPolygons sp = strip_polygons(st);
    add_signed(sp.below, st.below, Certificate::Interval);
    add_piece(sp.band, RegionLabel::Undecided, Certificate::Interval, false);
    add_signed(sp.above, st.above, Certificate::Interval);
    const auto p0 = st.start(), p1 = st.end();
    const double scale = st.transposed ? du_ : dv_;
    segs_.push_back({si_, uv(p0.first, p0.second), uv(p1.first, p1.second), CurveKind::Interior,
                     st.delta * scale});
  }

  void add_singular(double s, double t, SingularKind kind, double size) {
    SingularPoint sp;
    sp.surface = si_;
    sp.uv = uv(s, t);
    sp.xyz = s_.evaluate(sp.uv.x(), sp.uv.y());
    sp.kind = kind;
    sp.size = size;
    out_.singular_points.push_back(sp);
  }

  void zero_edge(const ZeroEdge& z) {
    const bool on_boundary =
        (z.s0 == z.s1 && (z.s0 == 0 || z.s0 == 1)) || (z.t0 == z.t1 && (z.t0 == 0 || z.t0 == 1));
    if (on_boundary && degenerate_edge(z)) {
      // A collapsed edge shows once per factor of kappa: report it once.
      for (const SingularPoint& q : out_.singular_points)
        if (q.surface == si_ && q.kind == SingularKind::Degenerate &&
            q.uv == uv(0.5 * (z.s0 + z.s1), 0.5 * (z.t0 + z.t1)))
          return;
      add_singular(0.5 * (z.s0 + z.s1), 0.5 * (z.t0 + z.t1), SingularKind::Degenerate,
                   std::max(z.s1 - z.s0, z.t1 - z.t0));
      return;
    }
    segs_.push_back({si_, uv(z.s0, z.t0), uv(z.s1, z.t1),
                     on_boundary ? CurveKind::Boundary : CurveKind::Interior, 0.0});
  }

  /// n == 0 along a patch edge (a collapsed edge), decided exactly.
  bool degenerate_edge(const ZeroEdge& z) {
    const CurvatureNumerators<Exact>& e = pc_.exact();
    for (const Bernstein2<Exact>& nc : e.n) {
      const Bernstein<Exact> edge = z.s0 == z.s1 ? (z.s0 == 0 ? nc.edge_s0() : nc.edge_s1())
                                                 : (z.t0 == 0 ? nc.edge_t0() : nc.edge_t1());
      if (edge.coefficient_sign() != CoefficientSign::Zero) return false;
    }
    return true;
  }

  /// Undecided cells, grouped by touching boxes, become singular points.
  void singular_points() {
    std::vector<int> group(undecided_.size(), -1);
    int groups = 0;
    // Candidates for touching by a uniform grid of the largest cell's size (a box meets
    // only boxes registered in its own or the neighbouring grid cells): linear in the
    // number of cells instead of quadratic (hundreds of thousands on a ruled face).
    // Boxes larger than the grid (cells left undecided by the sign map's node budget:
    // a few) are compared with every box.
    double g = INFINITY;
    for (const Box2& b : undecided_) g = std::min(g, std::max(b.s1 - b.s0, b.t1 - b.t0));
    g *= 2;
    std::vector<std::size_t> big;
    std::unordered_map<long long, std::vector<std::size_t>> grid;
    const long long kSide = 1LL << 31;
    auto cell_of = [&](double x) { return static_cast<long long>(std::floor(x / g)); };
    auto key = [&](long long i, long long j) { return i * kSide + j; };
    if (g > 0 && std::isfinite(g))
      for (std::size_t i = 0; i < undecided_.size(); ++i) {
        const Box2& b = undecided_[i];
        if (std::max(b.s1 - b.s0, b.t1 - b.t0) > g)
          big.push_back(i);
        else
          grid[key(cell_of(b.s0), cell_of(b.t0))].push_back(i);
      }
    for (std::size_t i = 0; i < undecided_.size(); ++i) {
      if (group[i] >= 0) continue;
      std::vector<std::size_t> stack{i};
      group[i] = groups;
      Box2 ext = undecided_[i];
      while (!stack.empty()) {
        const std::size_t k = stack.back();
        stack.pop_back();
        const Box2& a = undecided_[k];
        ext = Box2{std::min(ext.s0, a.s0), std::max(ext.s1, a.s1), std::min(ext.t0, a.t0),
                   std::max(ext.t1, a.t1)};
        if (!(g > 0 && std::isfinite(g))) continue;
        auto visit = [&](std::size_t j) {
          if (group[j] >= 0) return;
          const Box2& b = undecided_[j];
          if (b.s0 <= a.s1 && a.s0 <= b.s1 && b.t0 <= a.t1 && a.t0 <= b.t1) {
            group[j] = groups;
            stack.push_back(j);
          }
        };
        for (std::size_t j : big) visit(j);
        // A touching grid-sized box's lower corner lies within one grid cell of a's box.
        const double range =
            (cell_of(a.s1) - cell_of(a.s0) + 2.0) * (cell_of(a.t1) - cell_of(a.t0) + 2.0);
        if (range > static_cast<double>(undecided_.size())) {  // a big box: every box is cheaper
          for (std::size_t j = 0; j < undecided_.size(); ++j) visit(j);
          continue;
        }
        for (long long ci = cell_of(a.s0) - 1; ci <= cell_of(a.s1); ++ci)
          for (long long cj = cell_of(a.t0) - 1; cj <= cell_of(a.t1); ++cj) {
            const auto it = grid.find(key(ci, cj));
            if (it == grid.end()) continue;
            for (std::size_t j : it->second) visit(j);
          }
      }
      add_singular(0.5 * (ext.s0 + ext.s1), 0.5 * (ext.t0 + ext.t1), SingularKind::Unresolved,
                   std::max(ext.s1 - ext.s0, ext.t1 - ext.t0));
      ++groups;
    }
  }

  void developable() {
    [[maybe_unused]] RoundingGuard<Interval> guard;
    const Bernstein2<Interval> eta =
        mean_curvature_numerator(extract_bezier_patch<Interval>(s_, a_, b_));
    std::unique_ptr<Bernstein2<Exact>> eta_exact;
    const SignMap sm = sign_map(
        eta,
        [&]() -> const Bernstein2<Exact>& {
          if (!eta_exact)
            eta_exact = std::make_unique<Bernstein2<Exact>>(
                mean_curvature_numerator(extract_bezier_patch<Exact>(s_, a_, b_)));
          return *eta_exact;
        },
        sign_map_options());
    // Only the budget counters: its undecided cells are in the undecided area, and a
    // budget that left them open must be visible as such.
    out_.stats.exact_skipped += sm.stats.exact_skipped;
    out_.stats.nodes_skipped += sm.stats.nodes_skipped;
    auto label = [&](Sign eta_sign, const Poly& p, Certificate c) {
      if (eta_sign == Sign::Zero) return add_piece(p, RegionLabel::Flat, Certificate::Exact, false);
      const bool away = (eta_sign == Sign::Negative) != flip_;
      add_piece(p, RegionLabel::Developable, c, away);
    };
    for (const SignCell& c : sm.cells) {
      const Poly p = box_poly(c.box.s0, c.box.s1, c.box.t0, c.box.t1);
      if (c.sign == SignClass::Undecided) {
        add_piece(p, RegionLabel::Undecided, Certificate::Interval, false);
        continue;
      }
      label(c.sign == SignClass::Positive   ? Sign::Positive
            : c.sign == SignClass::Negative ? Sign::Negative
                                            : Sign::Zero,
            p, c.certificate);
    }
    for (const CurveStrip& st : sm.strips) {
      const StripPolygons sp = strip_polygons(st);
      label(st.below, sp.below, Certificate::Interval);
      add_piece(sp.band, RegionLabel::Undecided, Certificate::Interval, false);
      label(st.above, sp.above, Certificate::Interval);
    }
  }

  const NurbsSurface& s_;
  int si_, a_, b_;
  bool flip_;
  const RegionMapOptions& o_;
  RegionMap& out_;
  std::vector<Segment>& segs_;
  PatchCurvature pc_;
  const std::vector<TrimLoop>* trims_ = nullptr;
  /// Set for a patch the trims cross: its sign maps skip the cells outside the face.
  const TrimClipper* clipper_ = nullptr;
  double du_, dv_;
  std::vector<Box2> undecided_;
  int l_patch_ = 0;
  bool exact_ok_ = true;  ///< exact arithmetic affordable on this patch  ///< 0 unknown, +-1 the
                          ///< sign of L' on the whole patch, 2 mixed
};

/// Sign jumps of kappa across shared patch boundaries (C0/C1 knot lines inside a
/// surface, and boundaries shared by two surfaces): where the one-sided signs are
/// certainly opposite and neither vanishes, the boundary piece is a discontinuity
/// curve. Edges are matched in 3-D (end points and interior samples, same or
/// reversed direction); edges that coincide as sets but are parametrised
/// differently are not compared.
void discontinuities(const Model& model, const std::vector<PatchEdges>& pe, double eps,
                     std::vector<Segment>& segs) {
  [[maybe_unused]] RoundingGuard<Interval> guard;
  auto point = [&](std::size_t p, int e, double x) {
    const Vec2 q = pe[p].uv(e, x);
    return model.surfaces[static_cast<std::size_t>(pe[p].surface)].surface.evaluate(q.x(), q.y());
  };
  // Candidate pairs by the quantised mid point of each edge.
  std::map<std::array<long long, 3>, std::vector<std::pair<std::size_t, int>>> mids;
  auto key = [&](const Vec3& x) {
    return std::array<long long, 3>{std::llround(x.x() / (64 * eps)),
                                    std::llround(x.y() / (64 * eps)),
                                    std::llround(x.z() / (64 * eps))};
  };
  for (std::size_t p = 0; p < pe.size(); ++p)
    for (int e = 0; e < 4; ++e) mids[key(point(p, e, 0.5))].push_back({p, e});
  const double samples[] = {0.0, 0.125, 0.375, 0.5, 0.625, 0.875, 1.0};
  for (const auto& [k, list] : mids) {
    for (std::size_t i = 0; i < list.size(); ++i)
      for (std::size_t j = i + 1; j < list.size(); ++j) {
        const auto [pa, ea] = list[i];
        const auto [pb, eb] = list[j];
        if (pa == pb) continue;
        int dir = 0;  // +1 same direction, -1 reversed
        for (int d : {1, -1}) {
          bool ok = true;
          for (double x : samples)
            ok = ok && (point(pa, ea, x) - point(pb, eb, d > 0 ? x : 1 - x)).norm() <= 64 * eps;
          if (ok) dir = d;
        }
        if (dir == 0) continue;
        const Bernstein<Interval>& fa = pe[pa].kappa[static_cast<std::size_t>(ea)];
        // An edge on which one side may vanish identically is a boundary zero edge
        // (reported as such), not a jump.
        auto may_vanish = [](const Bernstein<Interval>& f) {
          for (const Interval& c : f.coefficients())
            if (c.inf() > 0 || c.sup() < 0) return false;
          return true;
        };
        if (may_vanish(fa) || may_vanish(pe[pb].kappa[static_cast<std::size_t>(eb)])) continue;
        std::vector<Interval> cb = pe[pb].kappa[static_cast<std::size_t>(eb)].coefficients();
        if (dir < 0) std::reverse(cb.begin(), cb.end());
        const Bernstein<Interval> fb(cb);
        const RootIsolation ra = isolate_roots(fa), rb = isolate_roots(fb);
        if (!ra.complete || !rb.complete) continue;
        std::vector<double> br{0.0, 1.0};
        for (const RootBracket& r : ra.roots) br.push_back(r.mid());
        for (const RootBracket& r : rb.roots) br.push_back(r.mid());
        std::sort(br.begin(), br.end());
        for (std::size_t q = 0; q + 1 < br.size(); ++q) {
          if (br[q + 1] - br[q] < 1e-9) continue;  // roots of both sides that are one root
          const double m = 0.5 * (br[q] + br[q + 1]);
          const Interval va = fa.evaluate(Interval(m)), vb = fb.evaluate(Interval(m));
          const int sa = certain_sign(va), sb = certain_sign(vb);
          if (sa == 0 || sb == 0 || sa == sb) continue;
          segs.push_back({pe[pa].surface, pe[pa].uv(ea, br[q]), pe[pa].uv(ea, br[q + 1]),
                          CurveKind::Discontinuity, 0.0});
        }
      }
  }
}

/// Whether a face's labels come from its analytic definition: every kind but a torus
/// whose tube reaches its axis (R <= r: K's denominator R + r cos b vanishes on it),
/// which stays with its B-spline's sign map.
bool analytic_basis(const ModelSurface& ms) {
  if (!ms.analytic) return false;
  const AnalyticForm& f = *ms.analytic;
  return f.kind() != AnalyticKind::Torus || f.radius() > f.minor_radius();
}

/// One Bezier patch of a face with an analytic basis, labelled from the closed form
/// of its definition instead of its rounded rational copy. K depends on v only
/// (analytic_form.h), so the patch's box is cut at the rigorous enclosures of the
/// lines where K or n vanishes (the torus's parabolic circles, the sphere's poles, the
/// cone's apex): between them gauss_sign() is certain, the enclosures themselves
/// (a few ulps wide) are undecided. Convex or concave, and a developable face's side,
/// follow from n's side (AnalyticForm::outward) and `flip`. Areas are those of the
/// B-spline copy's pieces, trims clipped, as on the other path.
void classify_analytic_patch(const ModelSurface& ms, int si, int a, int b, bool flip,
                             RegionMap& out, std::vector<Segment>& segs,
                             std::vector<PatchEdges>& edges) {
  const NurbsSurface& s = ms.surface;
  const AnalyticForm& f = *ms.analytic;
  const std::vector<double> bu = s.knots_u().breakpoints(), bv = s.knots_v().breakpoints();
  const double u0 = bu[static_cast<std::size_t>(a)], u1 = bu[static_cast<std::size_t>(a) + 1];
  const double v0 = bv[static_cast<std::size_t>(b)], v1 = bv[static_cast<std::size_t>(b) + 1];
  ++out.stats.analytic_patches;
  // n bends away from the surface (a sphere seen from outside) when it points away
  // from the axis, centre or core circle, unless flipped.
  const bool away = f.outward() != flip;
  auto label_of = [&](int k) {
    switch (k) {
      case 1:
        return away ? RegionLabel::Convex : RegionLabel::Concave;
      case -1:
        return RegionLabel::Saddle;
      case 0:
        return f.kind() == AnalyticKind::Plane ? RegionLabel::Flat : RegionLabel::Developable;
      default:
        return RegionLabel::Undecided;
    }
  };
  auto add_piece = [&](double va, double vb, RegionLabel label) {
    if (!(vb > va)) return;
    RegionPiece piece;
    piece.surface = si;
    piece.patch_u = a;
    piece.patch_v = b;
    piece.uv = {Vec2(u0, va), Vec2(u1, va), Vec2(u1, vb), Vec2(u0, vb)};
    piece.label = label;
    piece.certificate = Certificate::Analytic;
    piece.bends_away = label == RegionLabel::Developable && away;
    piece.area =
        ms.trims.empty() ? polygon_area_3d(s, piece.uv) : trimmed_piece_area(s, piece.uv, ms.trims);
    if (label == RegionLabel::Undecided) out.stats.undecided_area_param += (vb - va) / (v1 - v0);
    if (!(piece.area > 0) && !ms.trims.empty()) return;  // wholly outside the face
    RegionTotals& t = out.totals;                        // this patch's surface (map_patches)
    t.add(label, piece.area);
    if (piece.bends_away) t.developable_bends_away += piece.area;
    out.pieces.push_back(std::move(piece));
  };
  // The cuts: parabolic and singular lines meeting the patch, in increasing order.
  const std::vector<Enclosure> parabolic = f.parabolic_lines(v0, v1);
  std::vector<Enclosure> cuts = parabolic;
  const std::vector<Enclosure> singular = f.singular_lines(v0, v1);
  cuts.insert(cuts.end(), singular.begin(), singular.end());
  std::sort(cuts.begin(), cuts.end(),
            [](const Enclosure& x, const Enclosure& y) { return x.lo < y.lo; });
  double from = v0;
  for (const Enclosure& c : cuts) {
    const double lo = std::clamp(c.lo, v0, v1), hi = std::clamp(c.hi, v0, v1);
    if (lo > from) add_piece(from, lo, label_of(f.gauss_sign(from, lo)));
    add_piece(std::max(from, lo), hi, RegionLabel::Undecided);
    from = std::max(from, hi);
  }
  if (v1 > from) add_piece(from, v1, label_of(f.gauss_sign(from, v1)));
  // The lines themselves: parabolic curves (on a knot line or the face's edge:
  // boundary curves) and singular points (a pole or apex: n = 0, the line one point).
  auto on_line = [&](const Enclosure& c) { return std::clamp(0.5 * (c.lo + c.hi), v0, v1); };
  for (const Enclosure& c : parabolic) {
    const double v = on_line(c);
    const bool boundary = c.contains(v0) || c.contains(v1);
    segs.push_back({si, Vec2(u0, v), Vec2(u1, v),
                    boundary ? CurveKind::Boundary : CurveKind::Interior,
                    std::max(c.hi - v, v - c.lo)});
  }
  for (const Enclosure& c : singular) {
    SingularPoint sp;
    sp.surface = si;
    sp.uv = Vec2(0.5 * (u0 + u1), on_line(c));
    sp.xyz = s.evaluate(sp.uv.x(), sp.uv.y());
    sp.kind = SingularKind::Degenerate;
    sp.size = std::max(c.hi - c.lo, 0.0);
    out.singular_points.push_back(sp);
  }
  // K on the patch's edges, for sign jumps across faces: a constant where the closed
  // form decides the whole edge; where it does not, coefficients that may vanish (such
  // an edge is never taken for a jump).
  auto edge = [](int k) {
    const Interval c = k == 2 ? Interval(-1, 1) : Interval(k);
    return Bernstein<Interval>(std::vector<Interval>{c, c});
  };
  const Bernstein<Interval> along_v = edge(f.gauss_sign(v0, v1));
  edges.push_back({si,
                   u0,
                   u1,
                   v0,
                   v1,
                   {along_v, along_v, edge(f.gauss_sign(v0, v0)), edge(f.gauss_sign(v1, v1))}});
}

/// Joins segments that share end points (in 3-D, within eps) into polylines.
void chain(const Model& model, std::vector<Segment> segs, double eps, double chord_tol,
           RegionMap& out) {
  auto xyz = [&](int s, const Vec2& p) {
    return model.surfaces[static_cast<std::size_t>(s)].surface.evaluate(p.x(), p.y());
  };
  // Quantised keys; a point is looked up in its cell and the neighbours.
  auto key = [&](const Vec3& p) {
    return std::array<long long, 3>{static_cast<long long>(std::floor(p.x() / eps)),
                                    static_cast<long long>(std::floor(p.y() / eps)),
                                    static_cast<long long>(std::floor(p.z() / eps))};
  };
  std::vector<std::array<Vec3, 2>> ends(segs.size());
  for (std::size_t i = 0; i < segs.size(); ++i)
    ends[i] = {xyz(segs[i].surface, segs[i].a), xyz(segs[i].surface, segs[i].b)};
  // Drop duplicates (a zero edge shared by two patches is proved by both) and points.
  // Equal end points do not make a duplicate: two different curves can join the same
  // two points (the two halves of the teapot handle's end loop, K = 0 on both surfaces'
  // u = 0 edges), so the mid points must coincide too.
  std::map<std::array<long long, 6>, std::vector<std::size_t>> seen;
  std::vector<std::size_t> keep;
  auto mid = [&](std::size_t i) { return xyz(segs[i].surface, 0.5 * (segs[i].a + segs[i].b)); };
  for (std::size_t i = 0; i < segs.size(); ++i) {
    if ((ends[i][0] - ends[i][1]).norm() <= eps) continue;
    auto k0 = key(ends[i][0]), k1 = key(ends[i][1]);
    if (k1 < k0) std::swap(k0, k1);
    const std::array<long long, 6> k{k0[0], k0[1], k0[2], k1[0], k1[1], k1[2]};
    std::vector<std::size_t>& same_ends = seen[k];
    const Vec3 m = mid(i);
    bool duplicate = false;
    for (std::size_t j : same_ends) duplicate = duplicate || (mid(j) - m).norm() <= eps;
    if (duplicate) continue;
    same_ends.push_back(i);
    keep.push_back(i);
  }
  std::map<std::array<long long, 3>, std::vector<std::pair<std::size_t, int>>> grid;
  for (std::size_t i : keep)
    for (int e = 0; e < 2; ++e) grid[key(ends[i][e])].push_back({i, e});
  auto neighbours = [&](const Vec3& p, std::size_t self) {
    std::vector<std::pair<std::size_t, int>> r;
    const auto k = key(p);
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it == grid.end()) continue;
          for (const auto& q : it->second)
            if (q.first != self && (ends[q.first][q.second] - p).norm() <= eps) r.push_back(q);
        }
    return r;
  };
  std::vector<bool> used(segs.size(), false);
  auto walk = [&](std::size_t start, int from_end) {
    ParabolicCurve c;
    c.kind = segs[start].kind;
    std::size_t cur = start;
    int entry = from_end;  // the end we entered the segment through
    auto push = [&](int s, const Vec2& p, const Vec3& x) {
      c.surface.push_back(s);
      c.uv.push_back(p);
      c.xyz.push_back(x);
    };
    push(segs[cur].surface, entry == 0 ? segs[cur].a : segs[cur].b, ends[cur][entry]);
    while (true) {
      used[cur] = true;
      const int exit = 1 - entry;
      const Segment& sg = segs[cur];
      c.band = std::max(c.band, sg.band);
      // Refine the xyz image of the uv segment to the chord tolerance.
      const Vec2 pa = entry == 0 ? sg.a : sg.b, pb = entry == 0 ? sg.b : sg.a;
      std::vector<Vec2> mids;
      std::function<void(const Vec2&, const Vec2&, const Vec3&, const Vec3&, int)> refine =
          [&](const Vec2& p, const Vec2& q, const Vec3& xp, const Vec3& xq, int depth) {
            const Vec2 m = 0.5 * (p + q);
            const Vec3 xm = xyz(sg.surface, m);
            if (depth < 12 && (xm - 0.5 * (xp + xq)).norm() > chord_tol) {
              refine(p, m, xp, xm, depth + 1);
              push(sg.surface, m, xm);
              refine(m, q, xm, xq, depth + 1);
            }
          };
      refine(pa, pb, ends[cur][entry], ends[cur][exit], 0);
      push(sg.surface, pb, ends[cur][exit]);
      // Continue through an unused segment touching the exit end; at a junction
      // (several continuations: curves meeting at a patch corner, or a curve within
      // rounding of a discontinuity edge) prefer the same kind, then the straightest.
      std::vector<std::pair<std::size_t, int>> next;
      // Chains keep one kind: a parabolic curve that ends on a sign jump stays open.
      for (const auto& q : neighbours(ends[cur][exit], cur))
        if (!used[q.first] && segs[q.first].kind == sg.kind) next.push_back(q);
      if (next.empty()) break;
      const Vec3 dir = (ends[cur][exit] - ends[cur][entry]).normalized();
      std::size_t best = 0;
      double best_score = -1e300;
      for (std::size_t k = 0; k < next.size(); ++k) {
        const auto [ns, ne] = next[k];
        const Vec3 d = (ends[ns][1 - ne] - ends[ns][ne]).normalized();
        const double score = (segs[ns].kind == sg.kind ? 10.0 : 0.0) + dir.dot(d);
        if (score > best_score) best_score = score, best = k;
      }
      cur = next[best].first;
      entry = next[best].second;
    }
    c.closed = c.xyz.size() > 2 && (c.xyz.front() - c.xyz.back()).norm() <= eps;
    for (std::size_t i = 1; i < c.xyz.size(); ++i) c.length += (c.xyz[i] - c.xyz[i - 1]).norm();
    out.curves.push_back(std::move(c));
  };
  // Open chains first: start at ends with no neighbour (or a junction).
  for (std::size_t i : keep)
    for (int e = 0; e < 2; ++e) {
      if (used[i]) break;
      std::size_t same = 0;
      for (const auto& q : neighbours(ends[i][e], i)) same += segs[q.first].kind == segs[i].kind;
      if (same != 1) walk(i, e);
    }
  for (std::size_t i : keep)
    if (!used[i]) walk(i, 0);
}

}  // namespace

namespace {

void check_region_map_options(const RegionMapOptions& options) {
  if (!(options.tolerance >= 1e-9 && options.tolerance <= 0.1))
    throw ArgumentError("region map: tolerance must be in [1e-9, 0.1]");
  if (!(options.chord_tolerance > 0 && options.chord_tolerance < 1))
    throw ArgumentError("region map: chord tolerance must be in (0, 1)");
  if (std::isnan(options.exact_budget))
    throw ArgumentError("region map: exact budget must be a number");
  if (options.max_nodes < 0) throw ArgumentError("region map: max_nodes must be >= 0");
}

// Every Bezier patch mapped, one job per patch on all cores; each fills its own map,
// segments and edges, merged afterwards in patch order into `out`, `segs` and `edges`
// (the result does not depend on the threads).
void map_patches(const Model& model, const RegionMapOptions& options, RegionMap& out,
                 std::vector<Segment>& segs, std::vector<PatchEdges>& edges) {
  out.per_surface.resize(model.surfaces.size());
  struct Job {
    int si, a, b;
    std::shared_ptr<const NurbsSurface> s;
  };
  std::vector<Job> jobs;
  out.basis.resize(model.surfaces.size());
  // Trimmed faces: a patch wholly outside the face is not mapped at all, one wholly
  // inside is mapped without the trims, one the trims cross maps only its cells that
  // meet the face (built once here, read by all threads).
  std::vector<std::unique_ptr<TrimClipper>> clippers(model.surfaces.size());
  std::vector<std::pair<std::vector<double>, std::vector<double>>> breaks(model.surfaces.size());
  for (std::size_t si = 0; si < model.surfaces.size(); ++si) {
    const ModelSurface& ms = model.surfaces[si];
    if (!ms.trims.empty()) {
      clippers[si] = std::make_unique<TrimClipper>(ms);
      breaks[si] = {ms.surface.knots_u().breakpoints(), ms.surface.knots_v().breakpoints()};
    }
    if (analytic_basis(ms)) {
      out.basis[si] = ms.analytic->kind();
      ++out.stats.analytic_surfaces;
    }
    const auto sp = std::make_shared<const NurbsSurface>(ms.surface);
    for (int a = 0; a < ms.surface.knots_u().span_count(); ++a)
      for (int b = 0; b < ms.surface.knots_v().span_count(); ++b)
        jobs.push_back({static_cast<int>(si), a, b, sp});
  }
  struct Part {
    RegionMap map;  ///< the patch's pieces, points, stats; map.totals: its share of its surface
    std::vector<Segment> segs;
    std::vector<PatchEdges> edges;
  };
  std::vector<Part> parts(jobs.size());
  ProgressCounter progress(options.progress, "region map", static_cast<long>(jobs.size()));
  parallel_for(jobs.size(), options.threads, [&](unsigned, std::size_t k) {
    const ProgressStep done(progress);
    const Job& j = jobs[k];
    const ModelSurface& ms = model.surfaces[static_cast<std::size_t>(j.si)];
    Part& p = parts[k];
    const TrimClipper* clipper = clippers[static_cast<std::size_t>(j.si)].get();
    TrimClipper::Side side = TrimClipper::Side::inside;
    if (clipper) {
      const std::vector<double>& bu = breaks[static_cast<std::size_t>(j.si)].first;
      const std::vector<double>& bv = breaks[static_cast<std::size_t>(j.si)].second;
      const std::size_t a = static_cast<std::size_t>(j.a), b = static_cast<std::size_t>(j.b);
      side = clipper->side(Vec2(bu[a], bv[b]), Vec2(bu[a + 1], bv[b + 1]));
      if (side == TrimClipper::Side::outside) {
        ++p.map.stats.patches_outside;
        return;
      }
    }
    if (out.basis[static_cast<std::size_t>(j.si)])
      return classify_analytic_patch(ms, j.si, j.a, j.b, ms.flip_normal != options.flip_normals,
                                     p.map, p.segs, p.edges);
    const bool crossed = side == TrimClipper::Side::crossed;
    PatchWork(j.s, j.si, j.a, j.b, ms.flip_normal != options.flip_normals, options, p.map, p.segs,
              p.edges, crossed ? &ms.trims : nullptr, crossed ? clipper : nullptr)
        .run();
  });
  for (std::size_t k = 0; k < parts.size(); ++k) {
    Part& p = parts[k];
    const std::size_t si = static_cast<std::size_t>(jobs[k].si);
    out.per_surface[si] += p.map.totals;
    out.stats += p.map.stats;
    for (RegionPiece& x : p.map.pieces) out.pieces.push_back(std::move(x));
    for (SingularPoint& x : p.map.singular_points) out.singular_points.push_back(std::move(x));
    for (Segment& x : p.segs) segs.push_back(std::move(x));
    for (PatchEdges& x : p.edges) edges.push_back(std::move(x));
    p = Part{};
  }
  for (const RegionTotals& t : out.per_surface) out.totals += t;
}

// One singular point per place: a collapsed edge shared by several patches (the
// teapot lid's apex) is reported once.
void merge_singular_points(std::vector<SingularPoint>& points, double eps) {
  std::vector<SingularPoint> unique;
  for (const SingularPoint& p : points) {
    bool seen = false;
    for (const SingularPoint& q : unique)
      seen = seen || (q.kind == p.kind && (q.xyz - p.xyz).norm() <= eps);
    if (!seen) unique.push_back(p);
  }
  points = std::move(unique);
}

// Trimmed faces: curves and points count only inside the face. A segment crossing a
// trim loop keeps its inside part, the crossing bisected to 2^-40 of the segment.
void clip_to_trims(const Model& model, std::vector<Segment>& segs,
                   std::vector<SingularPoint>& points) {
  std::vector<Segment> kept;
  for (const Segment& g : segs) {
    const ModelSurface& ms = model.surfaces[static_cast<std::size_t>(g.surface)];
    if (ms.trims.empty()) {
      kept.push_back(g);
      continue;
    }
    // Samples along the segment (a cell-long segment may cross a small face twice),
    // runs of inside samples kept with their ends bisected to the loop.
    constexpr int kSamples = 64;
    auto at = [&](double f) { return Vec2(g.a + f * (g.b - g.a)); };
    auto inside = [&](double f) { return inside_trims(ms, at(f)); };
    auto crossing = [&](double fin, double fout) {
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (fin + fout);
        (inside(mid) ? fin : fout) = mid;
      }
      return fin;
    };
    int k = 0;
    std::vector<bool> in(kSamples + 1);
    for (int i = 0; i <= kSamples; ++i)
      in[static_cast<std::size_t>(i)] = inside(static_cast<double>(i) / kSamples);
    while (k <= kSamples) {
      if (!in[static_cast<std::size_t>(k)]) {
        ++k;
        continue;
      }
      int e = k;
      while (e + 1 <= kSamples && in[static_cast<std::size_t>(e + 1)]) ++e;
      const double f0 = k == 0 ? 0.0
                               : crossing(static_cast<double>(k) / kSamples,
                                          static_cast<double>(k - 1) / kSamples);
      const double f1 = e == kSamples ? 1.0
                                      : crossing(static_cast<double>(e) / kSamples,
                                                 static_cast<double>(e + 1) / kSamples);
      Segment h = g;
      h.a = at(f0);
      h.b = at(f1);
      if (f0 == 0) h.a = g.a;
      if (f1 == 1) h.b = g.b;
      if ((h.b - h.a).norm() > 0) kept.push_back(h);
      k = e + 1;
    }
  }
  segs = std::move(kept);
  std::vector<SingularPoint> inside;
  for (const SingularPoint& p : points) {
    const ModelSurface& ms = model.surfaces[static_cast<std::size_t>(p.surface)];
    if (ms.trims.empty() || inside_trims(ms, p.uv)) inside.push_back(p);
  }
  points = std::move(inside);
}

// A curve ending in an unresolved singular point passes through undecided cells: its
// topology is not certified.
void mark_uncertified_ends(RegionMap& out, double diag) {
  for (ParabolicCurve& c : out.curves)
    for (const SingularPoint& sp : out.singular_points)
      if (sp.kind == SingularKind::Unresolved && !c.closed)
        for (const Vec3& e : {c.xyz.front(), c.xyz.back()})
          if ((e - sp.xyz).norm() <= 2 * sp.size * diag + 1e-9 * diag) c.topology_certified = false;
}

}  // namespace

RegionMap compute_region_map(const Model& model, const RegionMapOptions& options) {
  check_region_map_options(options);
  const auto t0 = std::chrono::steady_clock::now();
  RegionMap out;
  std::vector<Segment> segs;
  std::vector<PatchEdges> edges;
  map_patches(model, options, out, segs, edges);
  const double diag = model.surfaces.empty() ? 1.0 : model.control_box().diagonal();
  merge_singular_points(out.singular_points, 1e-9 * diag);
  discontinuities(model, edges, 1e-9 * diag, segs);
  clip_to_trims(model, segs, out.singular_points);
  chain(model, std::move(segs), 1e-9 * diag, options.chord_tolerance * diag, out);
  mark_uncertified_ends(out, diag);
  out.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace regionmill
