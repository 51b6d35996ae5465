// The CAD reader (io/cad_reader.h): faces and their order, entities, exact
// conversion of analytic faces and its parameter maps, orientation, trims, errors.
// OCCT itself is the reference throughout (tests/io/cad_oracle.h).
#include <BRepAdaptor_Surface.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepClass_FaceClassifier.hxx>
#include <BRepGProp.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRepPrimAPI_MakeRevol.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <Geom2d_Curve.hxx>
#include <GeomAPI_PointsToBSpline.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_BezierSurface.hxx>
#include <Geom_OffsetSurface.hxx>
#include <Geom_Plane.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Precision.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Wire.hxx>
#include <gp_Ax2.hxx>
#include <gp_Circ.hxx>
#include <gp_Cone.hxx>
#include <gp_Cylinder.hxx>
#include <gp_Pln.hxx>
#include <gp_Sphere.hxx>
#include <gp_Torus.hxx>

#include <unistd.h>
#include <catch2/catch.hpp>
#include <fstream>
#include <map>
#include <random>
#include <set>

#include <regionmill/classification/point_classifier.h>
#include <regionmill/io/cad_reader.h>
#include <regionmill/io/input_error.h>
#include <regionmill/io/surface_reader.h>
#include <regionmill/kernel/trim_loops.h>
#include "cad_oracle.h"
#include "test_support.h"

using namespace regionmill;
using namespace regionmill::test;

