// TrimClipper: (u, v) triangles clipped to a trimmed domain. The clipped areas are
// checked against an independent computation: the star outline is star-shaped about its
// centre, so triangle ∩ star = the union of triangle ∩ (fan triangle of the star), each a
// convex-convex intersection computed by Sutherland-Hodgman here; the hole is convex.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/trim_clip.h>
#include <regionmill/kernel/trim_loops.h>

using namespace regionmill;

namespace {

/// The bilinear plane over [0, s]^2 in (u, v), so that the parameter rectangle scales.
ModelSurface square_face(double s) {
  return ModelSurface{"square",
                      NurbsSurface(1, 1, {0, 0, s, s}, {0, 0, s, s},
                                   {Vec3(0, 0, 0), Vec3(0, s, 0), Vec3(s, 0, 0), Vec3(s, s, 0)})};
}

TrimLoop star(Vec2 c, double r0, double a, int n) {
  TrimLoop l;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * M_PI * k / n;
    l.uv.push_back(c + (r0 + a * std::cos(5 * t)) * Vec2(std::cos(t), std::sin(t)));
  }
  return l;
}
TrimLoop hole(Vec2 c, double r, int n) {
  TrimLoop l;
  l.outer = false;
  for (int k = 0; k < n; ++k) {
    const double t = -2 * M_PI * k / n;
    l.uv.push_back(c + r * Vec2(std::cos(t), std::sin(t)));
  }
  return l;
}

using Poly = std::vector<Vec2>;
double area(const Poly& p) {
  double s = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec2& a = p[k];
    const Vec2& b = p[(k + 1) % p.size()];
    s += a.x() * b.y() - a.y() * b.x();
  }
  return s / 2;
}
/// Convex subject clipped by a convex counter-clockwise window.
Poly clip_convex(Poly subject, const Poly& window) {
  for (std::size_t k = 0; k < window.size() && !subject.empty(); ++k) {
    const Vec2 a = window[k], b = window[(k + 1) % window.size()];
    auto in = [&](const Vec2& p) { return (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x(); };
    Poly out;
    for (std::size_t i = 0; i < subject.size(); ++i) {
      const Vec2 p = subject[i], q = subject[(i + 1) % subject.size()];
      const double fp = in(p), fq = in(q);
      if (fp >= 0) out.push_back(p);
      if ((fp >= 0) != (fq >= 0)) out.push_back(p + (q - p) * (fp / (fp - fq)));
    }
    subject = out;
  }
  return subject;
}
Poly ccw(const UVTriangle& t) {
  Poly p{t[0], t[1], t[2]};
  if (area(p) < 0) std::swap(p[1], p[2]);
  return p;
}
/// Area of t ∩ (star \ hole), independently of TrimClipper.
double truth(const UVTriangle& t, const TrimLoop& outer, const Vec2& c, const TrimLoop& h) {
  double a = 0;
  for (std::size_t k = 0; k < outer.uv.size(); ++k) {
    const Poly fan{c, outer.uv[k], outer.uv[(k + 1) % outer.uv.size()]};
    a += area(clip_convex(ccw(t), fan));
  }
  Poly hp(h.uv.rbegin(), h.uv.rend());  // counter-clockwise
  return a - area(clip_convex(ccw(t), hp));
}
double area(const std::vector<UVTriangle>& ts) {
  double a = 0;
  for (const UVTriangle& t : ts) a += area(Poly{t[0], t[1], t[2]});
  return a;
}

}  // namespace

