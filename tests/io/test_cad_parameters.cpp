// OCCT's own (u, v) of a face, its bounds included, against regionmill: every point
// OCCT puts on a face is accepted (mapped through the face's ParameterMap and checked
// against the surface's domain, as `classify --points` checks it), names the point
// OCCT evaluates there, and classifies; OCCT's bounds land exactly on the domain's
// ends; points beyond OCCT's range are still refused.
//
// OCCT's range of a face: BRepTools::UVBounds, within the surface's own parameter
// range where the surface is not periodic (p-curves overshoot a B-spline's knots or a
// sphere's poles by their tolerance; OCCT's surface does not go on there).
#include <BRepAdaptor_Surface.hxx>
#include <BRepClass_FaceClassifier.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Precision.hxx>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <regionmill/classification/point_classifier.h>
#include <regionmill/io/cad_reader.h>
#include "apps/cli_runner.h"
#include "cad_oracle.h"

using namespace regionmill;
using namespace regionmill::test;

namespace {

/// OCCT's range of a face in (u, v) (see the file comment).
struct OcctRange {
  double u0, u1, v0, v1;
  bool periodic_u, periodic_v;
};

OcctRange occt_range(const TopoDS_Face& face) {
  OcctRange r{};
  BRepTools::UVBounds(face, r.u0, r.u1, r.v0, r.v1);
  const BRepAdaptor_Surface a(face, false);
  r.periodic_u = a.IsUPeriodic();
  r.periodic_v = a.IsVPeriodic();
  if (!r.periodic_u) {
    r.u0 = std::max(r.u0, a.FirstUParameter());
    r.u1 = std::min(r.u1, a.LastUParameter());
  }
  if (!r.periodic_v) {
    r.v0 = std::max(r.v0, a.FirstVParameter());
    r.v1 = std::min(r.v1, a.LastVParameter());
  }
  return r;
}

/// n values from lo to hi, the ends exactly lo and hi.
std::vector<double> steps(double lo, double hi, int n) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i)
    t.push_back(i == 0 ? lo : i == n - 1 ? hi : lo + (hi - lo) * i / (n - 1));
  return t;
}

Vec3 vec(const gp_Pnt& p) {
  return {p.X(), p.Y(), p.Z()};
}

/// The B-spline behind a face of OCCT's, or null.
Handle(Geom_BSplineSurface) face_bspline(const TopoDS_Face& face) {
  Handle(Geom_Surface) s = BRep_Tool::Surface(face);
  while (const auto t = Handle(Geom_RectangularTrimmedSurface)::DownCast(s)) s = t->BasisSurface();
  return Handle(Geom_BSplineSurface)::DownCast(s);
}

