// Chord-error sizing (chord_sizing.h): the grid it gives meets the tolerance on a torus,
// and the tessellation and the interference checker size their grids by it.
#include <catch2/catch.hpp>

#include <cmath>

#include <regionmill/kernel/analytic_surfaces.h>
#include <regionmill/kernel/error.h>
#include <regionmill/mesh/chord_sizing.h>
#include <regionmill/mesh/tessellation.h>
#include <regionmill/toolpath/tool_interference.h>

using namespace regionmill;

namespace {

Model one(NurbsSurface s) {
  Model m;
  m.surfaces.push_back(ModelSurface{"s", std::move(s), false, {}, ""});
  return m;
}

/// Per knot span of s, the sizes chord_segments gives for tol (between lo and hi).
std::pair<std::vector<int>, std::vector<int>> span_sizes(const NurbsSurface& s, double tol, int lo,
                                                         int hi) {
  const std::vector<double> bu = s.knots_u().breakpoints(), bv = s.knots_v().breakpoints();
  std::vector<int> nu(bu.size() - 1, lo), nv(bv.size() - 1, lo);
  for (std::size_t a = 0; a + 1 < bu.size(); ++a)
    for (std::size_t c = 0; c + 1 < bv.size(); ++c) {
      const SpanSecondDerivatives d =
          span_second_derivatives(s, bu[a], bu[a + 1], bv[c], bv[c + 1]);
      nu[a] = std::max(nu[a], chord_segments(bu[a + 1] - bu[a], d.bound_u(), tol, lo, hi));
      nv[c] = std::max(nv[c], chord_segments(bv[c + 1] - bv[c], d.bound_v(), tol, lo, hi));
    }
  return {nu, nv};
}

}  // namespace

TEST_CASE("chord_segments: the grid's triangles stay within the tolerance of a torus",
          "[mesh][chord]") {
  const NurbsSurface s = analytic::torus(2.0, 1.0);
  const double tol = 1e-3;
  const auto [nu, nv] = span_sizes(s, tol, 1, 100000);
  const std::vector<double> bu = s.knots_u().breakpoints(), bv = s.knots_v().breakpoints();
  double worst = 0;
  for (std::size_t a = 0; a + 1 < bu.size(); ++a)
    for (std::size_t c = 0; c + 1 < bv.size(); ++c) {
      // The first cell of the span: the midpoint of its diagonal against the surface
      // at the cell's centre (the torus is symmetric enough for one cell per span).
      const double hu = (bu[a + 1] - bu[a]) / nu[a], hv = (bv[c + 1] - bv[c]) / nv[c];
      const Vec3 p0 = s.evaluate(bu[a], bv[c]), p1 = s.evaluate(bu[a] + hu, bv[c] + hv);
      const Vec3 mid = s.evaluate(bu[a] + hu / 2, bv[c] + hv / 2);
      worst = std::max(worst, (0.5 * (p0 + p1) - mid).norm());
    }
  CHECK(worst <= tol);
  CHECK(worst > tol / 20);  // and not far finer than needed
}

TEST_CASE("chord sizing: the grid does not depend on how a parameter is scaled", "[mesh][chord]") {
  // The same torus with its v knots stretched (and shifted): the same surface, the same
  // grid (the cross term is split by the ratio of the second derivatives, not 1 : 1).
  const NurbsSurface s = analytic::torus(2.0, 1.0);
  for (double scale : {1e-3, 0.25, 4.0, 1e3}) {
    CAPTURE(scale);
    std::vector<double> kv = s.knots_v().knots();
    for (double& k : kv) k = 7.0 + scale * k;
    const NurbsSurface t(s.knots_u(), KnotVector(s.degree_v(), kv), s.points(), s.weights());
    const double tol = 1e-3;
    CHECK(span_sizes(t, tol, 1, 100000) == span_sizes(s, tol, 1, 100000));
  }
}

TEST_CASE("chord_segments: clamped, monotone in the tolerance, refuses a bad tolerance",
          "[mesh][chord]") {
  CHECK(chord_segments(1.0, 0.0, 1e-3, 2, 512) == 2);
  CHECK(chord_segments(1.0, 1e12, 1e-3, 2, 512) == 512);
  CHECK(chord_segments(1.0, 10.0, 1e-4, 1, 4096) >= chord_segments(1.0, 10.0, 1e-3, 1, 4096));
  CHECK_THROWS_AS(chord_segments(1.0, 1.0, 0.0, 1, 4), ArgumentError);
  CHECK_THROWS_AS(chord_segments(1.0, 1.0, std::nan(""), 1, 4), ArgumentError);
  CHECK_THROWS_AS(chord_segments(1.0, 1.0, 1e-3, 5, 4), ArgumentError);
}

TEST_CASE("chord sizing: the tessellation and the interference checker size their grids alike",
          "[mesh][chord][interference]") {
  const Model m = one(analytic::torus(2.0, 1.0));
  const double tol = 2e-3;
  // The tessellation with one segment at least per span: its grid is the checker's.
  TessellationOptions to;
  to.chordal = tol;
  to.min_segments_per_span = 1;
  to.max_segments_per_span = 4096;
  to.classify = false;
  const TaggedMesh tm = tessellate(m, to);
  InterferenceOptions io;
  io.tolerance = 2 * tol;
  io.mesh_chordal = tol;
  const InterferenceChecker checker(m, io);
  // The tessellation conforms across spans: a column of spans takes its largest size.
  // The checker sizes every span for itself.
  const NurbsSurface& s = m.surfaces[0].surface;
  const auto [nu, nv] = span_sizes(s, tol, 1, 4096);
  long cells = 0;
  for (int a : nu)
    for (int c : nv) cells += static_cast<long>(a) * c;
  CHECK(static_cast<long>(tm.mesh.number_of_faces()) == 2 * cells);
  const std::vector<double> bu = s.knots_u().breakpoints(), bv = s.knots_v().breakpoints();
  long patch_cells = 0;
  for (std::size_t a = 0; a + 1 < bu.size(); ++a)
    for (std::size_t c = 0; c + 1 < bv.size(); ++c) {
      const SpanSecondDerivatives d =
          span_second_derivatives(s, bu[a], bu[a + 1], bv[c], bv[c + 1]);
      patch_cells +=
          static_cast<long>(chord_segments(bu[a + 1] - bu[a], d.bound_u(), tol, 1, 4096)) *
          chord_segments(bv[c + 1] - bv[c], d.bound_v(), tol, 1, 4096);
    }
  CHECK(checker.triangles() == 2 * patch_cells);
}

TEST_CASE("InterferenceChecker: fewer triangles allowed than two per patch is a LimitError",
          "[interference]") {
  const Model m = one(analytic::torus(2.0, 1.0));  // 4 x 4 spans
  InterferenceOptions io;
  io.tolerance = 1e-3;
  io.max_triangles = 16;
  CHECK_THROWS_AS(InterferenceChecker(m, io), LimitError);
  io.max_triangles = 32;
  CHECK(InterferenceChecker(m, io).triangles() <= 32);
}
