#include <regionmill/gouge/parabolic_proximity.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <regionmill/kernel/distance.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/number_text.h>

namespace regionmill {
namespace {

struct Box {
  Vec3 lo, hi;
};

// Box of the curve piece: the projected control points X_i / w_i (convex hull property,
// weights > 0), from interval coefficients.
Box hull_box(const HomogeneousCurve& c) {
  [[maybe_unused]] RoundingGuard<Interval> guard;
  Box b{Vec3::Constant(HUGE_VAL), Vec3::Constant(-HUGE_VAL)};
  const int n = c[3].degree();
  for (int i = 0; i <= n; ++i)
    for (int k = 0; k < 3; ++k) {
      const Interval x = c[static_cast<std::size_t>(k)][i] / c[3][i];
      b.lo[k] = std::min(b.lo[k], x.inf());
      b.hi[k] = std::max(b.hi[k], x.sup());
    }
  return b;
}

// Q(s, w) = sum_k (X_k(s) - w_c(s) R_k(w))^2 - r^2 w_c(s)^2, degree (2n, 2).
Bernstein2<Interval> gouge_polynomial(const HomogeneousCurve& c, const std::array<Vec3, 2>& seg,
                                      double r) {
  [[maybe_unused]] RoundingGuard<Interval> guard;
  const int n = c[3].degree();
  Bernstein2<Interval> q;
  bool first = true;
  for (int k = 0; k < 3; ++k) {
    std::vector<Interval> y(static_cast<std::size_t>((n + 1) * 2));
    for (int i = 0; i <= n; ++i) {
      y[static_cast<std::size_t>(2 * i)] = c[static_cast<std::size_t>(k)][i] - c[3][i] * seg[0][k];
      y[static_cast<std::size_t>(2 * i + 1)] =
          c[static_cast<std::size_t>(k)][i] - c[3][i] * seg[1][k];
    }
    const Bernstein2<Interval> yk(n, 1, std::move(y));
    const Bernstein2<Interval> sq = yk * yk;
    q = first ? sq : q + sq;
    first = false;
  }
  std::vector<Interval> w(static_cast<std::size_t>(n + 1));
  for (int i = 0; i <= n; ++i) w[static_cast<std::size_t>(i)] = c[3][i];
  const Bernstein2<Interval> wc(n, 0, std::move(w));
  const Interval r2 = Interval(r) * Interval(r);
  return q - r2 * (wc * wc);
}

struct Solver {
  double t_lo, t_hi, r;
  const std::vector<std::array<Vec3, 2>>* segments;
  ProximityOptions options;
  ProximityResult out;

  void add_near(double lo, double hi) {
    if (!out.near.empty() && out.near.back().hi >= lo)
      out.near.back().hi = std::max(out.near.back().hi, hi);
    else
      out.near.push_back({lo, hi});
  }

