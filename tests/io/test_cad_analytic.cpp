// Analytic faces against their closed forms: the CAD reader's AnalyticForm of each
// elementary face, the region map's labels from it (certificate Analytic) against the
// certified labels of the face's rational B-spline copy, their areas against the
// closed-form areas, and a torus's parabolic circles against cos v = 0 in OCCT's
// parameters.
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <BRepTools.hxx>
#include <Geom_ToroidalSurface.hxx>
#include <gp_Ax2.hxx>
#include <gp_Ax3.hxx>

#include <unistd.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include <regionmill/classification/analytic_label.h>
#include <regionmill/classification/point_classifier.h>
#include <regionmill/classification/region_map.h>
#include <regionmill/io/cad_reader.h>
#include <regionmill/kernel/trim_loops.h>
#include "apps/cli_runner.h"
#include "cad_oracle.h"

using namespace regionmill;
using namespace regionmill::test;

namespace {

const double kPi = std::acos(-1.0);

const std::filesystem::path& analytic_scratch() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("regionmill_cad_analytic_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

CadModel read_shape(const TopoDS_Shape& shape, const std::string& name) {
  const std::string path = (analytic_scratch() / name).string();
  REQUIRE(BRepTools::Write(shape, path.c_str()));
  return read_cad_model(path, CadFormat::Brep);
}

SurfaceLabel surface_label(RegionLabel l) {
  switch (l) {
    case RegionLabel::Convex:
      return SurfaceLabel::Convex;
    case RegionLabel::Concave:
      return SurfaceLabel::Concave;
    case RegionLabel::Saddle:
      return SurfaceLabel::Saddle;
    case RegionLabel::Developable:
      return SurfaceLabel::Developable;
    case RegionLabel::Flat:
      return SurfaceLabel::Flat;
    case RegionLabel::Undecided:
      break;
  }
  return SurfaceLabel::Degenerate;
}

struct Agreement {
  long compared = 0;
  long disagree = 0;
  long not_analytic = 0;  ///< decided pieces whose certificate is not Analytic
  std::string examples;   ///< the first disagreements
  /// Developable points where the copy's certified label is another, its K a rounding.
  long copy_rounding = 0;
  std::map<std::string, long> labels;  ///< analytic labels compared, by name
  long count(const std::string& label) const {
    const auto it = labels.find(label);
    return it == labels.end() ? 0 : it->second;
  }
};

/// Every decided analytic piece of `map` against the certified label of the B-spline
/// copy (PointClassifier) and the analytic point label, at an n x n grid of points of
/// the piece inside the face's trims, kept `margin` (relative to the domain) away from
/// every line where the closed form says K or n vanishes: there the copy's own zero
/// set, a rounding away, may lie on the other side.
Agreement compare(const Model& m, const RegionMap& map, bool flip_all, int n = 6,
                  double margin = 1e-7) {
  Agreement a;
  std::map<int, std::unique_ptr<PointClassifier>> pcs;
  for (const RegionPiece& p : map.pieces) {
    if (p.label == RegionLabel::Undecided) continue;
    const ModelSurface& ms = m.surfaces[static_cast<std::size_t>(p.surface)];
    REQUIRE(ms.analytic);
    if (p.certificate != Certificate::Analytic) ++a.not_analytic;
    const bool flip = ms.flip_normal != flip_all;
    auto& pc = pcs[p.surface];
    if (!pc) pc = std::make_unique<PointClassifier>(ms.surface, flip);
    Vec2 lo = p.uv[0], hi = p.uv[0];
    for (const Vec2& q : p.uv) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    const double dv = ms.surface.knots_v().back() - ms.surface.knots_v().front();
    // A length of the face's curvature: the radius (a plane's: its size).
    const double scale = ms.analytic->kind() == AnalyticKind::Plane
                             ? ms.surface.control_box().diagonal()
                             : ms.analytic->radius();
    std::vector<Enclosure> lines = ms.analytic->parabolic_lines(lo.y(), hi.y());
    for (const Enclosure& e : ms.analytic->singular_lines(lo.y(), hi.y())) lines.push_back(e);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double u = lo.x() + (hi.x() - lo.x()) * (i + 0.5) / n;
        const double v = lo.y() + (hi.y() - lo.y()) * (j + 0.5) / n;
        bool near = false;
        for (const Enclosure& e : lines)
          near = near || (v > e.lo - margin * dv && v < e.hi + margin * dv);
        if (near || (!ms.trims.empty() && !inside_trims(ms, Vec2(u, v)))) continue;
        const PointLabel b = pc->classify(u, v);
        const std::optional<PointLabel> al = analytic_point_label(*ms.analytic, flip, u, v);
        ++a.compared;
        ++a.labels[to_string(p.label)];
        // A developable face's copy is developable only if its roundings happen to keep
        // it ruled: a cone's copy is a faint saddle or convex surface (K ~ 1e-33 against
        // 1 / r^2 ~ 0.1), certified so for the copy. There the copy's K must be within
        // rounding of 0: |K| r^2 <= 1e-12.
        const bool copy_rounding =
            p.label == RegionLabel::Developable && std::fabs(b.K) * scale * scale <= 1e-12;
        if (copy_rounding && b.label != SurfaceLabel::Developable) ++a.copy_rounding;
        const bool ok = (b.label == surface_label(p.label) || copy_rounding) && al &&
                        al->label == surface_label(p.label) &&
                        al->certificate == Certificate::Analytic;
        if (!ok && ++a.disagree <= 5) {
          std::ostringstream e;
          e << "surface " << p.surface << " (" << u << ", " << v << "): analytic "
            << to_string(p.label) << ", B-spline " << to_string(b.label) << " (K " << b.K << ", "
            << to_string(b.certificate) << "); ";
          a.examples += e.str();
        }
      }
  }
  return a;
}

/// No disagreement, every decided piece certified by the closed form.
void check_agrees(const Agreement& a) {
  INFO(a.examples);
  CHECK(a.disagree == 0);
  CHECK(a.not_analytic == 0);
}

RegionMap map_of(const Model& m, bool flip_all = false) {
  RegionMapOptions o;
  o.flip_normals = flip_all;
  return compute_region_map(m, o);
}

double rel(double x, double ref) {
  return std::fabs(x - ref) / std::fabs(ref);
}

}  // namespace