namespace {

/// A scratch directory for this test program's files.
const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    const auto d =
        std::filesystem::temp_directory_path() / ("regionmill_cad_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

std::string write_brep(const TopoDS_Shape& shape, const std::string& name) {
  const std::string path = (scratch() / name).string();
  REQUIRE(BRepTools::Write(shape, path.c_str()));
  return path;
}

InputError read_error(const std::string& path) {
  try {
    read_model(path);
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError for " << path);
  throw;
}

Vec3 vec(const gp_Pnt& p) {
  return {p.X(), p.Y(), p.Z()};
}

/// Largest distance, over an n x n grid of OCCT's (u, v) on face k, between OCCT's
/// face and our surface at the mapped parameters.
double mapping_error(const CadModel& m, const TopoDS_Face& face, std::size_t k, int n) {
  const BRepAdaptor_Surface occt(face, false);
  const NurbsSurface& s = m.model.surfaces[k].surface;
  const CadFace& f = m.faces[k];
  double u0, u1, v0, v1;
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  double worst = 0;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double u = u0 + (u1 - u0) * i / n, v = v0 + (v1 - v0) * j / n;
      const double mu = f.u.to_model(u), mv = f.v.to_model(v);
      if (!s.contains(mu, mv)) continue;  // a p-curve's overshoot at the rim
      worst = std::max(worst, (s.evaluate(mu, mv) - vec(occt.Value(u, v))).norm());
    }
  return worst;
}

/// Distance of p from the analytic surface OCCT knows for the face (0 for others).
double off_analytic(const BRepAdaptor_Surface& a, const Vec3& p) {
  const gp_Pnt q(p.x(), p.y(), p.z());
  switch (a.GetType()) {
    case GeomAbs_Plane:
      return a.Plane().Distance(q);
    case GeomAbs_Cylinder:
      return std::fabs(gp_Lin(a.Cylinder().Axis()).Distance(q) - a.Cylinder().Radius());
    case GeomAbs_Sphere:
      return std::fabs(q.Distance(a.Sphere().Location()) - a.Sphere().Radius());
    case GeomAbs_Torus: {
      const gp_Torus t = a.Torus();
      const gp_Ax3& ax = t.Position();
      const gp_Vec d(ax.Location(), q);
      const double z = d.Dot(gp_Vec(ax.Direction()));
      const double rho = std::hypot(d.Dot(gp_Vec(ax.XDirection())), d.Dot(gp_Vec(ax.YDirection())));
      // R + r cos v may be negative (the far side of the axis for r > R).
      return std::min(std::fabs(std::hypot(rho - t.MajorRadius(), z) - t.MinorRadius()),
                      std::fabs(std::hypot(rho + t.MajorRadius(), z) - t.MinorRadius()));
    }
    case GeomAbs_Cone: {
      const gp_Cone c = a.Cone();
      const gp_Ax3& ax = c.Position();
      const gp_Vec d(ax.Location(), q);
      const double z = d.Dot(gp_Vec(ax.Direction()));
      const double rho = std::hypot(d.Dot(gp_Vec(ax.XDirection())), d.Dot(gp_Vec(ax.YDirection())));
      // Both nappes: the radius R + z tan(a) changes sign at the apex.
      return std::fabs((rho - std::fabs(c.RefRadius() + z * std::tan(c.SemiAngle()))) *
                       std::cos(c.SemiAngle()));
    }
    default:
      return 0.0;
  }
}

/// 3-D distance from x = S(uv) to the image on the surface of the nearest trim
/// segments (the four nearest in (u, v), each searched along its length).
double distance_to_trims(const ModelSurface& ms, const Vec2& uv, const Vec3& x) {
  const KnotVector &ku = ms.surface.knots_u(), &kv = ms.surface.knots_v();
  auto at = [&](const Vec2& a, const Vec2& b, double t) {
    return ms.surface.evaluate(std::clamp(a.x() + t * (b.x() - a.x()), ku.front(), ku.back()),
                               std::clamp(a.y() + t * (b.y() - a.y()), kv.front(), kv.back()));
  };
  std::vector<std::pair<double, std::pair<Vec2, Vec2>>> near;
  for (const TrimLoop& loop : ms.trims)
    for (std::size_t s = 0; s < loop.uv.size(); ++s) {
      const Vec2 a = loop.uv[s], b = loop.uv[(s + 1) % loop.uv.size()];
      const double len2 = (b - a).squaredNorm();
      const double t = len2 > 0 ? std::clamp((uv - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
      near.push_back({(a + t * (b - a) - uv).norm(), {a, b}});
    }
  std::partial_sort(near.begin(), near.begin() + std::min<std::size_t>(4, near.size()), near.end(),
                    [](const auto& p, const auto& q) { return p.first < q.first; });
  double best = 1e300;
  for (std::size_t i = 0; i < near.size() && i < 4; ++i) {
    const Vec2 a = near[i].second.first, b = near[i].second.second;
    double lo = 0, hi = 1, bt = 0, bd = 1e300;
    for (int k = 0; k <= 16; ++k) {
      const double d = (at(a, b, k / 16.0) - x).norm();
      if (d < bd) bd = d, bt = k / 16.0;
    }
    lo = std::max(0.0, bt - 1 / 16.0), hi = std::min(1.0, bt + 1 / 16.0);
    for (int k = 0; k < 40; ++k) {  // golden-section search near the best sample
      const double m1 = hi - 0.618 * (hi - lo), m2 = lo + 0.618 * (hi - lo);
      if ((at(a, b, m1) - x).norm() < (at(a, b, m2) - x).norm())
        hi = m2;
      else
        lo = m1;
    }
    best = std::min({best, bd, (at(a, b, 0.5 * (lo + hi)) - x).norm()});
  }
  return best;
}

/// For every face of a part: the mapping at a grid, and (for analytic faces) our
/// surface anywhere on its domain lying on OCCT's analytic surface.
void check_conversion(const std::string& path) {
  const OcctPart part = occt_read(path);
  const CadModel m = read_cad_model(path, *cad_format_for_path(path));
  REQUIRE(m.model.surfaces.size() == part.faces.size());
  const double L = part.diagonal;
  std::mt19937_64 rng(5);
  int analytic = 0, mapped = 0;
  for (std::size_t k = 0; k < part.faces.size(); ++k) {
    INFO(m.model.surfaces[k].origin);
    CHECK(mapping_error(m, part.faces[k], k, 8) <= 1e-9 * L);
    const BRepAdaptor_Surface a(part.faces[k], false);
    if (a.GetType() == GeomAbs_Plane || a.GetType() == GeomAbs_Cylinder ||
        a.GetType() == GeomAbs_Sphere || a.GetType() == GeomAbs_Torus ||
        a.GetType() == GeomAbs_Cone) {
      ++analytic;
      CHECK(m.faces[k].converted);
      const NurbsSurface& s = m.model.surfaces[k].surface;
      double worst = 0;
      for (int i = 0; i < 200; ++i) {
        const double u = uniform(rng, s.knots_u().front(), s.knots_u().back());
        const double v = uniform(rng, s.knots_v().front(), s.knots_v().back());
        worst = std::max(worst, off_analytic(a, s.evaluate(u, v)));
      }
      // Exact up to the rounding of the poles (an approximation would be ~1e-7 off).
      CHECK(worst <= 1e-12 * L);
    }
    if (!m.faces[k].u.identity() || !m.faces[k].v.identity()) ++mapped;
  }
  CHECK(analytic > 0);
  CHECK(mapped > 0);
}

}  // namespace

TEST_CASE("cad: faces in OCCT's order, with entity, type and orientation", "[cad]") {
  const std::string path = occt_data("step/linkrods.step");
  const OcctPart part = occt_read(path);
  const CadModel m = read_cad_model(path, CadFormat::Step);
  REQUIRE(m.model.surfaces.size() == 37);
  REQUIRE(part.faces.size() == 37);
  CHECK(m.model.units == "mm");
  int reversed = 0, complex_rational = 0;
  for (std::size_t k = 0; k < 37; ++k) {
    const ModelSurface& ms = m.model.surfaces[k];
    const CadFace& f = m.faces[k];
    INFO(ms.origin);
    CHECK(f.face == static_cast<int>(k));
    CHECK(ms.name == "face " + std::to_string(k));
    CHECK_THAT(ms.origin, Catch::StartsWith("STEP face " + std::to_string(k) + " (#"));
    CHECK_THAT(ms.origin, Catch::Contains(" ADVANCED_FACE): " + f.occt_type));
    // The type is OCCT's, of the face's own surface.
    Handle(Geom_Surface) s = BRep_Tool::Surface(part.faces[k]);
    while (auto t = Handle(Geom_RectangularTrimmedSurface)::DownCast(s)) s = t->BasisSurface();
    CHECK(f.occt_type == s->DynamicType()->Name());
    // Normals out of the solid: OCCT's reversed faces are flipped.
    CHECK(ms.flip_normal == (part.faces[k].Orientation() == TopAbs_REVERSED));
    reversed += ms.flip_normal;
    if (ms.origin.find("B_SPLINE_SURFACE_WITH_KNOTS+RATIONAL_B_SPLINE_SURFACE") !=
        std::string::npos) {
      ++complex_rational;
      CHECK(ms.surface.rational());
    }
  }
  CHECK(reversed > 0);
  // 16 of the 18 B-spline faces are rational complex entities (SOURCES.md).
  CHECK(complex_rational == 16);

  const CadModel hammer = read_cad_model(occt_data("iges/hammer.iges"), CadFormat::Iges);
  REQUIRE(hammer.model.surfaces.size() == 45);
  for (const ModelSurface& ms : hammer.model.surfaces) {
    CHECK_THAT(ms.origin, Catch::Matches("IGES face [0-9]+ \\(entity 128 at DE [0-9]+ in entity "
                                         "144 at DE [0-9]+\\): Geom_BSplineSurface"));
    CHECK(ms.trims.size() >= 1);
  }
}

TEST_CASE("cad: analytic faces are converted exactly, with the stated parameter maps", "[cad]") {
  SECTION("linkrods.step: planes, cylinders, tori") {
    check_conversion(occt_data("step/linkrods.step"));
  }
  SECTION("bottle.brep: a helical face winding twice around its cylinder") {
    check_conversion(occt_data("occ/bottle.brep"));
    const CadModel m = read_cad_model(occt_data("occ/bottle.brep"), CadFormat::Brep);
    double widest = 0;
    for (const ModelSurface& ms : m.model.surfaces)
      widest = std::max(widest, ms.surface.knots_u().back() - ms.surface.knots_u().front());
    CHECK(widest > 2 * 2 * M_PI - 1e-9);  // two whole turns in one B-spline
  }
  SECTION("screw.step") {
    check_conversion(occt_data("step/screw.step"));
  }
  if (have_shared_data()) {
    SECTION("Ventilator.stp: cones, revolutions, extrusions") {
      check_conversion(shared_data("Ventilator.stp"));
    }
    SECTION("ec_turbine-A.stp: sphere, periodic B-spline") {
      check_conversion(shared_data("ec_turbine-A.stp"));
    }
  }
}

TEST_CASE("cad: ParameterMap is the tangent-half-angle map of each rational arc", "[cad]") {
  ParameterMap id;
  CHECK(id.identity());
  CHECK(id.to_model(1.25) == 1.25);
  ParameterMap m;
  m.breaks = {0.0, 2 * M_PI / 3, 4 * M_PI / 3, 2 * M_PI};
  CHECK_FALSE(m.identity());
  for (double b : m.breaks) {
    CHECK(m.to_model(b) == Approx(b).margin(1e-15));  // equal at the knots
    CHECK(m.to_occt(b) == Approx(b).margin(1e-15));
  }
  double last = -1;
  for (int i = 0; i <= 600; ++i) {
    const double theta = 2 * M_PI * i / 600;
    const double t = m.to_model(theta);
    CHECK(t > last);  // increasing
    last = t;
    CHECK(m.to_occt(t) == Approx(theta).margin(1e-13));
  }
  // Inside a span it is not the angle: the middle of an arc maps to its middle, a
  // quarter does not.
  CHECK(m.to_model(M_PI / 3) == Approx(M_PI / 3).margin(1e-15));
  CHECK(std::fabs(m.to_model(M_PI / 6) - M_PI / 6) > 1e-3);
}

TEST_CASE("cad: solids from OCCT's primitives: exact faces, outward normals, labels", "[cad]") {
  const double R = 3.0;
  BRep_Builder b;
  TopoDS_Compound c;
  b.MakeCompound(c);
  b.Add(c, BRepPrimAPI_MakeSphere(gp_Pnt(1, 2, 3), R).Shape());
  b.Add(c, BRepPrimAPI_MakeTorus(gp_Ax2(gp_Pnt(20, 0, 0), gp_Dir(0, 0, 1)), 5.0, 1.5).Shape());
  b.Add(c, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 20, 0), gp_Dir(1, 1, 0)), 2.0, 7.0).Shape());
  b.Add(c, BRepPrimAPI_MakeCone(gp_Ax2(gp_Pnt(-20, 0, 0), gp_Dir(0, 0, 1)), 3.0, 1.0, 4.0).Shape());
  b.Add(c, BRepPrimAPI_MakeBox(gp_Pnt(0, -20, 0), 2.0, 3.0, 4.0).Shape());
  // A revolved B-spline profile and an extruded circle.
  TColgp_Array1OfPnt prof(1, 5);
  for (int i = 1; i <= 5; ++i) prof(i) = gp_Pnt(30 + 1.0 + 0.3 * std::sin(i), 0, i);
  const Handle(Geom_BSplineCurve) profile = GeomAPI_PointsToBSpline(prof).Curve();
  b.Add(c, BRepPrimAPI_MakeRevol(BRepBuilderAPI_MakeEdge(profile).Edge(),
                                 gp_Ax1(gp_Pnt(30, 0, 0), gp_Dir(0, 0, 1)))
               .Shape());
  b.Add(c,
        BRepPrimAPI_MakePrism(
            BRepBuilderAPI_MakeEdge(gp_Circ(gp_Ax2(gp_Pnt(0, 40, 0), gp_Dir(0, 0, 1)), 2.5)).Edge(),
            gp_Vec(0, 0, 3))
            .Shape());
  const std::string path = write_brep(c, "primitives.brep");
  check_conversion(path);

