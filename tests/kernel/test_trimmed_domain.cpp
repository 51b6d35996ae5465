// TrimmedDomain: the slab index must answer exactly as scanning every loop edge. The
// reference here scans all edges with the formulas written out anew; the loops are
// random stars with holes, and a grid-snapped polygon whose vertices, horizontal and
// vertical edges lie exactly on the iso values asked (lines through vertices, edges on
// the line, bands ending at vertices): the cases where rounding decides.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/trim_loops.h>
#include <regionmill/kernel/trimmed_domain.h>

using namespace regionmill;

namespace {

using Parts = std::vector<std::pair<double, double>>;

ModelSurface square_face(double s) {
  return ModelSurface{"square",
                      NurbsSurface(1, 1, {0, 0, s, s}, {0, 0, s, s},
                                   {Vec3(0, 0, 0), Vec3(0, s, 0), Vec3(s, 0, 0), Vec3(s, s, 0)})};
}

/// Every edge of every loop, as (a, b).
std::vector<std::pair<Vec2, Vec2>> all_edges(const ModelSurface& f) {
  std::vector<std::pair<Vec2, Vec2>> e;
  for (const TrimLoop& l : f.trims)
    for (std::size_t k = 0; k < l.uv.size(); ++k)
      e.push_back({l.uv[k], l.uv[(k + 1) % l.uv.size()]});
  return e;
}

int ref_winding(const ModelSurface& f, const Vec2& p) {
  int w = 0;
  for (const auto& [a, b] : all_edges(f)) {
    const double side = (b.x() - a.x()) * (p.y() - a.y()) - (p.x() - a.x()) * (b.y() - a.y());
    if (a.y() <= p.y() && b.y() > p.y() && side > 0) ++w;
    if (a.y() > p.y() && b.y() <= p.y() && side < 0) --w;
  }
  return w;
}

bool ref_inside(const ModelSurface& f, const Vec2& p) {
  return f.surface.contains(p.x(), p.y()) && ref_winding(f, p) > 0;
}

Parts ref_clip(const ModelSurface& f, Direction d, double iso, double lo, double hi) {
  if (!(lo < hi)) return {{lo, hi}};
  const int run = d == Direction::U ? 0 : 1, fixed = 1 - run;
  std::vector<double> cuts{lo, hi};
  for (const auto& [a, b] : all_edges(f)) {
    const double da = a[fixed] - iso, db = b[fixed] - iso;
    if ((da < 0 && db < 0) || (da > 0 && db > 0) || da == db) continue;
    const double x = a[run] + da / (da - db) * (b[run] - a[run]);
    if (x > lo && x < hi) cuts.push_back(x);
  }
  std::sort(cuts.begin(), cuts.end());
  Parts out;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    if (!(cuts[k + 1] > cuts[k])) continue;
    Vec2 m;
    m[run] = 0.5 * (cuts[k] + cuts[k + 1]);
    m[fixed] = iso;
    if (!ref_inside(f, m)) continue;
    if (!out.empty() && out.back().second == cuts[k])
      out.back().second = cuts[k + 1];
    else
      out.emplace_back(cuts[k], cuts[k + 1]);
  }
  return out;
}

Parts ref_shadow(const ModelSurface& f, Direction d, double w0, double w1, double lo, double hi) {
  if (!(lo < hi)) return {{lo, hi}};
  const int run = d == Direction::U ? 0 : 1, fixed = 1 - run;
  Parts parts = ref_clip(f, d, w0, lo, hi);
  if (w1 > w0)
    for (const auto& p : ref_clip(f, d, w1, lo, hi)) parts.push_back(p);
  for (const auto& [a, b] : all_edges(f)) {
    double s0 = 0, s1 = 1;
    bool empty = false;
    for (const auto& [axis, l, h] : {std::tuple<int, double, double>{fixed, w0, w1},
                                     std::tuple<int, double, double>{run, lo, hi}}) {
      const double p = a[axis], dd = b[axis] - a[axis];
      if (dd == 0) {
        empty = empty || p < l || p > h;
        continue;
      }
      double x = (l - p) / dd, y = (h - p) / dd;
      if (x > y) std::swap(x, y);
      s0 = std::max(s0, x);
      s1 = std::min(s1, y);
    }
    if (empty || s0 > s1) continue;
    const double t0 = a[run] + s0 * (b[run] - a[run]), t1 = a[run] + s1 * (b[run] - a[run]);
    const double x = std::max(lo, std::min(t0, t1)), y = std::min(hi, std::max(t0, t1));
    if (y > x) parts.emplace_back(x, y);
  }
  std::sort(parts.begin(), parts.end());
  Parts out;
  for (const auto& [a, b] : parts) {
    if (!out.empty() && a <= out.back().second)
      out.back().second = std::max(out.back().second, b);
    else
      out.emplace_back(a, b);
  }
  return out;
}

TrimLoop star(Vec2 c, double r0, double a, int n, int lobes, bool outer) {
  TrimLoop l;
  l.outer = outer;
  for (int k = 0; k < n; ++k) {
    const double t = (outer ? 2 : -2) * M_PI * k / n;
    l.uv.push_back(c + (r0 + a * std::cos(lobes * t)) * Vec2(std::cos(t), std::sin(t)));
  }
  return l;
}