TEST_CASE("cad analytic: a torus's labels, areas and parabolic circles are its closed form's",
          "[cad][analytic]") {
  const double R = 10, r = 3;
  const CadModel cad = read_shape(BRepPrimAPI_MakeTorus(R, r).Shape(), "torus.brep");
  REQUIRE(cad.model.surfaces.size() == 1);
  const ModelSurface& ms = cad.model.surfaces[0];
  REQUIRE(ms.analytic);
  CHECK(ms.analytic->kind() == AnalyticKind::Torus);
  CHECK(ms.analytic->radius() == R);
  CHECK(ms.analytic->minor_radius() == r);
  for (bool flip : {false, true}) {
    INFO("flip_normals " << flip);
    const RegionMap map = map_of(cad.model, flip);
    REQUIRE(map.basis.size() == 1);
    CHECK(map.basis[0] == AnalyticKind::Torus);
    CHECK(map.stats.analytic_surfaces == 1);
    // Outer half K > 0: area 2 pi r (pi R + 2 r); inner half K < 0: 2 pi r (pi R - 2 r).
    // A solid's normal points out: the outer half bends away from it.
    const RegionTotals& t = map.totals;
    const double positive = flip ? t.concave : t.convex;
    CHECK(rel(positive, 2 * kPi * r * (kPi * R + 2 * r)) < 1e-9);
    CHECK(rel(t.saddle, 2 * kPi * r * (kPi * R - 2 * r)) < 1e-9);
    CHECK((flip ? t.convex : t.concave) == 0);
    CHECK(t.undecided < 1e-12 * t.total());
    CHECK(t.developable == 0);
    // The parabolic circles v = pi/2 and 3 pi/2, each of length 2 pi R, as closed curves.
    REQUIRE(map.curves.size() == 2);
    for (const ParabolicCurve& c : map.curves) {
      CHECK(c.closed);
      CHECK(rel(c.length, 2 * kPi * R) < 1e-3);  // a polyline, to the chord tolerance
      CHECK(c.band <= 1e-15);
      for (const Vec2& uv : c.uv)
        CHECK(std::fabs(std::cos(cad.faces[0].v.to_occt(uv.y()))) < 1e-14);
      for (const Vec3& x : c.xyz) CHECK(std::fabs(std::hypot(x.x(), x.y()) - R) < 1e-9);
    }
    const Agreement a = compare(cad.model, map, flip);
    check_agrees(a);
    CHECK(a.compared > 100);
    CHECK(a.count("saddle") > 50);
    CHECK(a.count(flip ? "concave" : "convex") > 50);
  }
}