  const OcctPart part = occt_read(path);
  const CadModel m = read_cad_model(path, CadFormat::Brep);
  REQUIRE(m.model.surfaces.size() == part.faces.size());
  std::map<std::string, std::set<std::string>> labels;  // OCCT type -> our labels
  for (std::size_t k = 0; k < part.faces.size(); ++k) {
    const ModelSurface& ms = m.model.surfaces[k];
    const CadFace& f = m.faces[k];
    INFO(ms.origin);
    const BRepAdaptor_Surface a(part.faces[k], false);
    double u0, u1, v0, v1;
    BRepTools::UVBounds(part.faces[k], u0, u1, v0, v1);
    const double u = 0.5 * (u0 + u1), v = 0.5 * (v0 + v1);
    const double mu = f.u.to_model(u), mv = f.v.to_model(v);
    REQUIRE(inside_trims(ms, Vec2(mu, mv)));
    const SurfaceDerivatives d = ms.surface.derivatives(mu, mv);
    const Vec3 n = ms.flip_normal ? Vec3(-d.normal()) : d.normal();
    // Outward, by geometry alone: away from the centre, axis or core circle.
    Vec3 centre;
    switch (a.GetType()) {
      case GeomAbs_Sphere:
        centre = vec(a.Sphere().Location());
        break;
      case GeomAbs_Torus: {
        const gp_Torus t = a.Torus();
        const Vec3 o = vec(t.Location()), z = vec(gp_Pnt(t.Axis().Direction().XYZ()));
        Vec3 r = d.s - o - (d.s - o).dot(z) * z;
        centre = o + t.MajorRadius() * r.normalized();
        break;
      }
      default: {
        // The other solids are convex: away from their centre of mass.
        TopoDS_Shape solid;
        for (TopExp_Explorer s(part.shape, TopAbs_SOLID); s.More(); s.Next())
          for (TopExp_Explorer fx(s.Current(), TopAbs_FACE); fx.More(); fx.Next())
            if (fx.Current().IsSame(part.faces[k])) solid = s.Current();
        if (solid.IsNull()) continue;  // the open revolution / prism shells
        GProp_GProps g;
        BRepGProp::VolumeProperties(solid, g);
        centre = vec(g.CentreOfMass());
      }
    }
    CHECK(n.dot(d.s - centre) > 0);
    labels[f.occt_type].insert(to_string(classify_point(ms.surface, mu, mv, ms.flip_normal).label));
  }
  using S = std::set<std::string>;
  CHECK(labels["Geom_SphericalSurface"] == S{"convex"});
  CHECK(labels["Geom_Plane"] == S{"flat"});
  // The torus' middle sample is on the outer or inner half (convex or saddle).
  CHECK(labels["Geom_ToroidalSurface"].size() >= 1);
  CHECK((labels["Geom_ToroidalSurface"].count("convex") +
         labels["Geom_ToroidalSurface"].count("saddle")) == labels["Geom_ToroidalSurface"].size());
}

