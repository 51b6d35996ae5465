#pragma once
// STEP, IGES and BREP input through OpenCASCADE (OCCT 7.6). No OCCT type appears
// here: the reader hands back our own Model. OCCT is linked only into the CAD module
// libregionmill_cad.so (io/occt/), which read_cad_model() loads on first use:
// $REGIONMILL_CAD_MODULE when set, else the build tree's module, else the installed one
// (lib/regionmill/ under the install prefix).
//
// Faces. Every face of the file's shape, in the order OCCT's
// TopExp_Explorer(shape, TopAbs_FACE) visits them, becomes one ModelSurface; that
// order is the surface index. B-spline faces are taken as they are. A periodic
// direction is made non-periodic and clamped without changing the parametrisation
// (SetUNotPeriodic, which leaves OCCT's knots unclamped, then Segment to the same
// domain), so (u, v) names the same point for us as for OCCT; when the face's
// p-curves lie outside the base period (a face across the seam), the domain is the
// period that starts where the face does. Bezier, plane, cylinder, cone, sphere,
// torus, revolution, linear-extrusion and offset-of-elementary faces are converted
// exactly to rational B-splines (GeomConvert), bounded by the face's (u, v) bounds
// (whole periods when the face goes all the way round, several for a helical face).
//
// Parameters of converted faces. Where OCCT's parametrisation is polynomial
// (planes, the axial direction of cylinders and cones, B-spline or line profiles
// of extrusions and revolutions) the conversion keeps it: the identity map. An
// angle (around a cylinder, cone or revolution; latitude and longitude of a
// sphere; both torus angles; a circular or elliptic profile) cannot be kept: cos
// and sin are no rational functions of the angle, so no exact NURBS has the angle
// as its parameter. There the model's parameter t is the rational B-spline's: it
// equals OCCT's angle at every knot, and inside a span [a, b]
//     tan((theta - (a + b) / 2) / 2) = tan((b - a) / 4) * (2 s - 1),   s = (t - a) / (b - a),
// the tangent-half-angle form of the rational quadratic arc. CadFace::u / v hold
// this map (ParameterMap), trims are stored in model parameters, and every
// converted face is checked on a grid that includes the face's (u, v) bounds: the
// model surface at the mapped (u, v) must match OCCT's face within 1e-9 of the
// part's bounding-box diagonal, or the face is refused.
//
// OCCT's range of a face. Along each direction: the face's BRepTools::UVBounds,
// within the surface's own parameter range where that is not periodic (p-curves
// overshoot a B-spline's end knots or a sphere's poles by their tolerance; OCCT's
// surface does not go on there). A B-spline face's domain is the B-spline's knot
// range, bit for bit. Along an angle, a converted face's domain ends are OCCT's
// bounds of the face exactly; along a polynomial direction the conversion keeps
// OCCT's knots (a profile's own end knot, say), which contain the face's bounds up
// to a rounding. Where the face goes all the way round, the domain is whole
// periods, which the face's bounds may overhang by the rounding of its file.
// ParameterMap::to_model takes such an overhang (at most 1e-9 of the domain's
// width) onto the domain's end, and the grid check above covers those points;
// every other parameter beyond OCCT's range maps outside the domain, so the domain
// check (NurbsSurface::contains) refuses it.
//
// Analytic definitions. A face on a plane, cylinder, cone, sphere or torus (an offset
// of one included) placed by a rigid motion also keeps that definition:
// ModelSurface::analytic (kernel/analytic_form.h) with OCCT's frame (the face's
// location applied), radii, semi-angle and the face's two ParameterMaps, checked on
// the same grid against OCCT's face (a mismatch refuses the face). The region map
// labels such a face from it. Revolutions, extrusions, faces placed by a scaling
// (which changes what the parameters measure) and definitions AnalyticForm refuses
// (a frame not orthonormal to 1e-9) keep only their B-spline.
//
// Trims. Every wire of a face becomes a TrimLoop: the p-curves
// (BRep_Tool::CurveOnSurface) of its edges in wire order, sampled into a polyline
// whose segments stay within CadReadOptions::trim_tolerance * (part diagonal) of
// the p-curve on the surface in 3-D and within 1e-4 of the face's (u, v) box
// diagonal in (u, v) (each segment is probed at 1/4, 1/2 and 3/4 and halved until
// both hold). Loops are oriented with the face on their left in (u, v) (outer
// counter-clockwise, holes clockwise); `outer` is BRepTools::OuterWire. A p-curve
// point a little outside the surface's domain (p-curves overshoot by their
// tolerance) is clamped onto it, as long as that moves it by no more than the trim
// tolerance (or twice the edge tolerance) in 3-D; consecutive edges must meet
// within twice their vertex tolerance; a loop around a periodic surface without a
// seam edge is refused (it is no loop in (u, v)).
//
// Orientation. A face that OCCT marks TopAbs_REVERSED gets flip_normal = true, so
// that normals point out of the solid as OCCT's do.
//
// Failures. Nothing is skipped: a face that cannot be converted (an offset of a
// freeform surface, a hyperbolic profile, a wire without p-curves, ...) makes the
// whole read fail with an InputError whose place is the first such face and its
// entity, and whose detail gives the reason and lists (up to five of) the others.
// Keeping every face keeps "surface index = face index", which the (surface, u, v)
// contract relies on. Entities OCCT failed to transfer, reader failures and OCCT
// exceptions (Standard_Failure, including crashes inside OCCT on corrupt files,
// which are turned into exceptions while the reader runs) are InputErrors too.
//
// Process-wide state. OCCT's message printers, its signal handlers and its
// interface settings are global, so reads are serialised by a mutex; for the
// duration of a read OCCT's console output (its message printers, and std::cout,
// std::cerr and std::clog, which some OCCT code writes to directly) is captured
// and goes into error messages, never to the terminal; and OCCT's signal handlers
// (OSD::SetSignal) turn SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGSYS inside OCCT into
// exceptions (SIGINT, SIGHUP, SIGQUIT keep their handlers).
// The previous printers, stream buffers, signal handlers and floating-point
// environment are restored afterwards.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <regionmill/kernel/model.h>
#include <regionmill/kernel/parameter_map.h>

