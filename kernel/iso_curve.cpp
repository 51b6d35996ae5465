#include <regionmill/kernel/iso_curve.h>

#include <algorithm>
#include <cmath>
#include <limits>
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
  // A = w S differentiated: S_s = (A_s - w_s S) / w, S_ss = (A_ss - 2 w_s S_s - w_ss S) / w, ...
  const I3 S = rational ? divide(A, w) : A;
  for (std::size_t c = 0; c < 3; ++c) out.position[c] = S[c] + Interval(p[c]);
  I3 Ss = As, St = At, Sss = Ass, Sst = Ast, Stt = Att;
  if (rational) {
    Ss = divide(sub(As, scale(S, ws)), w);
    St = divide(sub(At, scale(S, wt)), w);
    Sss = divide(sub(sub(Ass, scale(Ss, Interval(2) * ws)), scale(S, wss)), w);
    Sst = divide(sub(sub(sub(Ast, scale(Ss, wt)), scale(St, ws)), scale(S, wst)), w);
    Stt = divide(sub(sub(Att, scale(St, Interval(2) * wt)), scale(S, wtt)), w);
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
  const Interval kmax = -H + CGAL::sqrt(disc);
  out.bend_away_max = kmax.sup();
  // Across curves running along s: the direction w = -F S_s + E S_t (perpendicular to
  // S_s), I(w) = E n2, II(w) = (L F^2 - 2 M F E + N E^2) / |n| (L, M, N against the
  // unnormalised n); along t symmetrically with w = G S_s - F S_t. Bend-away is -II / I.
  const Interval across_s = -(L * F * F - Interval(2) * M * F * E + N * E * E) / (nn * E * n2);
  const Interval across_t = -(L * G * G - Interval(2) * M * F * G + N * F * F) / (nn * G * n2);
  out.bend_away_across = {
      E.inf() > 0 ? std::min(across_s.sup(), out.bend_away_max) : out.bend_away_max,
      G.inf() > 0 ? std::min(across_t.sup(), out.bend_away_max) : out.bend_away_max};
  out.certainly_convex = K.inf() > 0 && L.sup() < 0;
  out.possibly_convex = K.sup() > 0 && L.inf() < 0;
  return out;
}

}  // namespace regionmill