TEST_CASE("cad: trims are closed loops, outer CCW and holes CW, within the stated tolerance",
          "[cad]") {
  for (const std::string& path : {occt_data("step/linkrods.step"), occt_data("iges/hammer.iges")}) {
    INFO(path);
    const OcctPart part = occt_read(path);
    const CadReadOptions options;
    const CadModel m = read_cad_model(path, *cad_format_for_path(path), options);
    const double tol3 = options.trim_tolerance * m.diagonal;
    double worst_ratio = 0;
    int holes = 0;
    for (std::size_t k = 0; k < part.faces.size(); ++k) {
      const ModelSurface& ms = m.model.surfaces[k];
      const CadFace& f = m.faces[k];
      INFO(ms.origin);
      const TopoDS_Face fwd = TopoDS::Face(part.faces[k].Oriented(TopAbs_FORWARD));
      int wires = 0;
      for (TopExp_Explorer w(fwd, TopAbs_WIRE); w.More(); w.Next()) ++wires;
      REQUIRE(static_cast<int>(ms.trims.size()) == wires);
      int outers = 0;
      for (const TrimLoop& loop : ms.trims) {
        CHECK(loop.uv.size() >= 2);
        if (loop.outer) {
          ++outers;
          CHECK(signed_area(loop.uv) > 0);
        } else {
          ++holes;
          CHECK(signed_area(loop.uv) < 0);
        }
        for (const Vec2& p : loop.uv) CHECK(ms.surface.contains(p.x(), p.y()));
      }
      CHECK(outers == 1);
      CHECK(trimmed_uv_area(ms) > 0);
      // Every p-curve point, densely sampled, is within the tolerance of the
      // polyline (3-D, through the surface).
      for (TopExp_Explorer w(fwd, TopAbs_WIRE); w.More(); w.Next())
        for (BRepTools_WireExplorer e(TopoDS::Wire(w.Current()), fwd); e.More(); e.Next()) {
          double t0, t1;
          const Handle(Geom2d_Curve) pc = BRep_Tool::CurveOnSurface(e.Current(), fwd, t0, t1);
          for (int i = 1; i < 40; ++i) {
            const gp_Pnt2d q = pc->Value(t0 + (t1 - t0) * i / 40);
            const Vec2 uv(std::clamp(f.u.to_model(q.X()), ms.surface.knots_u().front(),
                                     ms.surface.knots_u().back()),
                          std::clamp(f.v.to_model(q.Y()), ms.surface.knots_v().front(),
                                     ms.surface.knots_v().back()));
            const Vec3 x = ms.surface.evaluate(uv.x(), uv.y());
            worst_ratio = std::max(worst_ratio, distance_to_trims(ms, uv, x) / tol3);
          }
        }
    }
    // The sampler probes three points per segment, so between probes a segment could
    // exceed the tolerance a little; measured: 0.96 (linkrods), 0.93 (hammer).
    CHECK(worst_ratio <= 1.1);
    std::printf("%s: worst trim deviation %.3f of the tolerance (%.3g)\n", path.c_str(),
                worst_ratio, tol3);
    CHECK(holes > 0);
  }
}