TEST_CASE("trim clip: grid cells of a star with a hole add up to the trimmed area", "[trim_clip]") {
  for (const double s : {1e-6, 1.0, 1e6}) {
    CAPTURE(s);
    ModelSurface f = square_face(s);
    const Vec2 c(0.5 * s, 0.5 * s);
    f.trims = {star(c, 0.3 * s, 0.12 * s, 400), hole(c + Vec2(0.05 * s, 0), 0.08 * s, 64)};
    const TrimClipper clip(f);
    REQUIRE(clip.trimmed());
    const int n = 23;  // cells of a grid not aligned with the loops
    double total = 0;
    long inside = 0, outside = 0, crossed = 0, mismatched = 0;
    double worst = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const Vec2 p00(s * i / n, s * j / n), p11(s * (i + 1) / n, s * (j + 1) / n);
        const Vec2 p10(p11.x(), p00.y()), p01(p00.x(), p11.y());
        for (const UVTriangle& t : {UVTriangle{p00, p10, p11}, UVTriangle{p00, p11, p01}}) {
          const std::vector<UVTriangle> kept = clip.clip(t);
          const double a = area(kept);
          total += a;
          // Orientation kept: every piece counter-clockwise like t.
          for (const UVTriangle& k : kept) CHECK(area(Poly{k[0], k[1], k[2]}) > 0);
          const double want = truth(t, f.trims[0], c, f.trims[1]);
          worst = std::max(worst, std::abs(a - want) / (s * s));
          switch (clip.side(t)) {
            case TrimClipper::Side::inside:
              ++inside;
              mismatched += !(kept.size() == 1 && std::abs(a - area(ccw(t))) < 1e-15 * s * s);
              break;
            case TrimClipper::Side::outside:
              ++outside;
              mismatched += !kept.empty();
              break;
            case TrimClipper::Side::crossed:
              ++crossed;
              break;
          }
        }
      }
    CHECK(worst < 1e-13);
    CHECK(std::abs(total - trimmed_uv_area(f)) < 1e-12 * s * s);
    CHECK(mismatched == 0);
    CHECK(inside > 0);
    CHECK(outside > 0);
    CHECK(crossed > 0);
  }
}

TEST_CASE("trim clip: random triangles against the star, every kept point inside", "[trim_clip]") {
  ModelSurface f = square_face(1.0);
  const Vec2 c(0.5, 0.5);
  f.trims = {star(c, 0.3, 0.12, 150), hole(c + Vec2(-0.04, 0.03), 0.1, 17)};
  const TrimClipper clip(f);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1), W(0, 1);
  double worst = 0;
  long outside_points = 0;
  for (int k = 0; k < 400; ++k) {
    const UVTriangle t{Vec2(U(rng), U(rng)), Vec2(U(rng), U(rng)), Vec2(U(rng), U(rng))};
    const std::vector<UVTriangle> kept = clip.clip(t);
    worst = std::max(worst, std::abs(std::abs(area(kept)) - truth(t, f.trims[0], c, f.trims[1])));
    // Clockwise input stays clockwise.
    const double st = area(Poly{t[0], t[1], t[2]});
    for (const UVTriangle& q : kept) {
      CHECK(area(Poly{q[0], q[1], q[2]}) * st > 0);
      // Points well inside each kept piece are inside the trimmed face.
      for (int m = 0; m < 5; ++m) {
        double a = W(rng) * 0.9 + 0.05, b = W(rng) * 0.9 + 0.05;
        if (a + b > 0.95) a = 0.95 - a, b = 0.95 - b;
        const Vec2 p = q[0] + a * (q[1] - q[0]) + b * (q[2] - q[0]);
        const Vec2 centroid = (q[0] + q[1] + q[2]) / 3;
        const Vec2 pin = centroid + 0.999 * (p - centroid);
        outside_points += !inside_trims(f, pin);
      }
    }
  }
  CHECK(worst < 1e-13);
  CHECK(outside_points == 0);
}