std::string text(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

struct Tally {
  int faces = 0, grid = 0, in_face = 0, refused = 0, bounds = 0, bounds_refused = 0;
  int end_mismatch = 0;      ///< OCCT bound that should be a domain end but maps elsewhere
  int outside_accepted = 0;  ///< point beyond OCCT's range taken into the domain
  int knot_mismatch = 0;     ///< B-spline face whose domain is not OCCT's knot range
  double worst = 0;          ///< largest 3-D distance to OCCT's point, over the diagonal
  std::vector<std::string> failures;
};

void note(Tally& t, const std::string& s) {
  if (t.failures.size() < 12) t.failures.push_back(s);
}

/// One direction of a face: OCCT's bounds [lo, hi] must map exactly onto the domain's
/// ends wherever the domain was built from them, and a point beyond such a bound
/// must be refused.
void check_direction(Tally& t, const std::string& where, const ParameterMap& map,
                     const KnotVector& k, double lo, double hi, bool converted, bool spline_lo,
                     bool spline_hi) {
  const double w = hi - lo;
  struct End {
    double bound, end, dir;
    bool spline_end;
  };
  for (const End& e : {End{lo, k.front(), -1.0, spline_lo}, End{hi, k.back(), 1.0, spline_hi}}) {
    // A converted face's domain ends where the face does (or, all the way round, a
    // rounding of the file away); a B-spline face's is the B-spline's.
    const bool at_end =
        converted ? std::fabs(map.to_occt(e.end) - e.bound) <= 1e-9 * w : e.spline_end;
    if (!at_end) continue;
    // An angle's bound is OCCT's, so its image is the domain's end; the identity
    // keeps it as it is (inside the domain: the grid checks that).
    if (!map.identity() && map.to_model(e.bound) != e.end) {
      ++t.end_mismatch;
      note(t, where + ": OCCT bound " + text(e.bound) + " maps to " + text(map.to_model(e.bound)) +
                  ", not the domain end " + text(e.end));
    }
    // A hundredth of the face's width beyond: outside OCCT's range, and refused.
    const double out = e.bound + e.dir * 1e-2 * w;
    if (k.contains(map.to_model(out))) {
      ++t.outside_accepted;
      note(t, where + ": " + text(out) + ", beyond OCCT's bound " + text(e.bound) +
                  ", is taken into the domain as " + text(map.to_model(out)));
    }
  }
}

Tally check_part(const std::string& path, int n) {
  Tally t;
  const OcctPart part = occt_read(path);
  const CadModel m = read_cad_model(path, *cad_format_for_path(path));
  REQUIRE(m.model.surfaces.size() == part.faces.size());
  const double tol = 1e-9 * m.diagonal;
  for (std::size_t k = 0; k < part.faces.size(); ++k) {
    const TopoDS_Face& face = part.faces[k];
    const ModelSurface& ms = m.model.surfaces[k];
    const CadFace& f = m.faces[k];
    const NurbsSurface& s = ms.surface;
    const std::string where = "face " + std::to_string(k) + " (" + f.occt_type + ")";
    ++t.faces;
    const OcctRange r = occt_range(face);
    const BRepAdaptor_Surface occt(face, false);

    // A B-spline face keeps the B-spline's own knot range, bit for bit (unless a
    // periodic B-spline had to move off its base period to hold the face).
    bool end_u0 = false, end_u1 = false, end_v0 = false, end_v1 = false;
    if (const Handle(Geom_BSplineSurface) bs = face_bspline(face); !bs.IsNull() && !f.converted) {
      double a0, a1, b0, b1;
      bs->Bounds(a0, a1, b0, b1);
      const bool moved_u = bs->IsUPeriodic() && (r.u0 < a0 || r.u1 > a1),
                 moved_v = bs->IsVPeriodic() && (r.v0 < b0 || r.v1 > b1);
      if ((!moved_u && (s.knots_u().front() != a0 || s.knots_u().back() != a1)) ||
          (!moved_v && (s.knots_v().front() != b0 || s.knots_v().back() != b1))) {
        ++t.knot_mismatch;
        note(t, where + ": domain [" + text(s.knots_u().front()) + ", " + text(s.knots_u().back()) +
                    "] x [" + text(s.knots_v().front()) + ", " + text(s.knots_v().back()) +
                    "], OCCT's knots [" + text(a0) + ", " + text(a1) + "] x [" + text(b0) + ", " +
                    text(b1) + "]");
      }
      end_u0 = r.u0 == a0 && !moved_u;
      end_u1 = r.u1 == a1 && !moved_u;
      end_v0 = r.v0 == b0 && !moved_v;
      end_v1 = r.v1 == b1 && !moved_v;
    }
    check_direction(t, where + " u", f.u, s.knots_u(), r.u0, r.u1, f.converted, end_u0, end_u1);
    check_direction(t, where + " v", f.v, s.knots_v(), r.v0, r.v1, f.converted, end_v0, end_v1);

    PointClassifier classifier(s, ms.flip_normal);
    const std::vector<double> us = steps(r.u0, r.u1, n), vs = steps(r.v0, r.v1, n);
    for (std::size_t i = 0; i < us.size(); ++i)
      for (std::size_t j = 0; j < vs.size(); ++j) {
        const double u = us[i], v = vs[j];
        ++t.grid;
        const TopAbs_State st =
            BRepClass_FaceClassifier(face, gp_Pnt2d(u, v), Precision::Confusion()).State();
        if (st != TopAbs_IN && st != TopAbs_ON) continue;
        ++t.in_face;
        const bool bound = i == 0 || j == 0 || i + 1 == us.size() || j + 1 == vs.size();
        t.bounds += bound;
        const double mu = f.u.to_model(u), mv = f.v.to_model(v);
        // What `classify --points` checks before it classifies anything.
        if (!s.contains(mu, mv)) {
          ++t.refused;
          t.bounds_refused += bound;
          note(t, where + ": OCCT (u, v) = (" + text(u) + ", " + text(v) + ") -> (" + text(mu) +
                      ", " + text(mv) + ") is outside the domain [" + text(s.knots_u().front()) +
                      ", " + text(s.knots_u().back()) + "] x [" + text(s.knots_v().front()) + ", " +
                      text(s.knots_v().back()) + "]");
          continue;
        }
        const double d = (s.evaluate(mu, mv) - vec(occt.Value(u, v))).norm();
        t.worst = std::max(t.worst, d / m.diagonal);
        if (!(d <= tol))
          note(t,
               where + ": at OCCT (u, v) = (" + text(u) + ", " + text(v) + ") off by " + text(d));
        classifier.classify(mu, mv);  // must not throw
      }
  }
  std::printf(
      "%s: %d faces, %d of %d grid points in the face, %d on OCCT's bounds; refused %d (%d on "
      "the bounds); bounds off the domain ends %d; outside points accepted %d; B-spline "
      "domains off OCCT's knots %d; worst 3-D error %.3g of the diagonal\n",
      path.c_str(), t.faces, t.in_face, t.grid, t.bounds, t.refused, t.bounds_refused,
      t.end_mismatch, t.outside_accepted, t.knot_mismatch, t.worst);
  for (const std::string& s : t.failures) std::printf("  %s\n", s.c_str());
  return t;
}

void check_all(const Tally& t) {
  CHECK(t.in_face > 0);
  CHECK(t.bounds > 0);
  CHECK(t.refused == 0);
  CHECK(t.end_mismatch == 0);
  CHECK(t.outside_accepted == 0);
  CHECK(t.knot_mismatch == 0);
  CHECK(t.worst <= 1e-9);
}

}  // namespace

