// The region map on OCCT's sample parts: faces that used to throw or run for minutes.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>

#include <regionmill/classification/region_map.h>
#include <regionmill/io/surface_reader.h>
#include "cad_oracle.h"

using namespace regionmill;
using namespace regionmill::test;

namespace {

/// One face of `m` as a model of its own (what `classify --faces` maps).
Model face(const Model& m, int i) {
  Model one = m;
  one.surfaces = {m.surfaces[static_cast<std::size_t>(i)]};
  return one;
}

void check_totals(const RegionMap& map) {
  const RegionTotals& t = map.totals;
  REQUIRE(t.total() > 0);
  const double sum =
      (t.convex + t.concave + t.saddle + t.developable + t.flat + t.undecided) / t.total();
  CHECK(std::fabs(sum - 1) < 1e-12);
  for (double a : {t.convex, t.concave, t.saddle, t.developable, t.flat, t.undecided})
    CHECK(a >= 0);
}

}  // namespace

TEST_CASE("cad region map: hammer.iges faces whose seam points rounded past the last knot",
          "[cad][region_map]") {
  // discontinuities() evaluated u0 + 1 * (u1 - u0), one ulp above the last knot
  // 0.717049977 (face 0): "parameter outside the domain".
  const Model m = read_model(occt_data("iges/hammer.iges"));
  for (int i : {0, 1, 3, 6, 8, 12, 14, 35, 39, 42}) {
    INFO("face " << i);
    RegionMap map;
    REQUIRE_NOTHROW(map = compute_region_map(face(m, i)));
    check_totals(map);
  }
}

TEST_CASE("cad region map: hammer.iges ruled and nearly developable faces are decided quickly",
          "[cad][region_map]") {
  // Faces of degree 1 in u: kappa = -M'^2, a double zero along M' = 0 (faces 20, 38, 43
  // took minutes with hundreds of thousands of undecided cells); face 30's interval
  // numerators decided no cell (tight exact-rounded enclosure now).
  const Model m = read_model(occt_data("iges/hammer.iges"));
  for (int i : {20, 30, 38, 43}) {
    INFO("face " << i);
    const auto t0 = std::chrono::steady_clock::now();
    const RegionMap map = compute_region_map(face(m, i));
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    check_totals(map);
    CHECK(map.totals.undecided <= 1e-6 * map.totals.total());
    CHECK(map.totals.saddle >= 0.99 * map.totals.total());  // K = -M'^2 <= 0
    CHECK(sec < 20);
  }
}

TEST_CASE("cad region map: the whole hammer.iges in bounded time", "[cad][region_map]") {
  const Model m = read_model(occt_data("iges/hammer.iges"));
  const auto t0 = std::chrono::steady_clock::now();
  RegionMap map;
  REQUIRE_NOTHROW(map = compute_region_map(m));
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  check_totals(map);
  CHECK(sec < 60);
}

TEST_CASE("cad region map: linkrods.step and bearing.iges are decided face by face",
          "[cad][region_map]") {
  // linkrods' face 33 is a degree (6, 10) rational surface of which the face uses 3 of 30
  // patches; bearing's face 41 has a parabolic curve that is steep as a graph over u.
  for (const char* part : {"step/linkrods.step", "iges/bearing.iges"}) {
    CAPTURE(part);
    const Model m = read_model(occt_data(part));
    const RegionMap map = compute_region_map(m);
    check_totals(map);
    CHECK(map.totals.undecided <= 1e-4 * map.totals.total());
    for (std::size_t i = 0; i < map.per_surface.size(); ++i) {
      CAPTURE(i);
      const RegionTotals& t = map.per_surface[i];
      if (t.total() > 0) CHECK(t.undecided <= 1e-2 * t.total());
    }
    CHECK(map.stats.exact_skipped == 0);
  }
}

TEST_CASE("cad region map: the undecided area shrinks about tenfold per decade of tolerance",
          "[cad][region_map]") {
  // Measured: bearing 8.1e-5, 8.8e-6, 9.6e-7; linkrods 4.3e-5, 4.5e-6, 5.5e-7 of the part.
  for (const char* part : {"step/linkrods.step", "iges/bearing.iges"}) {
    CAPTURE(part);
    const Model m = read_model(occt_data(part));
    double previous = 0;
    for (double tol : {1e-3, 1e-4, 1e-5}) {
      CAPTURE(tol);
      RegionMapOptions o;
      o.tolerance = tol;
      const RegionMap map = compute_region_map(m, o);
      check_totals(map);
      const double fraction = map.totals.undecided / map.totals.total();
      CHECK(fraction <= 0.1 * tol);
      if (previous > 0) CHECK(fraction <= previous / 5);
      previous = fraction;
    }
  }
}