TEST_CASE("trim clip: untrimmed faces and degenerate triangles", "[trim_clip]") {
  const ModelSurface f = square_face(2.0);
  const TrimClipper clip(f);
  CHECK_FALSE(clip.trimmed());
  const UVTriangle in{Vec2(0.1, 0.1), Vec2(1.9, 0.2), Vec2(1.0, 1.9)};
  CHECK(clip.side(in) == TrimClipper::Side::inside);
  REQUIRE(clip.clip(in).size() == 1);
  // Half outside the parameter rectangle: the rectangle clips it.
  const UVTriangle half{Vec2(1.0, 0.5), Vec2(3.0, 0.5), Vec2(1.0, 1.5)};
  CHECK(clip.side(half) == TrimClipper::Side::crossed);
  // Legs 2 and 1 (area 1); the corner beyond u = 2 has legs 1 and 0.5.
  CHECK(area(clip.clip(half)) == Approx(0.75).epsilon(1e-12));
  const UVTriangle flat{Vec2(0.1, 0.1), Vec2(0.5, 0.5), Vec2(0.9, 0.9)};
  CHECK(clip.clip(flat).empty());
  // A loop edge along a cell side does not split the cell.
  ModelSurface g = square_face(1.0);
  TrimLoop box;
  box.uv = {Vec2(0, 0), Vec2(0.5, 0), Vec2(0.5, 1), Vec2(0, 1)};
  g.trims = {box};
  const TrimClipper cg(g);
  const UVTriangle left{Vec2(0, 0), Vec2(0.5, 0), Vec2(0.5, 0.5)};
  const UVTriangle right{Vec2(0.5, 0), Vec2(1, 0), Vec2(1, 0.5)};
  CHECK(cg.side(left) == TrimClipper::Side::inside);
  CHECK(cg.side(right) == TrimClipper::Side::outside);
  CHECK(cg.clip(left).size() == 1);
  CHECK(cg.clip(right).empty());
}

TEST_CASE("band shadow: the running parameters where the face meets a band", "[trim_clip]") {
  // Triangle: the shadow of triangle ∩ band is one interval, the range of the convex
  // polygon triangle ∩ rectangle (clipped here independently).
  ModelSurface f = square_face(1.0);
  TrimLoop tri;
  tri.uv = {Vec2(0.1, 0.15), Vec2(0.9, 0.3), Vec2(0.35, 0.92)};
  f.trims = {tri};
  for (const auto& [w0, w1] :
       {std::pair<double, double>{0.0, 0.2}, {0.2, 0.25}, {0.5, 0.5}, {0.9, 1.0}, {0.0, 1.0}}) {
    CAPTURE(w0, w1);
    for (const Direction d : {Direction::U, Direction::V}) {
      const Poly band = d == Direction::U
                            ? Poly{Vec2(0, w0), Vec2(1, w0), Vec2(1, w1), Vec2(0, w1)}
                            : Poly{Vec2(w0, 0), Vec2(w1, 0), Vec2(w1, 1), Vec2(w0, 1)};
      Poly in = clip_convex(Poly(tri.uv.begin(), tri.uv.end()), band);
      const std::vector<std::pair<double, double>> sh = band_shadow(f, d, w0, w1, 0.0, 1.0);
      if (w0 == w1) {
        // A line: the shadow is the line's clip.
        CHECK(sh == clip_iso_line(f, d, w0, 0.0, 1.0));
        continue;
      }
      double lo = 1, hi = 0;
      for (const Vec2& p : in) {
        const double t = d == Direction::U ? p.x() : p.y();
        lo = std::min(lo, t), hi = std::max(hi, t);
      }
      if (!(hi - lo > 1e-12)) {  // the band only touches a vertex (u = 0.9)
        CHECK(sh.empty());
        continue;
      }
      REQUIRE(sh.size() == 1);
      CHECK(sh[0].first == Approx(lo).margin(1e-12));
      CHECK(sh[0].second == Approx(hi).margin(1e-12));
    }
  }
  // The band [0, 0.1] misses the triangle.
  CHECK(band_shadow(f, Direction::U, 0.0, 0.1, 0.0, 1.0).empty());
  // Restricted running range.
  const auto part = band_shadow(f, Direction::U, 0.0, 1.0, 0.3, 0.5);
  REQUIRE(part.size() == 1);
  CHECK(part[0].first == 0.3);
  CHECK(part[0].second == 0.5);
  // Star: two or more intervals for bands across its arms; every face point of the band
  // (sampled) has its t in the shadow, and the middle of every shadow interval sees face.
  ModelSurface g = square_face(1.0);
  g.trims = {star(Vec2(0.5, 0.5), 0.3, 0.15, 300)};
  for (const double w0 : {0.05, 0.2, 0.33, 0.6, 0.72}) {
    const double w1 = w0 + 0.07;
    const auto sh = band_shadow(g, Direction::U, w0, w1, 0.0, 1.0);
    for (int i = 0; i <= 400; ++i)
      for (int j = 0; j <= 40; ++j) {
        const Vec2 q(i / 400.0, w0 + (w1 - w0) * j / 40.0);
        if (!inside_trims(g, q)) continue;
        bool covered = false;
        for (const auto& [a, b] : sh) covered = covered || (a <= q.x() && q.x() <= b);
        CHECK(covered);
      }
    for (const auto& [a, b] : sh) {
      bool seen = false;
      for (const auto& [c0, c1] : clip_iso_line(g, Direction::V, 0.5 * (a + b), 0.0, 1.0))
        seen = seen || (c0 <= w1 && c1 >= w0);
      CHECK(seen);
    }
  }
  CHECK(band_shadow(g, Direction::U, 0.72, 0.79, 0.0, 1.0).size() >= 2);  // across two arms
}

