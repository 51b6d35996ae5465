// The CAD reader against OCCT itself, on every B-spline face of the sample parts:
// the same 3-D point at the same (surface, u, v), and our certified sign of the
// Gaussian curvature against OCCT's GeomLProp_SLProps.
//
// Agreement rule: wherever OCCT's |K| L^2 > 1e-8 (L = the part's bounding-box
// diagonal) the signs must agree. Below that, a disagreement is allowed only where
// we say parabolic / developable / flat / degenerate (K = 0 exactly), or where an
// exact rational evaluation of kappa (point_numerators<Exact>) confirms our sign,
// i.e. OCCT's double arithmetic got the sign (or the normal) wrong.
#include <BRepAdaptor_Surface.hxx>
#include <BRepClass_FaceClassifier.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <GeomAbs_SurfaceType.hxx>
#include <GeomLProp_SLProps.hxx>
#include <Precision.hxx>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <map>
#include <sstream>

#include <regionmill/classification/point_classifier.h>
#include <regionmill/classification/point_curvature.h>
#include <regionmill/io/cad_reader.h>
#include <regionmill/io/surface_reader.h>
#include <regionmill/kernel/trim_loops.h>
#include "cad_oracle.h"

using namespace regionmill;
using namespace regionmill::test;

namespace {

constexpr double kStrongK = 1e-8;  ///< |K| L^2 above this: signs must agree

struct Tally {
  int faces = 0, bspline_faces = 0, samples = 0, inside = 0;
  int positive = 0, negative = 0, zero = 0;  ///< our certified sign of K at inside points
  int strong = 0;                            ///< |K| L^2 > kStrongK: agreed
  int weak_agree = 0;                        ///< below: same sign as OCCT
  int ours_zero = 0;           ///< below, disagreeing: we say K = 0 exactly (or n = 0)
  int occt_wrong = 0;          ///< below, disagreeing: the exact evaluation confirms our sign
  int occt_undefined = 0;      ///< OCCT: curvature undefined; exact: n != 0, our sign confirmed
  int exact_certificates = 0;  ///< labels that needed the exact stage
  int trim_disagree = 0, trim_compared = 0;  ///< our polygons vs OCCT's classifier
  double max_point_error = 0;                ///< relative to L
  double min_strong_scale = 1e300;
  std::vector<std::string> failures;  ///< unexplained disagreements
};

int sign_of_k(double k) {
  return k > 0 ? 1 : (k < 0 ? -1 : 0);
}

bool zero_label(SurfaceLabel l) {
  return l == SurfaceLabel::Parabolic || l == SurfaceLabel::Developable ||
         l == SurfaceLabel::Flat || l == SurfaceLabel::Degenerate;
}

/// Samples an n x n grid (cell centres) over each B-spline face's (u, v) bounds.
Tally compare_part(const std::string& path, int n) {
  const OcctPart occt = occt_read(path);
  const CadModel ours = read_cad_model(path, *cad_format_for_path(path));
  Tally t;
  t.faces = static_cast<int>(occt.faces.size());
  REQUIRE(ours.model.surfaces.size() == occt.faces.size());
  const double L = occt.diagonal;
  // The reader's tolerances use OCCT's (slightly padded) box of the same part.
  CHECK(ours.diagonal >= L * (1 - 1e-9));
  CHECK(ours.diagonal <= L * 1.1);
  for (std::size_t k = 0; k < occt.faces.size(); ++k) {
    const TopoDS_Face& face = occt.faces[k];
    const BRepAdaptor_Surface adaptor(face, false);
    if (adaptor.GetType() != GeomAbs_BSplineSurface) continue;
    ++t.bspline_faces;
    const ModelSurface& ms = ours.model.surfaces[k];
    const CadFace& info = ours.faces[k];
    INFO(path << " face " << k << ": " << ms.origin);
    REQUIRE(info.face == static_cast<int>(k));
    REQUIRE(info.occt_type == "Geom_BSplineSurface");
    REQUIRE(!info.converted);
    // B-spline faces keep OCCT's parameters exactly.
    REQUIRE(info.u.identity());
    REQUIRE(info.v.identity());
    CHECK(ms.flip_normal == (face.Orientation() == TopAbs_REVERSED));

    GeomLProp_SLProps props(BRep_Tool::Surface(face), 2, Precision::Confusion());
    PointClassifier classifier(ms.surface, ms.flip_normal);
    double u0, u1, v0, v1;
    BRepTools::UVBounds(face, u0, u1, v0, v1);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double u = u0 + (u1 - u0) * (i + 0.5) / n, v = v0 + (v1 - v0) * (j + 0.5) / n;
        ++t.samples;
        const BRepClass_FaceClassifier where(face, gp_Pnt2d(u, v), Precision::Confusion());
        const TopAbs_State state = where.State();
        if (state == TopAbs_IN || state == TopAbs_OUT) {
          ++t.trim_compared;
          if (inside_trims(ms, Vec2(u, v)) != (state == TopAbs_IN)) ++t.trim_disagree;
        }
        if (state != TopAbs_IN) continue;
        ++t.inside;
        REQUIRE(ms.surface.contains(u, v));

        // Same (surface, u, v), same point.
        const gp_Pnt p = adaptor.Value(u, v);
        const double dev = (ms.surface.evaluate(u, v) - Vec3(p.X(), p.Y(), p.Z())).norm() / L;
        t.max_point_error = std::max(t.max_point_error, dev);

        const PointLabel label = classifier.classify(u, v);
        const CertifiedSign ks = classifier.kappa_sign(u, v);
        const int ours_sign = static_cast<int>(ks.sign);
        if (label.certificate == Certificate::Exact) ++t.exact_certificates;
        (ours_sign > 0 ? t.positive : ours_sign < 0 ? t.negative : t.zero) += 1;
        // The label follows the sign.
        if (ours_sign > 0)
          CHECK((label.label == SurfaceLabel::Convex || label.label == SurfaceLabel::Concave));
        if (ours_sign < 0) CHECK(label.label == SurfaceLabel::Saddle);

        props.SetParameters(u, v);
        const bool defined = props.IsCurvatureDefined();
        const double K = defined ? props.GaussianCurvature() : 0.0;
        const double scale = std::fabs(K) * L * L;
        std::ostringstream at;
        at << "face " << k << " (u, v) = (" << u << ", " << v << "): OCCT K = " << K
           << (defined ? "" : " (undefined)") << ", ours " << to_string(label.label) << " sign "
           << ours_sign;
        if (defined && scale > kStrongK) {
          t.min_strong_scale = std::min(t.min_strong_scale, scale);
          if (ours_sign == sign_of_k(K))
            ++t.strong;
          else
            t.failures.push_back("strong disagreement at " + at.str());
          continue;
        }
        if (defined && ours_sign == sign_of_k(K)) {
          ++t.weak_agree;
          continue;
        }
        if (zero_label(label.label)) {
          ++t.ours_zero;
          continue;
        }
        // Prove our sign in exact rational arithmetic, from scratch.
        const PointNumerators<Exact> e = point_numerators<Exact>(ms.surface, u, v);
        const int exact_sign = static_cast<int>(sign_of(e.kappa));
        const bool normal_nonzero =
            !(CGAL::is_zero(e.n[0]) && CGAL::is_zero(e.n[1]) && CGAL::is_zero(e.n[2]));
        if (exact_sign != ours_sign || !normal_nonzero) {
          t.failures.push_back("exact evaluation contradicts us at " + at.str());
        } else {
          (defined ? t.occt_wrong : t.occt_undefined) += 1;
        }
      }
  }
  std::printf(
      "%s: %d faces, %d B-spline; %d samples, %d inside the trims; certified K>0 %d, K<0 %d, "
      "K=0 %d (exact stage %d); vs OCCT: %d strong agreements (|K|L^2 > 1e-8, smallest %.3g), %d "
      "weak agreements, %d where we say K = 0 exactly, %d where exact arithmetic shows OCCT's "
      "sign wrong, %d where OCCT has no curvature but n != 0; max point error %.3g L; trims vs "
      "OCCT classifier %d of %d differ\n",
      path.c_str(), t.faces, t.bspline_faces, t.samples, t.inside, t.positive, t.negative, t.zero,
      t.exact_certificates, t.strong, t.min_strong_scale, t.weak_agree, t.ours_zero, t.occt_wrong,
      t.occt_undefined, t.max_point_error, t.trim_disagree, t.trim_compared);
  return t;
}