TEST_CASE("cad: trimmed (u, v) area matches a dense integration of the p-curves", "[cad]") {
  const std::string path = occt_data("step/linkrods.step");
  const OcctPart part = occt_read(path);
  const CadModel m = read_cad_model(path, CadFormat::Step);
  for (std::size_t k = 0; k < part.faces.size(); ++k) {
    const ModelSurface& ms = m.model.surfaces[k];
    const CadFace& f = m.faces[k];
    INFO(ms.origin);
    // Shoelace over 4000 points per edge, in model parameters.
    const TopoDS_Face fwd = TopoDS::Face(part.faces[k].Oriented(TopAbs_FORWARD));
    double area = 0;
    for (TopExp_Explorer w(fwd, TopAbs_WIRE); w.More(); w.Next()) {
      std::vector<Vec2> dense;
      for (BRepTools_WireExplorer e(TopoDS::Wire(w.Current()), fwd); e.More(); e.Next()) {
        double t0, t1;
        const Handle(Geom2d_Curve) pc = BRep_Tool::CurveOnSurface(e.Current(), fwd, t0, t1);
        if (e.Current().Orientation() == TopAbs_REVERSED) std::swap(t0, t1);
        for (int i = 0; i < 4000; ++i) {
          const gp_Pnt2d q = pc->Value(t0 + (t1 - t0) * i / 4000);
          dense.emplace_back(f.u.to_model(q.X()), f.v.to_model(q.Y()));
        }
      }
      area += signed_area(dense);
    }
    const KnotVector &ku = ms.surface.knots_u(), &kv = ms.surface.knots_v();
    const double box = (ku.back() - ku.front()) * (kv.back() - kv.front());
    CHECK(trimmed_uv_area(ms) == Approx(area).margin(1e-4 * box));
    CHECK(trimmed_uv_area(ms) <= box * (1 + 1e-12));
  }
}