TEST_CASE("trim clip: rectangles inside, outside or crossed by the loops", "[trim_clip]") {
  for (const double s : {1e-6, 1.0, 1e6}) {
    CAPTURE(s);
    ModelSurface f = square_face(s);
    const Vec2 c(0.5 * s, 0.5 * s);
    f.trims = {star(c, 0.3 * s, 0.12 * s, 400), hole(c + Vec2(0.05 * s, 0), 0.08 * s, 64)};
    const TrimClipper clip(f);
    std::mt19937_64 rng(5);
    auto test_uniform = [&](double a, double b) {
      return std::uniform_real_distribution<double>(a, b)(rng);
    };
    int counts[3] = {0, 0, 0};
    const int n = 29;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const Vec2 lo(s * i / n, s * j / n), hi(s * (i + 1) / n, s * (j + 1) / n);
        const TrimClipper::Side side = clip.side(lo, hi);
        ++counts[static_cast<int>(side)];
        if (side == TrimClipper::Side::crossed) continue;
        for (int k = 0; k < 20; ++k) {
          const Vec2 p(test_uniform(lo.x(), hi.x()), test_uniform(lo.y(), hi.y()));
          CHECK(inside_trims(f, p) == (side == TrimClipper::Side::inside));
        }
      }
    CHECK(counts[0] > 0);
    CHECK(counts[1] > 0);
    CHECK(counts[2] > 0);
    // A rectangle holding the whole hole, but no edge of the star, is crossed: a loop
    // wholly inside counts even though none of its edges meets the rectangle's sides.
    CHECK(clip.side(c + Vec2(-0.04 * s, -0.09 * s), c + Vec2(0.14 * s, 0.09 * s)) ==
          TrimClipper::Side::crossed);
    CHECK(clip.side(Vec2(0, 0), Vec2(0.05 * s, 0.05 * s)) == TrimClipper::Side::outside);
    CHECK(clip.side(c + Vec2(0.2 * s, -0.01 * s), c + Vec2(0.3 * s, 0.01 * s)) ==
          TrimClipper::Side::inside);
    CHECK_THROWS_AS(clip.side(Vec2(0.2 * s, 0.2 * s), Vec2(0.1 * s, 0.3 * s)), ArgumentError);
  }
}

TEST_CASE("TrimClipper and band_shadow refuse non-finite loops and reversed bands",
          "[kernel][trim]") {
  ModelSurface face{"s", analytic::plane(), false, {}, ""};
  face.trims.push_back(TrimLoop{{Vec2(0.1, 0.1), Vec2(0.9, 0.1), Vec2(0.5, 0.9)}, true});
  CHECK_NOTHROW(TrimClipper(face));
  CHECK(band_shadow(face, Direction::U, 0.4, 0.4, 0, 1).size() == 1);
  CHECK_THROWS_AS(band_shadow(face, Direction::U, 0.5, 0.4, 0, 1), ArgumentError);
  face.trims[0].uv[1].y() = std::nan("");
  CHECK_THROWS_AS(TrimClipper(face), ArgumentError);
}