void check_common(const Tally& t, int min_inside) {
  for (std::size_t i = 0; i < t.failures.size() && i < 10; ++i) UNSCOPED_INFO(t.failures[i]);
  CHECK(t.failures.empty());
  CHECK(t.inside >= min_inside);
  CHECK(t.strong > 0);
  // The mapping is proven, not assumed.
  CHECK(t.max_point_error < 1e-9);
  // Our trim polygons and OCCT's classifier: sample points differ only where one
  // lies within the polyline tolerance of an edge (a handful per part).
  CHECK(t.trim_disagree <= std::max(2, t.trim_compared / 500));
}

}  // namespace

TEST_CASE("cad vs OCCT: linkrods.step (rational complex entities)", "[cad][occt]") {
  const Tally t = compare_part(occt_data("step/linkrods.step"), 9);
  CHECK(t.faces == 37);
  CHECK(t.bspline_faces == 18);
  check_common(t, 500);
  CHECK(t.positive > 0);
  CHECK(t.negative > 0);
}

TEST_CASE("cad vs OCCT: hammer.iges (128 inside 144, bounding box 4e4)", "[cad][occt]") {
  const Tally t = compare_part(occt_data("iges/hammer.iges"), 9);
  CHECK(t.faces == 45);
  CHECK(t.bspline_faces == 45);
  check_common(t, 1000);
  CHECK(t.positive > 0);
  CHECK(t.negative > 0);
}