TEST_CASE("cad analytic: a torus on a left-handed frame has n towards its core circle",
          "[cad][analytic]") {
  gp_Ax3 ax(gp_Pnt(1, 2, 3), gp_Dir(0, 0, 1), gp_Dir(1, 0, 0));
  ax.YReverse();
  REQUIRE_FALSE(ax.Direct());
  const Handle(Geom_ToroidalSurface) s = new Geom_ToroidalSurface(ax, 8, 2);
  const TopoDS_Face face = BRepBuilderAPI_MakeFace(s, 0, 2 * kPi, 0, 2 * kPi, 1e-7);
  const CadModel cad = read_shape(face, "left_torus.brep");
  REQUIRE(cad.model.surfaces[0].analytic);
  CHECK_FALSE(cad.model.surfaces[0].analytic->outward());
  const RegionMap map = map_of(cad.model);
  const bool flip = cad.model.surfaces[0].flip_normal;
  const double positive = flip ? map.totals.convex : map.totals.concave;
  CHECK(rel(positive, 2 * kPi * 2 * (kPi * 8 + 2 * 2)) < 1e-9);
  const Agreement a = compare(cad.model, map, false);
  check_agrees(a);
  CHECK(a.compared > 100);
}

TEST_CASE("cad analytic: sphere, cylinder, cone and box faces against their closed forms",
          "[cad][analytic]") {
  SECTION("sphere") {
    const CadModel cad = read_shape(BRepPrimAPI_MakeSphere(5).Shape(), "sphere.brep");
    REQUIRE(cad.model.surfaces.size() == 1);
    REQUIRE(cad.model.surfaces[0].analytic);
    CHECK(cad.model.surfaces[0].analytic->kind() == AnalyticKind::Sphere);
    const RegionMap map = map_of(cad.model);
    CHECK(rel(map.totals.convex, 4 * kPi * 25) < 1e-9);
    CHECK(map.totals.undecided < 1e-12 * map.totals.total());
    // The poles (n = 0), where their edge of the (u, v) box counts as inside the trims.
    int poles = 0;
    for (const SingularPoint& p : map.singular_points) {
      CHECK(p.kind == SingularKind::Degenerate);
      CHECK((p.xyz - Vec3(0, 0, p.xyz.z() > 0 ? 5 : -5)).norm() < 1e-9);
      ++poles;
    }
    CHECK(poles >= 1);
    const Agreement a = compare(cad.model, map, false);
    check_agrees(a);
    CHECK(a.compared > 50);
    const RegionMap flipped = map_of(cad.model, true);
    CHECK(rel(flipped.totals.concave, 4 * kPi * 25) < 1e-9);
    check_agrees(compare(cad.model, flipped, true));
  }
  SECTION("cylinder and its two discs") {
    const double r = 2, h = 5;
    const CadModel cad = read_shape(BRepPrimAPI_MakeCylinder(r, h).Shape(), "cylinder.brep");
    std::map<AnalyticKind, int> kinds;
    for (const ModelSurface& ms : cad.model.surfaces) {
      REQUIRE(ms.analytic);
      ++kinds[ms.analytic->kind()];
    }
    CHECK(kinds[AnalyticKind::Cylinder] == 1);
    CHECK(kinds[AnalyticKind::Plane] == 2);
    const RegionMap map = map_of(cad.model);
    CHECK(rel(map.totals.developable, 2 * kPi * r * h) < 1e-9);
    CHECK(map.totals.developable_bends_away == map.totals.developable);
    // The discs' areas through their trim polygons (to the trim tolerance).
    CHECK(rel(map.totals.flat, 2 * kPi * r * r) < 1e-4);
    CHECK(map.totals.convex + map.totals.concave + map.totals.saddle + map.totals.undecided == 0);
    CHECK(map.curves.empty());
    const Agreement a = compare(cad.model, map, false);
    check_agrees(a);
    CHECK(a.count("developable") > 20);
    CHECK(a.count("flat") > 20);
    const RegionMap flipped = map_of(cad.model, true);
    CHECK(flipped.totals.developable_bends_away == 0);
  }
  SECTION("cones: a frustum, and one to its apex") {
    const double r1 = 3, r2 = 1, h = 4;
    const CadModel frustum = read_shape(BRepPrimAPI_MakeCone(r1, r2, h).Shape(), "frustum.brep");
    const RegionMap map = map_of(frustum.model);
    CHECK(rel(map.totals.developable, kPi * (r1 + r2) * std::hypot(h, r1 - r2)) < 1e-9);
    CHECK(map.totals.developable_bends_away == map.totals.developable);
    CHECK(map.totals.undecided == 0);
    const Agreement a = compare(frustum.model, map, false);
    check_agrees(a);
    CHECK(a.count("developable") > 20);
    const CadModel tip = read_shape(BRepPrimAPI_MakeCone(r1, 0, h).Shape(), "tip.brep");
    const RegionMap tmap = map_of(tip.model);
    CHECK(rel(tmap.totals.developable, kPi * r1 * std::hypot(h, r1)) < 1e-9);
    // The apex, if its edge of the (u, v) box counts as inside the trims.
    for (const SingularPoint& p : tmap.singular_points) {
      CHECK(p.kind == SingularKind::Degenerate);
      CHECK((p.xyz - Vec3(0, 0, h)).norm() < 1e-9);
    }
    REQUIRE(tip.model.surfaces[0].analytic);
    CHECK(tip.model.surfaces[0].analytic->kind() == AnalyticKind::Cone);
    const std::vector<Enclosure> apex =
        tip.model.surfaces[0].analytic->singular_lines(-1e300, 1e300);
    REQUIRE(apex.size() == 1);
    CHECK((tip.model.surfaces[0].analytic->evaluate(0.3, apex[0].lo) - Vec3(0, 0, h)).norm() <
          1e-12);
    check_agrees(compare(tip.model, tmap, false));
  }
  SECTION("box") {
    const CadModel cad = read_shape(BRepPrimAPI_MakeBox(1, 2, 3).Shape(), "box.brep");
    const RegionMap map = map_of(cad.model);
    CHECK(cad.model.surfaces.size() == 6);
    CHECK(map.stats.analytic_surfaces == 6);
    CHECK(rel(map.totals.flat, 2 * (2 + 3 + 6)) < 1e-12);
    CHECK(map.totals.flat == map.totals.total());
    check_agrees(compare(cad.model, map, false));
  }
}