namespace regionmill {

enum class CadFormat { Step, Iges, Brep };

/// The CAD format of a file name's extension (.step .stp .iges .igs .brep, any
/// case), or nothing.
std::optional<CadFormat> cad_format_for_path(const std::string& path);

/// "STEP", "IGES" or "BREP".
const char* to_string(CadFormat format);

struct CadReadOptions {
  /// Largest 3-D distance between a trim polyline and its p-curve on the surface,
  /// as a fraction of the part's bounding-box diagonal.
  double trim_tolerance = 1e-5;
};

/// What the reader knows about one face beyond its ModelSurface.
struct CadFace {
  int face = 0;               ///< TopExp_Explorer order = surface index
  std::string occt_type;      ///< OCCT's surface class, e.g. "Geom_BSplineSurface"
  std::string entity;         ///< the file's entity, e.g. "#539 B_SPLINE_SURFACE_WITH_KNOTS"
  bool converted = false;     ///< false: the file's B-spline itself
  ParameterMap u, v;          ///< model (u, v) <-> OCCT (u, v)
  int reoriented_loops = 0;   ///< loops whose OCCT orientation contradicted their role
  double max_trim_gap = 0.0;  ///< largest gap between consecutive edges, 3-D, model units
  /// Largest 3-D move of a trim point that a p-curve put outside the surface's
  /// domain (OCCT extends the surface there; we clamp to the domain), model units.
  double max_trim_clamp = 0.0;
};

struct CadModel {
  Model model;
  std::vector<CadFace> faces;  ///< faces[k] describes model.surfaces[k]
  double diagonal = 0.0;       ///< the part's bounding-box diagonal (OCCT's BRepBndLib)
};

/// Reads a STEP, IGES or BREP file (see the file comment for what is read and how);
/// loads the CAD module the first time.
/// Units are OCCT's: millimetres (STEP and IGES are converted to them; BREP has no
/// units and is taken as millimetres).
/// @throws InputError with an empty place when the CAD module cannot be loaded (the
///         detail names every path tried), when the file cannot be opened or parsed,
///         holds no faces or OCCT failed to transfer some of its entities (the
///         detail names them); with place "face K (ENTITY)" when face K cannot be
///         converted; with the place where it happened for any OCCT exception.
CadModel read_cad_model(const std::string& path, CadFormat format,
                        const CadReadOptions& options = {});

/// read_cad_model(...).model.
Model read_cad(const std::string& path, CadFormat format);

}  // namespace regionmill