TEST_CASE("cad vs OCCT: bearing.iges (213 trimmed surfaces, bounding box 0.16)", "[cad][occt]") {
  const Tally t = compare_part(occt_data("iges/bearing.iges"), 9);
  CHECK(t.faces == 213);
  CHECK(t.bspline_faces == 213);
  check_common(t, 8000);
  CHECK(t.positive > 1000);
  CHECK(t.negative > 1000);
}

TEST_CASE("cad vs OCCT: the parts in ../shared/data", "[cad][occt][shared]") {
  if (!have_shared_data()) {
    WARN(
        "../shared/data not beside the source tree: Ventilator, ec_turbine, splinecage not "
        "compared");
    return;
  }
  SECTION("Ventilator.stp: 305 faces, 189 freeform") {
    const Tally t = compare_part(shared_data("Ventilator.stp"), 7);
    CHECK(t.faces == 305);
    CHECK(t.bspline_faces == 189);
    check_common(t, 3000);
    CHECK(t.positive > 500);
    CHECK(t.negative > 500);
  }
  SECTION("ec_turbine-A.stp: rational blades, a v-periodic C1 face") {
    const Tally t = compare_part(shared_data("ec_turbine-A.stp"), 9);
    CHECK(t.faces == 53);
    CHECK(t.bspline_faces == 31);
    check_common(t, 1000);
    CHECK(t.positive > 0);
    CHECK(t.negative > 0);
  }
  SECTION("splinecage.stp: ruled faces, so K <= 0 everywhere") {
    const Tally t = compare_part(shared_data("splinecage.stp"), 9);
    CHECK(t.faces == 4);
    CHECK(t.bspline_faces == 4);
    check_common(t, 100);
    CHECK(t.positive == 0);
    CHECK(t.negative > 0);
  }
}

TEST_CASE("cad: splinecage.stp never gets a certified convex or concave label", "[cad][shared]") {
  if (!have_shared_data()) {
    WARN("../shared/data not beside the source tree: splinecage not checked");
    return;
  }
  const Model m = read_model(shared_data("splinecage.stp"));
  REQUIRE(m.surfaces.size() == 4);
  int saddle = 0, total = 0;
  for (const ModelSurface& ms : m.surfaces) {
    // Degree 1 in u: a ruled surface, whose Gaussian curvature cannot be positive.
    CHECK(ms.surface.degree_u() == 1);
    PointClassifier c(ms.surface, ms.flip_normal);
    const KnotVector &ku = ms.surface.knots_u(), &kv = ms.surface.knots_v();
    // The whole parameter rectangle, trims or not, knot lines included.
    for (int i = 0; i <= 40; ++i)
      for (int j = 0; j <= 40; ++j) {
        const double u = i == 40 ? ku.back() : ku.front() + (ku.back() - ku.front()) * i / 40;
        const double v = j == 40 ? kv.back() : kv.front() + (kv.back() - kv.front()) * j / 40;
        const PointLabel l = c.classify(u, v);
        ++total;
        CHECK(l.label != SurfaceLabel::Convex);
        CHECK(l.label != SurfaceLabel::Concave);
        if (l.label == SurfaceLabel::Saddle) ++saddle;
      }
  }
  CHECK(total == 4 * 41 * 41);
  // Not vacuous: a quarter of the cage is twisted (saddle), the rest developable.
  CHECK(saddle > total / 5);
}