TEST_CASE("cad analytic: linkrods.step's toroidal faces are decided by their closed form",
          "[cad][analytic]") {
  // Their parabolic circle v = pi/2 lies 3e-13 inside the face's edge (v from
  // 1.5707963267945866 to pi), where the B-spline copy's sign map left about half of
  // each face undecided.
  const CadModel cad = read_cad_model(occt_data("step/linkrods.step"), CadFormat::Step);
  int curves = 0;
  for (int k : {15, 16, 29}) {
    INFO("face " << k);
    Model one = cad.model;
    one.surfaces = {cad.model.surfaces[static_cast<std::size_t>(k)]};
    REQUIRE(one.surfaces[0].analytic);
    CHECK(one.surfaces[0].analytic->kind() == AnalyticKind::Torus);
    const RegionMap map = map_of(one);
    CHECK(map.basis[0] == AnalyticKind::Torus);
    CHECK(map.totals.undecided <= 1e-12 * map.totals.total());
    CHECK(map.totals.total() > 0);
    // The circle, where it lies inside the trims, at cos v = 0 in OCCT's parameters.
    for (const ParabolicCurve& c : map.curves) {
      ++curves;
      for (const Vec2& uv : c.uv)
        CHECK(std::fabs(std::cos(cad.faces[static_cast<std::size_t>(k)].v.to_occt(uv.y()))) <
              1e-14);
    }
    // The face is the inner half but for a sliver of 3e-13 in v: saddle.
    CHECK(map.totals.saddle >= (1 - 1e-9) * map.totals.total());
    const Agreement a = compare(one, map, false, 12);
    check_agrees(a);
    CHECK(a.compared > 20);
  }
  CHECK(curves >= 2);
}