  // The piece on global [lo, hi]; `curve` is already restricted to it.
  void run(const HomogeneousCurve& curve, double lo, double hi, std::vector<int> cand) {
    ++out.boxes;
    const Box box = hull_box(curve);
    // Every point of the piece lies in the box, so within e of the midpoint m: the
    // distance to a segment is d(m) +- e. Rounding of m and d is covered by `pad`.
    Vec3 m;
    {
      [[maybe_unused]] RoundingGuard<Interval> guard;
      const Interval h(0.5);
      const Interval w = curve[3].evaluate(h);
      for (int k = 0; k < 3; ++k)
        m[k] = CGAL::to_double(curve[static_cast<std::size_t>(k)].evaluate(h) / w);
    }
    double e = 0;
    for (int k = 0; k < 3; ++k) {
      const double a = std::max(std::abs(box.lo[k] - m[k]), std::abs(box.hi[k] - m[k]));
      e += a * a;
    }
    e = std::sqrt(e) * (1 + 1e-12);
    const double pad = 1e-12 * (r + m.norm());
    std::vector<int> keep;
    for (int k : cand) {
      const auto& seg = (*segments)[static_cast<std::size_t>(k)];
      const double t = nearest_segment_parameter(m, seg[0], seg[1]);
      const double dm = (m - (seg[0] + t * (seg[1] - seg[0]))).norm();
      if (dm - e - pad >= r) continue;  // clear on the whole piece
      if (dm + e + pad < r) {           // the whole piece within r of one segment point
        add_near(lo, hi);
        return;
      }
      // Small pieces: the Bernstein coefficients of Q decide what the distance
      // bounds cannot (a convex-hull bound of the exact squared distance).
      if (e < r / 8) {
        const Bernstein2<Interval> q = gouge_polynomial(curve, seg, r);
        if (q.coefficient_sign() == CoefficientSign::Positive) continue;
        if (q.at_v(Interval(t)).coefficient_sign() == CoefficientSign::Negative) {
          add_near(lo, hi);
          return;
        }
      }
      keep.push_back(k);
    }
    if (keep.empty()) return;
    if (hi - lo <= options.resolution) {
      ++out.unresolved;
      add_near(lo, hi);
      return;
    }
    const double mid = 0.5 * (lo + hi);
    HomogeneousCurve left, right;
    {
      // The piece is the curve on [lo, hi]: its local 1/2 is the global midpoint.
      [[maybe_unused]] RoundingGuard<Interval> guard;
      for (std::size_t c = 0; c < 4; ++c) {
        auto [l, rr] = curve[c].split(Interval(0.5));
        left[c] = std::move(l);
        right[c] = std::move(rr);
      }
    }
    run(left, lo, mid, keep);
    run(right, mid, hi, std::move(keep));
  }
};

}  // namespace

ProximityResult near_intervals(const HomogeneousCurve& curve, double t_lo, double t_hi, double a,
                               double b, const std::vector<std::array<Vec3, 2>>& segments, double r,
                               const ProximityOptions& options) {
  if (!(r > 0) || !std::isfinite(r))
    throw ArgumentError("near_intervals: r must be a finite number > 0 (it is " + format_double(r) +
                        ")");
  if (!(t_lo <= a && a < b && b <= t_hi))
    throw ArgumentError("near_intervals: [a, b] = [" + format_double(a) + ", " + format_double(b) +
                        "] must be an interval of [t_lo, t_hi] = [" + format_double(t_lo) + ", " +
                        format_double(t_hi) + "]");
  Solver s{t_lo, t_hi, r, &segments, options, {}};
  HomogeneousCurve piece;
  {
    [[maybe_unused]] RoundingGuard<Interval> guard;
    const Interval sa = local_parameter(a, t_lo, t_hi), sb = local_parameter(b, t_lo, t_hi);
    // The restriction's end parameters are enclosed: the piece covers [a, b] up to one ulp.
    const Interval lo(sa.inf()), hi(sb.sup());
    for (std::size_t c = 0; c < 4; ++c) piece[c] = curve[c].restrict(lo, hi);
  }
  std::vector<int> cand(segments.size());
  for (std::size_t k = 0; k < segments.size(); ++k) cand[k] = static_cast<int>(k);
  s.run(piece, a, b, std::move(cand));
  return std::move(s.out);
}

int symbolic_point_closer(const Vec3& p, double r, const std::array<Vec3, 2>& seg) {
  [[maybe_unused]] RoundingGuard<Interval> guard;
  std::array<Interval, 3> pa, pb;
  for (int k = 0; k < 3; ++k) {
    pa[static_cast<std::size_t>(k)] = Interval(p[k]) - seg[0][k];
    pb[static_cast<std::size_t>(k)] = Interval(p[k]) - seg[1][k];
  }
  const Interval r2 = Interval(r) * Interval(r);
  Bernstein<Interval> q(
      std::vector<Interval>{dot(pa, pa) - r2, dot(pa, pb) - r2, dot(pb, pb) - r2});
  // Q is a convex quadratic in w: subdivide until the coefficients decide.
  std::vector<Bernstein<Interval>> stack{q};
  int undecided = 0;
  for (int steps = 0; !stack.empty() && steps < 4096; ++steps) {
    Bernstein<Interval> f = std::move(stack.back());
    stack.pop_back();
    if (certainly_negative(f[0]) || certainly_negative(f[2])) return 1;
    const CoefficientSign s = f.coefficient_sign();
    if (s == CoefficientSign::Positive) continue;
    if (s == CoefficientSign::Negative) return 1;
    if (steps > 200) {
      ++undecided;
      continue;
    }
    auto [l, rr] = f.split(Interval(0.5));
    stack.push_back(std::move(l));
    stack.push_back(std::move(rr));
  }
  return undecided || !stack.empty() ? 0 : -1;
}

}  // namespace regionmill