TEST_CASE("cad parameters: OCCT's (u, v) at and inside a face's bounds are accepted, OCCT's points",
          "[cad][cad_parameters]") {
  SECTION("linkrods.step") {
    check_all(check_part(occt_data("step/linkrods.step"), 5));
  }
  SECTION("hammer.iges") {
    check_all(check_part(occt_data("iges/hammer.iges"), 5));
  }
  SECTION("bearing.iges") {
    check_all(check_part(occt_data("iges/bearing.iges"), 5));
  }
}

TEST_CASE("cad parameters: the parts of ../shared/data", "[cad][cad_parameters][shared]") {
  for (const char* name : {"Ventilator.stp", "ec_turbine-A.stp", "splinecage.stp"}) {
    const std::string path = shared_data(name);
    if (!std::filesystem::exists(path)) {
      WARN(path << " not found: not checked");
      continue;
    }
    INFO(path);
    check_all(check_part(path, 5));
  }
}

TEST_CASE("cad parameters: a B-spline face ends at OCCT's last knot, bit for bit",
          "[cad][cad_parameters]") {
  const std::string path = occt_data("step/linkrods.step");
  const OcctPart part = occt_read(path);
  const CadModel m = read_cad_model(path, CadFormat::Step);
  const TopoDS_Face& face = part.faces[12];
  const NurbsSurface& s = m.model.surfaces[12].surface;
  const ParameterMap& map = m.faces[12].v;
  const Handle(Geom_BSplineSurface) bs = face_bspline(face);
  REQUIRE(!bs.IsNull());
  double a0, a1, b0, b1, u0, u1, v0, v1;
  bs->Bounds(a0, a1, b0, b1);
  BRepTools::UVBounds(face, u0, u1, v0, v1);
  CHECK(s.knots_v().front() == b0);
  CHECK(s.knots_v().back() == b1);
  CHECK(v1 == b1);  // the face reaches the last knot
  const double u = 0.5 * (u0 + u1);
  CHECK(s.contains(u, map.to_model(v1)));
  // A grid's last line computed as v0 + (v1 - v0) rounds 57 units in the last
  // place past OCCT's bound (-0.0030523126934379752 for -0.003052312693438):
  // beyond the B-spline's knots, so outside OCCT's range too, and refused.
  const double rounded = v0 + (v1 - v0);
  CHECK(rounded > b1);
  CHECK_FALSE(s.contains(u, map.to_model(rounded)));
}