TEST_CASE("cad: teapot_occt_export.stp gives the teapot's labels at the same (u, v)",
          "[cad][shared]") {
  if (!have_shared_data()) {
    WARN("../shared/data not beside the source tree: the STEP teapot not compared");
    return;
  }
  const Model bpt = read_model(REGIONMILL_SOURCE_DIR "/data/teapot.bpt");
  const Model step = read_model(shared_data("teapot_occt_export.stp"));
  REQUIRE(step.surfaces.size() == 32);
  REQUIRE(bpt.surfaces.size() == 32);
  const double L = bpt.control_box().diagonal();
  std::map<std::string, int> counts;
  for (std::size_t k = 0; k < 32; ++k) {
    INFO("patch " << k << " / " << step.surfaces[k].origin);
    const ModelSurface &a = bpt.surfaces[k], &b = step.surfaces[k];
    CHECK(b.surface.degree_u() == 3);
    CHECK(b.surface.degree_v() == 3);
    CHECK(b.trims.size() == 1);  // the natural boundary of the patch
    CHECK(trimmed_uv_area(b) == Approx(1.0).epsilon(1e-12));
    PointClassifier ca(a.surface, a.flip_normal), cb(b.surface, b.flip_normal);
    for (int i = 0; i <= 8; ++i)
      for (int j = 0; j <= 8; ++j) {
        const double u = i / 8.0, v = j / 8.0;
        // Face k is patch k: the same point...
        CHECK((a.surface.evaluate(u, v) - b.surface.evaluate(u, v)).norm() <= 1e-12 * L);
        // ...and the same certified label.
        const PointLabel la = ca.classify(u, v), lb = cb.classify(u, v);
        CHECK(to_string(la.label) == std::string(to_string(lb.label)));
        ++counts[to_string(lb.label)];
      }
  }
  // Both signs and the collapsed edges are there (not a vacuous comparison).
  CHECK(counts["convex"] + counts["concave"] > 500);
  CHECK(counts["saddle"] > 300);
  CHECK(counts["degenerate"] > 0);
}

TEST_CASE("cad: sign trees decide nearly flat faces by exact coefficients (hammer.iges)",
          "[cad][classify]") {
  // The hammer's small rational faces whose K is ~1e-37 relative: interval numerators cannot
  // decide their signs anywhere, so every tree answer there rests on the patch's exact
  // coefficients (one sign on the patch, or subdivided in intervals: a tight tree).
  // Compared with exact rational evaluation at every point.
  const CadModel m = read_cad_model(occt_data("iges/hammer.iges"), CadFormat::Iges);
  PointClassifierOptions tree_first;
  tree_first.tree_after = 0;
  long exact_proofs = 0, tree_answers = 0, points = 0, mismatches = 0;
  for (std::size_t f = 0; f < m.model.surfaces.size(); ++f) {
    const ModelSurface& ms = m.model.surfaces[f];
    PointClassifier tree(ms.surface, ms.flip_normal, tree_first);
    const double u0 = ms.surface.knots_u().front(), u1 = ms.surface.knots_u().back();
    const double v0 = ms.surface.knots_v().front(), v1 = ms.surface.knots_v().back();
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) {
        const double u = u0 + (u1 - u0) * (i + 0.37) / 12, v = v0 + (v1 - v0) * (j + 0.61) / 12;
        const regionmill::Sign s = tree.kappa_sign(u, v).sign;
        const int truth = CGAL::sign(point_numerators<Exact>(ms.surface, u, v).kappa);
        ++points;
        if (static_cast<int>(s) != truth) {
          ++mismatches;
          UNSCOPED_INFO("face " << f << " u " << u << " v " << v);
        }
      }
    exact_proofs += static_cast<long>(tree.cache_stats().patch_exact_proofs);
    tree_answers +=
        static_cast<long>(tree.cache_stats().tree_cells + tree.cache_stats().zero_patches);
  }
  INFO("points " << points << " tree answers " << tree_answers << " exact proofs " << exact_proofs);
  CHECK(mismatches == 0);
  CHECK(tree_answers > points / 2);
  CHECK(exact_proofs > 0);
}