TEST_CASE("cad: our trims classify points as OCCT's face classifier does", "[cad]") {
  // Analytic faces included: OCCT's (u, v) mapped to ours.
  const std::string path = occt_data("step/linkrods.step");
  const OcctPart part = occt_read(path);
  const CadModel m = read_cad_model(path, CadFormat::Step);
  int compared = 0, differ = 0, in = 0;
  for (std::size_t k = 0; k < part.faces.size(); ++k) {
    const ModelSurface& ms = m.model.surfaces[k];
    const CadFace& f = m.faces[k];
    double u0, u1, v0, v1;
    BRepTools::UVBounds(part.faces[k], u0, u1, v0, v1);
    for (int i = 0; i < 15; ++i)
      for (int j = 0; j < 15; ++j) {
        const double u = u0 + (u1 - u0) * (i + 0.5) / 15, v = v0 + (v1 - v0) * (j + 0.5) / 15;
        const TopAbs_State st =
            BRepClass_FaceClassifier(part.faces[k], gp_Pnt2d(u, v), Precision::Confusion()).State();
        if (st != TopAbs_IN && st != TopAbs_OUT) continue;
        ++compared;
        in += st == TopAbs_IN;
        differ += inside_trims(ms, Vec2(f.u.to_model(u), f.v.to_model(v))) != (st == TopAbs_IN);
      }
  }
  CHECK(compared > 5000);
  CHECK(in > 1000);
  CHECK(in < compared);  // the faces have holes and curved rims: both answers occur
  CHECK(differ == 0);
}