TEST_CASE("cad parameters: classify --points takes OCCT's bound points and refuses one beyond",
          "[cad][cad_parameters][apps]") {
  const std::string path = occt_data("step/linkrods.step");
  const OcctPart part = occt_read(path);
  const CadModel m = read_cad_model(path, CadFormat::Step);
  // On a B-spline face (12) a point on OCCT's upper v bound; on a torus face (27)
  // one on its lower u bound, whose image used to miss the domain's end. The CSV
  // names model parameters: OCCT's own at those bounds.
  struct Pick {
    int face = -1;
    double u = 0, v = 0, mu = 0, mv = 0;
  };
  auto pick = [&](int k, bool along_u) {
    const TopoDS_Face& face = part.faces[static_cast<std::size_t>(k)];
    const CadFace& f = m.faces[static_cast<std::size_t>(k)];
    const OcctRange r = occt_range(face);
    std::vector<double> ts = along_u ? steps(r.u0, r.u1, 5) : steps(r.v0, r.v1, 5);
    std::rotate(ts.begin() + 1, ts.end() - 1, ts.end());  // the bounds first
    for (double t : ts) {
      const double u = along_u ? t : r.u0, v = along_u ? r.v1 : t;
      const TopAbs_State st =
          BRepClass_FaceClassifier(face, gp_Pnt2d(u, v), Precision::Confusion()).State();
      if (st == TopAbs_IN || st == TopAbs_ON)
        return Pick{k, u, v, f.u.to_model(u), f.v.to_model(v)};
    }
    return Pick{};
  };
  REQUIRE(m.faces[12].occt_type == "Geom_BSplineSurface");
  REQUIRE(m.faces[27].occt_type == "Geom_ToroidalSurface");
  const Pick spline = pick(12, true), angle = pick(27, false);
  REQUIRE(spline.face >= 0);
  REQUIRE(angle.face >= 0);
  CHECK(spline.mv == spline.v);
  CHECK(angle.mu == angle.u);
  CHECK(angle.mu == m.model.surfaces[27].surface.knots_u().front());
  std::string csv = "surface,u,v\n";
  for (const Pick& p : {spline, angle})
    csv += std::to_string(p.face) + "," + text(p.mu) + "," + text(p.mv) + "\n";
  const std::string points = scratch().write("bound_points.csv", csv);
  const CliResult r = run_cli({"classify", path, "--points", points, "--quiet"});
  INFO(csv << r.err);
  REQUIRE(r.status == 0);
  std::istringstream lines(r.out);
  std::string line;
  std::getline(lines, line);  // header
  for (const Pick& p : {spline, angle}) {
    REQUIRE(std::getline(lines, line));
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    REQUIRE(cells.size() == 9);
    CHECK(std::stoi(cells[0]) == p.face);
    CHECK(std::stod(cells[1]) == p.mu);
    CHECK(std::stod(cells[2]) == p.mv);
    const Vec3 x(std::stod(cells[3]), std::stod(cells[4]), std::stod(cells[5]));
    const gp_Pnt q =
        BRepAdaptor_Surface(part.faces[static_cast<std::size_t>(p.face)], false).Value(p.u, p.v);
    CHECK((x - vec(q)).norm() <= 1e-9 * m.diagonal);
  }
  // Beyond OCCT's bound by a billionth of the face: the domain error, nothing written.
  const OcctRange sr = occt_range(part.faces[static_cast<std::size_t>(spline.face)]);
  const double beyond = sr.v1 + 1e-9 * (sr.v1 - sr.v0);
  const std::string out =
      scratch().write("beyond_points.csv", "surface,u,v\n" + std::to_string(spline.face) + "," +
                                               text(spline.u) + "," + text(beyond) + "\n");
  const CliResult bad = run_cli({"classify", path, "--points", out, "--quiet"});
  CHECK(bad.status == 2);
  CHECK(bad.out.empty());
  CHECK_THAT(bad.err, Catch::Contains("line 2") && Catch::Contains("is outside the domain"));
}

TEST_CASE("cad parameters: classify --points reads OCCT's angles on converted faces",
          "[cad][cad_parameters][apps]") {
  // Inside a converted face the rational parameter and OCCT's angle differ (they agree at
  // the knots only): a row in OCCT's (u, v) must name OCCT's point, through the face's map.
  const std::string path = occt_data("step/linkrods.step");
  const OcctPart part = occt_read(path);
  const CadModel m = read_cad_model(path, CadFormat::Step);
  std::string csv = "surface,u,v\n";
  std::vector<std::pair<int, gp_Pnt>> expect;
  int differ = 0;
  for (std::size_t k = 0; k < part.faces.size() && expect.size() < 12; ++k) {
    if (!m.faces[k].converted) continue;
    const OcctRange r = occt_range(part.faces[k]);
    for (double f : {0.31, 0.5, 0.69}) {
      const double u = r.u0 + f * (r.u1 - r.u0), v = r.v0 + (1 - f) * (r.v1 - r.v0);
      const TopAbs_State st =
          BRepClass_FaceClassifier(part.faces[k], gp_Pnt2d(u, v), Precision::Confusion()).State();
      if (st != TopAbs_IN) continue;
      differ += m.faces[k].u.to_model(u) != u || m.faces[k].v.to_model(v) != v;
      csv += std::to_string(k) + "," + text(u) + "," + text(v) + "\n";
      expect.emplace_back(static_cast<int>(k),
                          BRepAdaptor_Surface(part.faces[k], false).Value(u, v));
      break;
    }
  }
  REQUIRE(expect.size() >= 4);
  REQUIRE(differ >= 2);  // else the case would not tell the two readings apart
  const std::string points = scratch().write("occt_angle_points.csv", csv);
  const CliResult r = run_cli({"classify", path, "--points", points, "--quiet"});
  INFO(csv << r.err);
  REQUIRE(r.status == 0);
  const Csv out(r.out);
  REQUIRE(out.size() == expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i) {
    CHECK(out.at(i, "surface") == std::to_string(expect[i].first));
    const Vec3 x(out.number(i, "x"), out.number(i, "y"), out.number(i, "z"));
    CHECK((x - vec(expect[i].second)).norm() <= 1e-9 * part.diagonal);
  }
}
