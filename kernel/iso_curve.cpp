#include <regionmill/kernel/iso_curve.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include <regionmill/kernel/bezier_patch.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/number_text.h>

namespace regionmill {
namespace {

Interval hull(const Bernstein2<Interval>& f) {
  const auto [lo, hi] = f.coefficient_range();
  return Interval(lo.inf(), hi.sup());
}

using I3 = std::array<Interval, 3>;
I3 sub(const I3& a, const I3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
I3 scale(const I3& a, const Interval& s) {
  return {a[0] * s, a[1] * s, a[2] * s};
}
I3 divide(const I3& a, const Interval& s) {
  return {a[0] / s, a[1] / s, a[2] / s};
}

/// The bend-away curvatures of box_bounds() at one point, in doubles: the largest
/// principal one and the normal ones across curves along s and along t. Nothing where
/// the normal vanishes.
std::optional<std::array<double, 3>> point_bend_away(const SurfaceDerivatives& d, bool flip) {
  const Vec3 n = d.su.cross(d.sv);
  const double n2 = n.squaredNorm(), nn = std::sqrt(n2);
  const double E = d.su.squaredNorm(), F = d.su.dot(d.sv), G = d.sv.squaredNorm();
  if (!(n2 > 0) || !(E > 0) || !(G > 0) || !std::isfinite(n2)) return std::nullopt;
  const double sign = flip ? -1.0 : 1.0;
  const double L = sign * d.suu.dot(n), M = sign * d.suv.dot(n), N = sign * d.svv.dot(n);
  const double K = (L * N - M * M) / (n2 * n2);
  const double H = (L * G - 2 * M * F + N * E) / (2 * n2 * nn);
  return std::array<double, 3>{-H + std::sqrt(std::max(0.0, H * H - K)),
                               -(L * F * F - 2 * M * F * E + N * E * E) / (nn * E * n2),
                               -(L * G * G - 2 * M * F * G + N * F * F) / (nn * G * n2)};
}

/// a and b over the union of their boxes.
BoxBounds join(const BoxBounds& a, const BoxBounds& b) {
  BoxBounds out;
  out.bend_away_max = std::max(a.bend_away_max, b.bend_away_max);
  for (std::size_t q = 0; q < 2; ++q)
    out.bend_away_across[q] = std::max(a.bend_away_across[q], b.bend_away_across[q]);
  out.certainly_convex = a.certainly_convex && b.certainly_convex;
  out.possibly_convex = a.possibly_convex || b.possibly_convex;
  for (std::size_t q = 0; q < 3; ++q)
    out.position[q] = Interval(std::min(a.position[q].inf(), b.position[q].inf()),
                               std::max(a.position[q].sup(), b.position[q].sup()));
  return out;
}

/// Two bounds of the same box: each figure the tighter of the two.
BoxBounds tighter(BoxBounds a, const BoxBounds& b) {
  a.bend_away_max = std::min(a.bend_away_max, b.bend_away_max);
  for (std::size_t q = 0; q < 2; ++q)
    a.bend_away_across[q] = std::min(a.bend_away_across[q], b.bend_away_across[q]);
  a.certainly_convex = a.certainly_convex || b.certainly_convex;
  a.possibly_convex = a.possibly_convex && b.possibly_convex;
  for (std::size_t q = 0; q < 3; ++q)
    a.position[q] = Interval(std::max(a.position[q].inf(), b.position[q].inf()),
                             std::min(a.position[q].sup(), b.position[q].sup()));
  return a;
}

}  // namespace

Interval local_parameter(double x, double lo, double hi) {
  [[maybe_unused]] RoundingGuard<Interval> guard;
  Interval t = (Interval(x) - lo) / (Interval(hi) - lo);
  const double a = std::max(0.0, t.inf()), b = std::min(1.0, t.sup());
  return a <= b ? Interval(a, b) : Interval(b < 0.5 ? 0.0 : 1.0);
}

SurfaceBernstein::SurfaceBernstein(std::shared_ptr<const NurbsSurface> surface)
    : surface_(std::move(surface)),
      bu_(surface_->knots_u().breakpoints()),
      bv_(surface_->knots_v().breakpoints()) {
  const int nu = spans(Direction::U), nv = spans(Direction::V);
  const int p = surface_->degree_u(), q = surface_->degree_v();
  patches_.reserve(static_cast<std::size_t>(nu * nv));
  for (int a = 0; a < nu; ++a)
    for (int b = 0; b < nv; ++b) {
      const BezierPatch<Interval> bp = extract_bezier_patch<Interval>(*surface_, a, b);
      std::array<Bernstein2<Interval>, 4> comps;
      for (int k = 0; k < 4; ++k) {
        std::vector<Interval> c(bp.hw.size());
        for (std::size_t i = 0; i < c.size(); ++i) c[i] = bp.hw[i][static_cast<std::size_t>(k)];
        comps[static_cast<std::size_t>(k)] = Bernstein2<Interval>(p, q, std::move(c));
      }
      patches_.push_back(std::move(comps));
    }
}

int SurfaceBernstein::span_of(Direction direction, double x) const {
  const std::vector<double>& b = breaks(direction);
  const auto it = std::upper_bound(b.begin(), b.end(), x);
  const int k = static_cast<int>(it - b.begin()) - 1;
  return std::clamp(k, 0, static_cast<int>(b.size()) - 2);
}

const std::array<Bernstein2<Interval>, 4>& SurfaceBernstein::patch(int a, int b) const {
  return patches_[static_cast<std::size_t>(a * spans(Direction::V) + b)];
}

HomogeneousCurve SurfaceBernstein::iso_span(Direction direction, double iso, int span) const {
  const Direction other = opposite(direction);
  const std::vector<double>& ob = breaks(other);
  if (!(iso >= ob.front() && iso <= ob.back()))
    throw ArgumentError("iso_span: iso " + format_double(iso) + " is not in [" +
                        format_double(ob.front()) + ", " + format_double(ob.back()) + "]");
  if (span < 0 || span >= spans(direction))
    throw ArgumentError("iso_span: span " + std::to_string(span) + " is not in [0, " +
                        std::to_string(spans(direction)) + ")");
  const int k = span_of(other, iso);
  const std::vector<double>& b = breaks(other);
  const Interval t =
      local_parameter(iso, b[static_cast<std::size_t>(k)], b[static_cast<std::size_t>(k + 1)]);
  const auto& comps = direction == Direction::U ? patch(span, k) : patch(k, span);
  HomogeneousCurve out;
  for (std::size_t c = 0; c < 4; ++c)
    out[c] = direction == Direction::U ? comps[c].at_v(t) : comps[c].at_u(t);
  return out;
}

BoxBounds SurfaceBernstein::box_bounds(int a, int b, double s0, double s1, double t0, double t1,
                                       bool flip_normal) const {
  return bounds(a, b, s0, s1, t0, t1, flip_normal, false);
}

BoxBounds SurfaceBernstein::bounds(int a, int b, double s0, double s1, double t0, double t1,
                                   bool flip_normal, bool numerators) const {
  if (a < 0 || a >= spans(Direction::U) || b < 0 || b >= spans(Direction::V))
    throw ArgumentError("box_bounds: no patch (" + std::to_string(a) + ", " + std::to_string(b) +
                        ")");
  if (!(0 <= s0 && s0 < s1 && s1 <= 1 && 0 <= t0 && t0 < t1 && t1 <= 1))
    throw ArgumentError("box_bounds: [" + format_double(s0) + ", " + format_double(s1) + "] x [" +
                        format_double(t0) + ", " + format_double(t1) +
                        "] is not a box of [0, 1]^2");
  [[maybe_unused]] RoundingGuard<Interval> guard;
  const auto& comps = patch(a, b);
  std::array<Bernstein2<Interval>, 4> f;
  for (std::size_t c = 0; c < 4; ++c)
    f[c] = comps[c].restrict(Interval(s0), Interval(s1), Interval(t0), Interval(t1));
  const bool rational = surface_->rational();
  // Curvature does not change under translation, but the quotient rule's intervals do:
  // their widths grow with |S| (the terms w_s S), and a box far from the origin compared
  // with its size (a part placed 2e4 away, boxes 60 wide) gets bounds too wide to use.
  // The box is moved to its corner S(0, 0) first (A - p w, in intervals: exact enclosure).
  std::array<double, 3> p{0, 0, 0};
  if (rational) {
    const double w00 = f[3](0, 0).inf();
    for (std::size_t c = 0; c < 3; ++c) {
      p[c] = w00 > 0 ? f[c](0, 0).inf() / w00 : 0.0;
      if (!std::isfinite(p[c])) p[c] = 0;
      f[c] = f[c] - Interval(p[c]) * f[3];
    }
  }
  // Homogeneous values and derivatives over the box (local parameters of the sub-box:
  // curvature is geometric, so the parametrisation's scale does not matter).
  I3 A, As, At, Ass, Ast, Att;
  Interval w(1), ws(0), wt(0), wss(0), wst(0), wtt(0);
  for (std::size_t c = 0; c < 4; ++c) {
    const Bernstein2<Interval> fs = f[c].derivative_u(), ft = f[c].derivative_v();
    const Interval v0 = hull(f[c]), vs = hull(fs), vt = hull(ft), vss = hull(fs.derivative_u()),
                   vst = hull(fs.derivative_v()), vtt = hull(ft.derivative_v());
    if (c < 3) {
      A[c] = v0, As[c] = vs, At[c] = vt, Ass[c] = vss, Ast[c] = vst, Att[c] = vtt;
    } else {
      w = v0, ws = vs, wt = vt, wss = vss, wst = vst, wtt = vtt;
    }
  }
  BoxBounds out;
  const I3 S = rational ? divide(A, w) : A;
  for (std::size_t c = 0; c < 3; ++c) out.position[c] = S[c] + Interval(p[c]);
  I3 Ss = As, St = At, Sss = Ass, Sst = Ast, Stt = Att;
  Interval unscale(1);
  if (rational && !numerators) {
    // A = w S differentiated: S_s = (A_s - w_s S) / w, S_ss = (A_ss - 2 w_s S_s - w_ss S) / w.
    Ss = divide(sub(As, scale(S, ws)), w);
    St = divide(sub(At, scale(S, wt)), w);
    Sss = divide(sub(sub(Ass, scale(Ss, Interval(2) * ws)), scale(S, wss)), w);
    Sst = divide(sub(sub(sub(Ast, scale(Ss, wt)), scale(St, ws)), scale(S, wst)), w);
    Stt = divide(sub(sub(Att, scale(St, Interval(2) * wt)), scale(S, wtt)), w);
  } else if (rational) {
    // The curvatures below come out divided by w (K by w^2) when the rational derivatives
    // are replaced by their numerators: S_s = N_s / w^2 with N_s = A_s w - A w_s, S_ss =
    // N_ss / w^3 with N_ss = N_s,s w - 2 w_s N_s, and so on (n = N_s x N_t / w^4, L =
    // N_ss . (N_s x N_t) / w^7, ...). The numerators are polynomials: their Bernstein
    // hulls are tight, where the quotient rule's A_s - w_s S cancels and its intervals do
    // not (a thin tube's bounds were 100 times its curvature, or infinite). Several times
    // dearer: refined_box_bounds() asks for them where the quotient rule is loose.
    const Bernstein2<Interval>& W = f[3];
    const Bernstein2<Interval> Ws = W.derivative_u(), Wt = W.derivative_v();
    const Bernstein2<Interval> two_ws = Interval(2) * Ws, two_wt = Interval(2) * Wt;
    for (std::size_t c = 0; c < 3; ++c) {
      const Bernstein2<Interval>& X = f[c];
      const Bernstein2<Interval> Ns = X.derivative_u() * W - X * Ws;
      const Bernstein2<Interval> Nt = X.derivative_v() * W - X * Wt;
      Ss[c] = hull(Ns);
      St[c] = hull(Nt);
      Sss[c] = hull(Ns.derivative_u() * W - two_ws * Ns);
      Sst[c] = hull(Ns.derivative_v() * W - two_wt * Ns);
      Stt[c] = hull(Nt.derivative_v() * W - two_wt * Nt);
    }
    unscale = w;
  }
  const I3 n = cross(Ss, St);
  const Interval sign = Interval(flip_normal ? -1.0 : 1.0);
  const Interval L = sign * dot(Sss, n), M = sign * dot(Sst, n), N = sign * dot(Stt, n);
  const Interval E = dot(Ss, Ss), F = dot(Ss, St), G = dot(St, St);
  const Interval n2 = dot(n, n);
  if (!(n2.inf() > 0)) {
    out.bend_away_max = std::numeric_limits<double>::infinity();
    out.bend_away_across = {out.bend_away_max, out.bend_away_max};
    return out;
  }
  const Interval nn = CGAL::sqrt(n2);
  const Interval K = (L * N - M * M) / (n2 * n2);
  // Mean curvature with the normal's sign convention: H < 0 bends away (sphere, outward n).
  const Interval H = (L * G - Interval(2) * M * F + N * E) / (Interval(2) * n2 * nn);
  Interval disc = H * H - K;
  if (disc.sup() < 0) disc = Interval(0);
  disc = Interval(std::max(0.0, disc.inf()), disc.sup());
  // Bend-away curvatures are -k1, -k2; the larger is -H + sqrt(H^2 - K).
  const Interval kmax = unscale * (-H + CGAL::sqrt(disc));
  out.bend_away_max = kmax.sup();
  // Across curves running along s: the direction w = -F S_s + E S_t (perpendicular to
  // S_s), I(w) = E n2, II(w) = (L F^2 - 2 M F E + N E^2) / |n| (L, M, N against the
  // unnormalised n); along t symmetrically with w = G S_s - F S_t. Bend-away is -II / I.
  const Interval across_s =
      -unscale * (L * F * F - Interval(2) * M * F * E + N * E * E) / (nn * E * n2);
  const Interval across_t =
      -unscale * (L * G * G - Interval(2) * M * F * G + N * F * F) / (nn * G * n2);
  out.bend_away_across = {
      E.inf() > 0 ? std::min(across_s.sup(), out.bend_away_max) : out.bend_away_max,
      G.inf() > 0 ? std::min(across_t.sup(), out.bend_away_max) : out.bend_away_max};
  out.certainly_convex = K.inf() > 0 && L.sup() < 0;
  out.possibly_convex = K.sup() > 0 && L.inf() < 0;
  return out;
}

BoxBounds SurfaceBernstein::refined_box_bounds(int a, int b, double s0, double s1, double t0,
                                               double t1, bool flip_normal, double slack,
                                               int depth) const {
  if (!(slack >= 0) || depth < 0 || depth > 8)
    throw ArgumentError("refined_box_bounds: slack must be >= 0 and depth in [0, 8] (they are " +
                        format_double(slack) + ", " + std::to_string(depth) + ")");
  BoxBounds whole = box_bounds(a, b, s0, s1, t0, t1, flip_normal);
  // The numerators' products cost (m + 1)^2 (n + 1)^2 per box: worth it up to bicubic
  // patches; above, splitting is cheaper.
  const int m = surface_->degree_u(), n = surface_->degree_v();
  const bool numerators = surface_->rational() && (m + 1) * (n + 1) <= 16;
  if (depth == 0 && !numerators) return whole;  // nothing to tighten with
  // The curvatures at the box's centre (global parameters of the local centre).
  const double u =
      bu_[static_cast<std::size_t>(a)] +
      0.5 * (s0 + s1) * (bu_[static_cast<std::size_t>(a + 1)] - bu_[static_cast<std::size_t>(a)]);
  const double v =
      bv_[static_cast<std::size_t>(b)] +
      0.5 * (t0 + t1) * (bv_[static_cast<std::size_t>(b + 1)] - bv_[static_cast<std::size_t>(b)]);
  const std::optional<std::array<double, 3>> at =
      point_bend_away(surface_->derivatives(std::clamp(u, bu_.front(), bu_.back()),
                                            std::clamp(v, bv_.front(), bv_.back())),
                      flip_normal);
  auto loose = [&](const BoxBounds& x) {
    const std::array<double, 3> bound{x.bend_away_max, x.bend_away_across[0],
                                      x.bend_away_across[1]};
    // Below 0 (the surface bends towards that side) every bound is as good: a tool's
    // step-over only grows with the curvature bending away.
    bool l = !at;
    for (std::size_t q = 0; q < 3 && !l; ++q)
      l = !(std::max(bound[q], 0.0) <= 1.5 * std::max((*at)[q], 0.0) + slack);
    return l;
  };
  if (!loose(whole)) return whole;
  if (numerators) {
    whole = tighter(whole, bounds(a, b, s0, s1, t0, t1, flip_normal, true));
    if (!loose(whole)) return whole;
  }
  // Still no bound at all: n may vanish in the box (a pole, a collapsed edge). One split
  // tells the box beside it from the box at it; splitting that one again cannot help.
  if (!std::isfinite(whole.bend_away_max)) depth = std::min(depth, 1);
  if (depth == 0) return whole;
  const double sm = 0.5 * (s0 + s1), tm = 0.5 * (t0 + t1);
  if (!(s0 < sm && sm < s1 && t0 < tm && tm < t1)) return whole;
  BoxBounds out = refined_box_bounds(a, b, s0, sm, t0, tm, flip_normal, slack, depth - 1);
  out = join(out, refined_box_bounds(a, b, sm, s1, t0, tm, flip_normal, slack, depth - 1));
  out = join(out, refined_box_bounds(a, b, s0, sm, tm, t1, flip_normal, slack, depth - 1));
  out = join(out, refined_box_bounds(a, b, sm, s1, tm, t1, flip_normal, slack, depth - 1));
  // The pieces bound the box, and so does the whole.
  return tighter(out, whole);
}

}  // namespace regionmill