TEST_CASE("cad: unreadable, empty and unconvertible files are InputErrors", "[cad][malformed]") {
  const InputError missing = read_error("/nonexistent/part.step");
  CHECK(missing.place().empty());
  CHECK_THAT(missing.detail(), Catch::Contains("cannot open: No such file"));

  const std::filesystem::path dir = scratch() / "folder.stp";
  std::filesystem::create_directories(dir);
  CHECK_THAT(read_error(dir.string()).detail(), Catch::Contains("is a directory"));

  const std::string empty = (scratch() / "empty.step").string();
  std::ofstream(empty).close();
  const InputError e = read_error(empty);
  CHECK(e.place().empty());
  CHECK_THAT(e.detail(), Catch::Contains("not a readable STEP file"));

  const std::string junk = (scratch() / "junk.IGS").string();
  std::ofstream(junk) << "this is not IGES\n";
  CHECK_THAT(read_error(junk).what(), Catch::StartsWith(junk + ": "));

  const std::string brep = (scratch() / "junk.brep").string();
  std::ofstream(brep) << "DBRep_DrawableShape\nnonsense\n";
  CHECK_THAT(read_error(brep).detail(), Catch::Contains("BREP"));

  // A file without faces (OCCT's sample edge).
  CHECK_THAT(read_error(occt_data("occ/edge.brep")).detail(), Catch::Contains("holds no faces"));

  // Truncated STEP: the parser fails; nothing half-read comes back.
  {
    std::ifstream in(occt_data("step/linkrods.step"), std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string cut = (scratch() / "cut.step").string();
    std::ofstream(cut, std::ios::binary) << text.substr(0, text.size() * 2 / 5);
    const InputError t = read_error(cut);
    CHECK(t.file() == cut);
    CHECK_THAT(t.detail(), Catch::Contains("STEP"));
  }
}

TEST_CASE("cad: a face without an exact B-spline form fails with the face and the reason",
          "[cad][malformed]") {
  // Offsets of a freeform surface are not rational: no exact NURBS exists.
  TColgp_Array2OfPnt poles(1, 3, 1, 3);
  for (int i = 1; i <= 3; ++i)
    for (int j = 1; j <= 3; ++j) poles(i, j) = gp_Pnt(i, j, (i == 2 && j == 2) ? 1.0 : 0.0);
  const Handle(Geom_BezierSurface) bez = new Geom_BezierSurface(poles);
  BRep_Builder b;
  TopoDS_Compound c;
  b.MakeCompound(c);
  b.Add(c, BRepBuilderAPI_MakeFace(bez, Precision::Confusion()).Face());  // face 0: fine
  for (int i = 0; i < 3; ++i)
    b.Add(c, BRepBuilderAPI_MakeFace(new Geom_OffsetSurface(bez, 0.5 + i), Precision::Confusion())
                 .Face());
  const std::string path = write_brep(c, "offsets.brep");
  const InputError e = read_error(path);
  CHECK(e.place() == "face 1");
  CHECK_THAT(e.detail(), Catch::Contains("Geom_OffsetSurface"));
  CHECK_THAT(e.detail(), Catch::Contains("no exact rational B-spline form"));
  CHECK_THAT(e.detail(), Catch::Contains("2 more faces cannot be converted: face 2: "));

  // An offset of an elementary surface is elementary: converted.
  const Handle(Geom_Plane) plane = new Geom_Plane(gp_Pln());
  TopoDS_Compound ok;
  b.MakeCompound(ok);
  b.Add(ok, BRepBuilderAPI_MakeFace(bez, Precision::Confusion()).Face());
  b.Add(ok, BRepBuilderAPI_MakeFace(
                new Geom_OffsetSurface(
                    new Geom_RectangularTrimmedSurface(plane, 0.0, 1.0, 0.0, 2.0), 2.0),
                Precision::Confusion())
                .Face());
  const CadModel m = read_cad_model(write_brep(ok, "plane_offset.brep"), CadFormat::Brep);
  REQUIRE(m.model.surfaces.size() == 2);
  CHECK_THAT(m.faces[1].occt_type, Catch::StartsWith("Geom_OffsetSurface (= Geom_Plane)"));
  CHECK(m.model.surfaces[1].surface.evaluate(0.5, 1.0).z() == Approx(2.0));
  CHECK(m.faces[0].converted);  // the Bezier face, exactly
  CHECK(m.model.surfaces[0].surface.evaluate(0.5, 0.5).z() ==
        Approx(bez->Value(0.5, 0.5).Z()).margin(1e-15));

  // An infinite plane without wires has no finite NURBS.
  TopoDS_Compound inf;
  b.MakeCompound(inf);
  b.Add(inf, BRepBuilderAPI_MakeFace(gp_Pln()).Face());
  const InputError u = read_error(write_brep(inf, "infinite.brep"));
  CHECK(u.place() == "face 0");
  CHECK_THAT(u.detail(), Catch::Contains("unbounded"));
}

TEST_CASE("cad: located faces keep OCCT's parameters", "[cad]") {
  // The reader converts the untransformed surface and moves the B-spline's poles,
  // which keeps the parameters for any affine map.
  BRep_Builder b;
  TopoDS_Compound c;
  b.MakeCompound(c);
  gp_Trsf r;
  r.SetRotation(gp_Ax1(gp_Pnt(1, -2, 0.5), gp_Dir(1, 2, 3)), 0.7);
  gp_Trsf t;
  t.SetTranslation(gp_Vec(10, 20, 30));
  b.Add(c, BRepPrimAPI_MakeBox(1.0, 2.0, 3.0).Shape().Moved(TopLoc_Location(t * r)));
  b.Add(c, BRepPrimAPI_MakeSphere(2.0).Shape().Moved(TopLoc_Location(r)));
  const std::string path = write_brep(c, "located.brep");
  const OcctPart part = occt_read(path);
  const CadModel m = read_cad_model(path, CadFormat::Brep);
  REQUIRE(m.model.surfaces.size() == 7);
  int located = 0;
  for (std::size_t k = 0; k < 7; ++k) {
    located += !part.faces[k].Location().IsIdentity();
    CHECK(mapping_error(m, part.faces[k], k, 6) <= 1e-12 * part.diagonal);
  }
  CHECK(located == 7);
}