/// The face's answers against the reference at `isos` and random values.
void compare(const ModelSurface& f, const std::vector<double>& isos, std::mt19937& rng,
             long& nonempty, int queries) {
  const TrimmedDomain dom(f);
  std::uniform_real_distribution<double> unit(-0.1, 1.1);
  std::uniform_int_distribution<std::size_t> pick(0, isos.size() - 1);
  auto value = [&](int k) { return k % 2 ? isos[pick(rng)] : unit(rng); };
  for (int k = 0; k < queries; ++k) {
    const Vec2 p(value(k), value(k / 2));
    REQUIRE(dom.winding_number(p) == ref_winding(f, p));
    REQUIRE(dom.contains(p) == ref_inside(f, p));
    REQUIRE(dom.contains(p) == inside_trims(f, p));
    for (Direction d : {Direction::U, Direction::V}) {
      double lo = value(k + 1), hi = value(k + 3);
      if (lo > hi) std::swap(lo, hi);
      const double iso = value(k);
      const Parts c = dom.clip_iso_line(d, iso, lo, hi);
      REQUIRE(c == ref_clip(f, d, iso, lo, hi));
      REQUIRE(c == clip_iso_line(f, d, iso, lo, hi));
      double w0 = value(k + 1), w1 = k % 5 == 0 ? w0 : value(k);
      if (w0 > w1) std::swap(w0, w1);
      const Parts s = dom.band_shadow(d, w0, w1, lo, hi);
      REQUIRE(s == ref_shadow(f, d, w0, w1, lo, hi));
      REQUIRE(s == band_shadow(f, d, w0, w1, lo, hi));
      nonempty += !c.empty() && c != Parts{{lo, hi}};
    }
  }
}

}  // namespace

TEST_CASE("TrimmedDomain answers as scanning every loop edge", "[kernel][trims]") {
  std::mt19937 rng(3);
  long nonempty = 0;
  SECTION("a star with two holes, 4000 edges") {
    ModelSurface f = square_face(1);
    f.trims = {star(Vec2(0.5, 0.5), 0.4, 0.08, 3000, 7, true),
               star(Vec2(0.4, 0.45), 0.08, 0.02, 600, 5, false),
               star(Vec2(0.65, 0.6), 0.06, 0.01, 400, 3, false)};
    std::vector<double> isos;
    for (const TrimLoop& l : f.trims)
      for (std::size_t k = 0; k < l.uv.size(); k += 7) isos.push_back(l.uv[k][k % 2]);
    compare(f, isos, rng, nonempty, 500);
  }
  SECTION("a staircase on a grid: vertices, edges and bands on the iso values") {
    // Steps of 1/64 (exact in binary): horizontal and vertical edges lie on the lines
    // asked, and every line through a corner meets two edges at one point.
    ModelSurface f = square_face(1);
    TrimLoop l;
    const int n = 40;
    for (int k = 0; k <= n; ++k) {
      l.uv.push_back(Vec2((8 + k) / 64.0, (8 + k) / 64.0));
      if (k < n) l.uv.push_back(Vec2((9 + k) / 64.0, (8 + k) / 64.0));
    }
    l.uv.push_back(Vec2(8 / 64.0, (8 + n) / 64.0));
    // Near-horizontal and near-vertical edges a few ulps off the grid.
    l.uv.push_back(Vec2(std::nextafter(8 / 64.0, 0.0), std::nextafter(30 / 64.0, 1.0)));
    f.trims = {l};
    std::vector<double> isos;
    for (int k = 0; k <= 64; ++k) isos.push_back(k / 64.0);
    isos.push_back(std::nextafter(30 / 64.0, 1.0));
    isos.push_back(std::nextafter(8 / 64.0, 0.0));
    compare(f, isos, rng, nonempty, 3000);
  }
  SECTION("a loop without extent along v (a slit) and one of a single point") {
    ModelSurface f = square_face(1);
    TrimLoop slit, dot;
    slit.uv = {Vec2(0.2, 0.5), Vec2(0.8, 0.5)};
    dot.uv = {Vec2(0.3, 0.3)};
    f.trims = {star(Vec2(0.5, 0.5), 0.3, 0.0, 64, 1, true), slit, dot};
    compare(f, {0.5, 0.2, 0.8, 0.3}, rng, nonempty, 3000);
  }
  // The lines asked cut the face in pieces often (else the comparison proves little).
  INFO(nonempty << " lines cut");
  CHECK(nonempty > 100);
}

TEST_CASE("TrimmedDomain rejects loop points that are not finite", "[kernel][trims]") {
  ModelSurface f = square_face(1);
  TrimLoop l;
  l.uv = {Vec2(0.1, 0.1), Vec2(0.9, 0.1), Vec2(0.5, std::nan(""))};
  f.trims = {l};
  CHECK_THROWS_AS(TrimmedDomain(f), ArgumentError);
  ModelSurface g = square_face(1);
  CHECK_THROWS_AS(TrimmedDomain(g).band_shadow(Direction::U, 0.6, 0.4, 0, 1), ArgumentError);
  // Without trims: the whole line, the whole rectangle.
  CHECK(TrimmedDomain(g).clip_iso_line(Direction::V, 0.5, 0.25, 0.75) == Parts{{0.25, 0.75}});
  CHECK(TrimmedDomain(g).contains(Vec2(0.5, 0.5)));
  CHECK_FALSE(TrimmedDomain(g).contains(Vec2(1.5, 0.5)));
}