TEST_CASE("cad analytic: classify --points and classification.json name the analytic basis",
          "[cad][analytic][apps]") {
  const double R = 10, r = 3;
  const std::string path = (analytic_scratch() / "cli_torus.brep").string();
  REQUIRE(BRepTools::Write(BRepPrimAPI_MakeTorus(R, r).Shape(), path.c_str()));
  const CadModel cad = read_cad_model(path, CadFormat::Brep);
  const AnalyticForm& form = *cad.model.surfaces[0].analytic;
  // Rows in OCCT's (u, v): outer half, inner half, and OCCT's double next to the circle
  // v = pi/2, whose model parameter may fall within the circle's enclosure (then the
  // B-spline copy's classifier answers it).
  const double near_circle = 1.5707963267948966;
  const std::vector<double> vs = {0.3, kPi, 2.0, 2 * kPi - 1.0, near_circle};
  std::string csv = "surface,u,v\n";
  for (double v : vs) {
    char line[96];
    std::snprintf(line, sizeof line, "0,1.25,%.17g\n", v);
    csv += line;
  }
  const std::string points = (analytic_scratch() / "torus_points.csv").string();
  std::ofstream(points) << csv;
  const CliResult res = run_cli({"classify", path, "--points", points});
  INFO(res.err);
  REQUIRE(res.status == 0);
  const Csv out(res.out);
  REQUIRE(out.size() == vs.size());
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const double mv = cad.faces[0].v.to_model(vs[i]);
    bool in_band = false;
    for (const Enclosure& e : form.parabolic_lines(mv, mv)) in_band = in_band || e.contains(mv);
    INFO("v " << vs[i]);
    if (in_band) {
      CHECK(out.at(i, "certificate") != "analytic");
      continue;
    }
    CHECK(out.at(i, "certificate") == "analytic");
    CHECK(out.at(i, "label") == (std::cos(vs[i]) > 0 ? "convex" : "saddle"));
    const double K = std::cos(vs[i]) / (r * (R + r * std::cos(vs[i])));
    CHECK(std::fabs(out.number(i, "K") - K) <= 1e-12);
  }
  CHECK_THAT(res.err, Catch::Contains("analytic)"));

  const std::string dir = (analytic_scratch() / "torus_map").string();
  REQUIRE(run_cli({"classify", path, "--out", dir, "--quiet"}).status == 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/classification.json"));
  CHECK(j["version"] == 1);
  CHECK(j["surfaces"][0]["basis"] == "analytic torus");
  CHECK(j["certificates"]["analytic_surfaces"] == 1);
  CHECK(j["certificates"]["patches"] == 0);
  // A B-spline face keeps the B-spline basis.
  const std::string hdir = (analytic_scratch() / "hammer_map").string();
  REQUIRE(
      run_cli({"classify", occt_data("iges/hammer.iges"), "--faces", "5", "--out", hdir, "--quiet"})
          .status == 0);
  const nlohmann::json h = nlohmann::json::parse(slurp(hdir + "/classification.json"));
  CHECK(h["surfaces"][0]["basis"] == "bspline");
}

TEST_CASE("cad analytic: where the B-spline path decides, it says what the closed form says",
          "[cad][analytic]") {
  // The same faces without their analytic definitions go through the copy's sign map:
  // each label's area there is part of the same label's area from the closed form
  // (the copy leaves some undecided, never decides otherwise), and a developable copy
  // bends away where the closed form says it does. Not for a cone: its copy is no
  // developable surface (see compare()). linkrods.step's tori are compared point by
  // point above (their copies take 18 s here).
  auto without_forms = [](Model m) {
    for (ModelSurface& s : m.surfaces) s.analytic.reset();
    return m;
  };
  auto check = [&](const Model& m, const char* what) {
    INFO(what);
    const RegionMap a = map_of(m), b = map_of(without_forms(m));
    REQUIRE(b.stats.analytic_surfaces == 0);
    const double eps = 1e-9 * a.totals.total();
    CHECK(std::fabs(a.totals.total() - b.totals.total()) <= eps);
    CHECK(b.totals.convex <= a.totals.convex + eps);
    CHECK(b.totals.concave <= a.totals.concave + eps);
    CHECK(b.totals.saddle <= a.totals.saddle + eps);
    CHECK(b.totals.developable <= a.totals.developable + eps);
    CHECK(b.totals.flat <= a.totals.flat + eps);
    CHECK(b.totals.developable_bends_away <= a.totals.developable_bends_away + eps);
    CHECK(a.totals.undecided <= b.totals.undecided + eps);
  };
  check(read_shape(BRepPrimAPI_MakeTorus(10, 3).Shape(), "c_torus.brep").model, "torus");
  check(read_shape(BRepPrimAPI_MakeSphere(5).Shape(), "c_sphere.brep").model, "sphere");
  check(read_shape(BRepPrimAPI_MakeCylinder(2, 5).Shape(), "c_cyl.brep").model, "cylinder");
  check(read_shape(BRepPrimAPI_MakeBox(1, 2, 3).Shape(), "c_box.brep").model, "box");
}
