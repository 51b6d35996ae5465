// STEP / IGES / BREP through OpenCASCADE: the CAD module (libregionmill_cad.so), which
// io/cad_reader.cpp loads when a CAD file is read. This is the only library source that
// includes OCCT headers: they are large and slow to compile, and keeping OCCT in a
// module of its own keeps its 18 shared libraries out of every other run (loading and
// binding them took about 50 ms of each command's start-up).

// Debian's OCCT 7.6 is built with OCC_CONVERT_SIGNALS: its signal handler then
// jumps to the innermost OCC_CATCH_SIGNALS, which only registers one when this
// macro is defined here as well.
#ifndef OCC_CONVERT_SIGNALS
#define OCC_CONVERT_SIGNALS
#endif

#include <regionmill/io/cad_reader.h>
#include "cad_module.h"

#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepTools.hxx>
#include <BRepTools_WireExplorer.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <Geom2d_Curve.hxx>
#include <Geom2d_Line.hxx>
#include <Geom2d_TrimmedCurve.hxx>
#include <GeomConvert.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_BezierCurve.hxx>
#include <Geom_BezierSurface.hxx>
#include <Geom_Circle.hxx>
#include <Geom_ConicalSurface.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_ElementarySurface.hxx>
#include <Geom_Ellipse.hxx>
#include <Geom_Line.hxx>
#include <Geom_OffsetSurface.hxx>
#include <Geom_Parabola.hxx>
#include <Geom_Plane.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_SphericalSurface.hxx>
#include <Geom_SurfaceOfLinearExtrusion.hxx>
#include <Geom_SurfaceOfRevolution.hxx>
#include <Geom_ToroidalSurface.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESData_IGESEntity.hxx>
#include <IGESGeom_BoundedSurface.hxx>
#include <IGESGeom_TrimmedSurface.hxx>
#include <IGESSolid_Face.hxx>
#include <Interface_Check.hxx>
#include <Interface_CheckIterator.hxx>
#include <Interface_InterfaceModel.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <OSD.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_ErrorHandler.hxx>
#include <Standard_Failure.hxx>
#include <StepGeom_Surface.hxx>
#include <StepShape_FaceSurface.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_Array2OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Wire.hxx>
#include <Transfer_TransientProcess.hxx>
#include <XSControl_TransferReader.hxx>
#include <XSControl_WorkSession.hxx>
#include <gp_Ax3.hxx>
#include <gp_Trsf.hxx>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cfenv>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <utility>

#include <regionmill/io/input_error.h>
#include <regionmill/kernel/analytic_form.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/nurbs_error.h>
#include <regionmill/kernel/trim_loops.h>

namespace regionmill {

namespace {

/// A converted face must reproduce OCCT's face to this fraction of the part diagonal.
constexpr double kMappingTolerance = 1e-9;
/// Trim polylines stay within this fraction of the face's (u, v) box diagonal in (u, v);
/// it matters where the 3-D test is blind (a degenerate edge at a pole).
constexpr double kTrimUvTolerance = 1e-4;
/// A trim may leave the surface's domain by this fraction of the domain's width
/// (p-curves of real files overshoot by their tolerance) and is clamped back; beyond
/// it, clamping must not move the trim by more than the trim tolerance (or twice the
/// edge tolerance) in 3-D.
constexpr double kDomainOvershoot = 1e-6;
/// Most points one trim edge may produce before the sampling is declared broken.
constexpr std::size_t kMaxEdgePoints = 1u << 20;

/// A face that cannot be converted; collected, then reported together.
struct FaceError {
  std::string reason;
};

[[noreturn]] void face_error(std::string reason) {
  throw FaceError{std::move(reason)};
}

std::string number_text(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

std::string failure_text(const Standard_Failure& e) {
  const char* msg = e.GetMessageString();
  std::string s = std::string("OCCT ") + e.DynamicType()->Name();
  if (msg && *msg) s += ": " + std::string(msg);
  return s;
}

// ---------------------------------------------------------------------------
// Process-wide OCCT state, held for the duration of one read.

/// Collects OCCT's messages (instead of its default printer writing them to stdout).
class CapturePrinter : public Message_Printer {
 public:
  std::vector<std::string> failures() const { return failures_; }

 protected:
  void send(const TCollection_AsciiString& text, const Message_Gravity gravity) const override {
    if (gravity >= Message_Fail && failures_.size() < 20) failures_.emplace_back(text.ToCString());
  }

 private:
  mutable std::vector<std::string> failures_;
};

/// Captures OCCT's console output (its message printers and std::cout / cerr /
/// clog) and turns crashes inside OCCT into exceptions, restoring everything on
/// destruction. One at a time (cad_mutex); other threads' console output during a
/// read is captured too.
class OcctSession {
 public:
  OcctSession() : messenger_(Message::DefaultMessenger()), printer_(new CapturePrinter) {
    saved_printers_ = messenger_->Printers();
    messenger_->ChangePrinters().Clear();
    messenger_->AddPrinter(printer_);
    // Some OCCT code writes to std::cout / std::cerr directly (BRepTools::Read).
    cout_ = std::cout.rdbuf(console_.rdbuf());
    cerr_ = std::cerr.rdbuf(console_.rdbuf());
    clog_ = std::clog.rdbuf(console_.rdbuf());
    std::fegetenv(&fenv_);
    for (int s = 1; s < kSignals; ++s)
      saved_[s].valid = sigaction(s, nullptr, &saved_[s].action) == 0;
    // Floating-point traps stay off: our arithmetic relies on IEEE semantics.
    OSD::SetSignal(OSD_SignalMode_Set, false);
    // OSD also takes SIGHUP, SIGINT and SIGQUIT; Ctrl-C must keep its usual meaning.
    for (int sig : {SIGHUP, SIGINT, SIGQUIT})
      if (saved_[sig].valid) sigaction(sig, &saved_[sig].action, nullptr);
  }
  ~OcctSession() {
    for (int s = 1; s < kSignals; ++s)
      if (saved_[s].valid && s != SIGKILL && s != SIGSTOP) sigaction(s, &saved_[s].action, nullptr);
    std::fesetenv(&fenv_);
    std::clog.rdbuf(clog_);
    std::cerr.rdbuf(cerr_);
    std::cout.rdbuf(cout_);
    messenger_->ChangePrinters() = saved_printers_;
  }
  OcctSession(const OcctSession&) = delete;
  OcctSession& operator=(const OcctSession&) = delete;

  /// OCCT's failure messages, then the first lines it wrote to the console.
  std::vector<std::string> messages() const {
    std::vector<std::string> m = printer_->failures();
    std::istringstream lines(console_.str());
    std::string line;
    while (std::getline(lines, line) && m.size() < 20)
      if (!line.empty()) m.push_back(line);
    return m;
  }

 private:
  static constexpr int kSignals = 32;
  struct Saved {
    struct sigaction action;
    bool valid = false;
  };
  Handle(Message_Messenger) messenger_;
  Handle(CapturePrinter) printer_;
  Message_SequenceOfPrinters saved_printers_;
  std::ostringstream console_;
  std::streambuf *cout_ = nullptr, *cerr_ = nullptr, *clog_ = nullptr;
  std::fenv_t fenv_;
  Saved saved_[kSignals];
};

std::mutex& cad_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

namespace {

// ---------------------------------------------------------------------------
// Reading the shape.

struct Source {
  TopoDS_Shape shape;
  Handle(XSControl_WorkSession) session;  // null for BREP
};

/// "B_SPLINE_SURFACE_WITH_KNOTS+RATIONAL_B_SPLINE_SURFACE" for a complex entity
/// "(BOUNDED_SURFACE,B_SPLINE_SURFACE,B_SPLINE_SURFACE_WITH_KNOTS,...)": the
/// supertypes every such entity lists say nothing.
std::string step_type_text(const std::string& raw) {
  if (raw.empty() || raw.front() != '(') return raw;
  static const char* const generic[] = {
      "BOUNDED_SURFACE",     "B_SPLINE_SURFACE", "SURFACE",        "GEOMETRIC_REPRESENTATION_ITEM",
      "REPRESENTATION_ITEM", "BOUNDED_CURVE",    "B_SPLINE_CURVE", "CURVE"};
  std::string out, part;
  std::stringstream in(raw.substr(1, raw.size() - 2));
  while (std::getline(in, part, ',')) {
    if (std::find(std::begin(generic), std::end(generic), part) != std::end(generic)) continue;
    out += (out.empty() ? "" : "+") + part;
  }
  return out.empty() ? raw : out;
}

/// How an entity is named in messages: "#12 MANIFOLD_SOLID_BREP" (STEP) or
/// "entity 126 (BSplineCurve) at DE 231" (IGES, whose entities are known by their
/// directory entry).
std::string entity_name(const opencascade::handle<Interface_InterfaceModel>& model,
                        const opencascade::handle<Standard_Transient>& ent, int number, bool iges) {
  std::string type = ent.IsNull() || model.IsNull() ? "" : model->TypeName(ent);
  if (!iges) return "#" + std::to_string(number) + (type.empty() ? "" : " " + step_type_text(type));
  // IGES type names read "126 0   BSplineCurve   ": type, form, class name.
  std::istringstream words(type);
  std::string t, form, name;
  words >> t >> form >> name;
  return "entity " + (t.empty() ? "" : t + " ") + (name.empty() ? "" : "(" + name + ") ") +
         "at DE " + std::to_string(2 * number - 1);
}

/// The message of the first failed check in the list (with its entity), or "".
std::string first_failure(const Interface_CheckIterator& checks,
                          const opencascade::handle<Interface_InterfaceModel>& model, bool iges,
                          int* count) {
  std::string first;
  int n = 0;
  for (checks.Start(); checks.More(); checks.Next()) {
    const Handle(Interface_Check)& c = checks.Value();
    if (!c->HasFailed()) continue;
    if (n++ == 0) {
      const std::string where =
          checks.Number() > 0
              ? entity_name(model, c->HasEntity() ? c->Entity() : nullptr, checks.Number(), iges)
              : "";
      std::string msg = c->CFail(1);
      while (!msg.empty() && std::isspace(static_cast<unsigned char>(msg.front()))) msg.erase(0, 1);
      first = (where.empty() ? "" : where + ": ") + msg;
    }
  }
  if (count) *count = n;
  return first;
}

std::string captured(const OcctSession& session) {
  const std::vector<std::string> m = session.messages();
  return m.empty() ? std::string() : " (" + m.front() + ")";
}

template <class Reader>
Source read_with(Reader& reader, const std::string& path, const char* format, bool iges,
                 const OcctSession& session) {
  const IFSelect_ReturnStatus status = reader.ReadFile(path.c_str());
  if (status != IFSelect_RetDone) {
    std::string why =
        first_failure(reader.WS()->ModelCheckList(), reader.WS()->Model(), iges, nullptr);
    if (why.empty()) why = status == IFSelect_RetVoid ? "the file holds no data" : "unreadable";
    throw InputError(path, "",
                     std::string("not a readable ") + format + " file: " + why + captured(session));
  }
  if (reader.NbRootsForTransfer() == 0)
    throw InputError(path, "", std::string("the ") + format + " file holds no shape to read");
  reader.TransferRoots();
  Handle(XSControl_WorkSession) ws = reader.WS();
  int fails = 0;
  const std::string why = first_failure(ws->TransferReader()->TransientProcess()->CheckList(false),
                                        ws->Model(), iges, &fails);
  // A failed entity is geometry OCCT dropped: reading on would lose faces silently.
  if (fails > 0)
    throw InputError(path, "",
                     "OCCT could not translate " + std::to_string(fails) +
                         (fails == 1 ? " entity" : " entities") + "; the first: " + why);
  Source src{reader.OneShape(), ws};
  return src;
}

Source read_source(const std::string& path, CadFormat format, const OcctSession& session) {
  switch (format) {
    case CadFormat::Step: {
      STEPControl_Reader r;
      return read_with(r, path, "STEP", false, session);
    }
    case CadFormat::Iges: {
      IGESControl_Reader r;
      return read_with(r, path, "IGES", true, session);
    }
    case CadFormat::Brep: {
      TopoDS_Shape shape;
      BRep_Builder builder;
      if (!BRepTools::Read(shape, path.c_str(), builder) || shape.IsNull())
        throw InputError(path, "", "not a readable BREP file" + captured(session));
      return {shape, nullptr};
    }
  }
  throw InputError(path, "", "unknown CAD format");
}

/// The file's entity behind a face: "#539 B_SPLINE_SURFACE_WITH_KNOTS in #7835
/// ADVANCED_FACE" (STEP) or "entity 128 at DE 5 in entity 144 at DE 3" (IGES).
std::string entity_text(const Source& src, const TopoDS_Face& face, CadFormat format) {
  if (src.session.IsNull()) return "";
  const Handle(XSControl_TransferReader) tr = src.session->TransferReader();
  const Handle(Interface_InterfaceModel) model = src.session->Model();
  if (tr.IsNull() || model.IsNull()) return "";
  Handle(Standard_Transient) ent = tr->EntityFromShapeResult(face, 1);
  // Faces of an assembly component carry its location; mode -1 also looks at the
  // shape without it.
  if (ent.IsNull()) ent = tr->EntityFromShapeResult(face, -1);
  if (ent.IsNull()) return "";
  if (format == CadFormat::Step) {
    std::string s =
        "#" + std::to_string(model->Number(ent)) + " " + step_type_text(model->TypeName(ent));
    if (const auto fs = Handle(StepShape_FaceSurface)::DownCast(ent)) {
      const Handle(Standard_Transient) geom = fs->FaceGeometry();
      if (!geom.IsNull())
        s = "#" + std::to_string(model->Number(geom)) + " " +
            step_type_text(model->TypeName(geom)) + " in " + s;
    }
    return s;
  }
  auto iges = [&](const opencascade::handle<IGESData_IGESEntity>& e) {
    return "entity " + std::to_string(e->TypeNumber()) + " at DE " +
           std::to_string(2 * model->Number(e) - 1);
  };
  const auto ie = Handle(IGESData_IGESEntity)::DownCast(ent);
  if (ie.IsNull()) return "";
  Handle(IGESData_IGESEntity) surface;
  if (const auto t = Handle(IGESGeom_TrimmedSurface)::DownCast(ie)) surface = t->Surface();
  if (const auto b = Handle(IGESGeom_BoundedSurface)::DownCast(ie)) surface = b->Surface();
  if (const auto f = Handle(IGESSolid_Face)::DownCast(ie)) surface = f->Surface();
  return surface.IsNull() ? iges(ie) : iges(surface) + " in " + iges(ie);
}

// ---------------------------------------------------------------------------
// Surfaces.

enum class Param { Identity, Angle };

Handle(Geom_Curve) unwrap(Handle(Geom_Curve) c) {
  while (const auto t = Handle(Geom_TrimmedCurve)::DownCast(c)) c = t->BasisCurve();
  return c;
}

/// How GeomConvert parametrises a profile curve (of a revolution or extrusion).
Param profile_param(const opencascade::handle<Geom_Curve>& curve) {
  const Handle(Geom_Curve) c = unwrap(curve);
  if (c.IsNull()) face_error("the profile curve is missing");
  if (c->IsKind(STANDARD_TYPE(Geom_Circle)) || c->IsKind(STANDARD_TYPE(Geom_Ellipse)))
    return Param::Angle;
  if (c->IsKind(STANDARD_TYPE(Geom_Line)) || c->IsKind(STANDARD_TYPE(Geom_BSplineCurve)) ||
      c->IsKind(STANDARD_TYPE(Geom_BezierCurve)) || c->IsKind(STANDARD_TYPE(Geom_Parabola)))
    return Param::Identity;
  // A hyperbola's rational form runs on tanh(t/2), an offset curve has none.
  face_error(std::string("its profile curve (") + c->DynamicType()->Name() +
             ") has no exact rational B-spline form with a known parameter map");
}

/// The surface behind trims and offsets, with the parametrisation the face uses.
Handle(Geom_Surface) base_surface(Handle(Geom_Surface) s, std::string& type) {
  while (const auto t = Handle(Geom_RectangularTrimmedSurface)::DownCast(s)) s = t->BasisSurface();
  type = s->DynamicType()->Name();
  if (const auto off = Handle(Geom_OffsetSurface)::DownCast(s)) {
    // OCCT knows the offset of an elementary surface as an elementary surface with
    // the same parameters; an offset of anything else is not rational.
    Handle(Geom_Surface) eq = off->Surface();
    if (eq.IsNull())
      face_error(std::string("an offset of a ") + off->BasisSurface()->DynamicType()->Name() +
                 " has no exact rational B-spline form");
    std::string inner;
    s = base_surface(eq, inner);
    type += " (= " + inner + ")";
  }
  return s;
}

/// Which directions of an elementary or swept surface GeomConvert turns from an
/// angle into a rational parameter.
std::pair<Param, Param> conversion_params(const opencascade::handle<Geom_Surface>& s) {
  if (s->IsKind(STANDARD_TYPE(Geom_Plane)) || s->IsKind(STANDARD_TYPE(Geom_BezierSurface)))
    return {Param::Identity, Param::Identity};
  if (s->IsKind(STANDARD_TYPE(Geom_CylindricalSurface)) ||
      s->IsKind(STANDARD_TYPE(Geom_ConicalSurface)))
    return {Param::Angle, Param::Identity};
  if (s->IsKind(STANDARD_TYPE(Geom_SphericalSurface)) ||
      s->IsKind(STANDARD_TYPE(Geom_ToroidalSurface)))
    return {Param::Angle, Param::Angle};
  if (const auto r = Handle(Geom_SurfaceOfRevolution)::DownCast(s))
    return {Param::Angle, profile_param(r->BasisCurve())};
  if (const auto e = Handle(Geom_SurfaceOfLinearExtrusion)::DownCast(s))
    return {profile_param(e->BasisCurve()), Param::Identity};
  face_error(std::string("no exact B-spline conversion for ") + s->DynamicType()->Name());
}

struct Range {
  double lo, hi;
};

/// One face's surface as a clamped B-spline in OCCT's parameters, except for a
/// shift of whole periods (model knot = OCCT knot - shift) and the angle maps.
struct Converted {
  Handle(Geom_BSplineSurface) bs;
  double shift_u = 0.0, shift_v = 0.0;
  Param pu = Param::Identity, pv = Param::Identity;
  bool converted = false;
  double period_u = 0.0, period_v = 0.0;  ///< 0: not periodic
  /// OCCT's bounds of the face that the end knots of a converted angle direction
  /// stand for (NaN: GeomConvert's knots are kept).
  Range ends_u{std::nan(""), std::nan("")}, ends_v{std::nan(""), std::nan("")};
};

/// What to build in one direction: the range [lo, hi] in OCCT's parameters and, for
/// a periodic direction, how many whole periods it spans (0: part of one period).
struct Target {
  Range range;
  double period = 0.0;  ///< 0: not periodic
  int periods = 0;
};

/// A periodic direction of a face with (u, v) range [a, b] on a surface whose base
/// period starts at `first`: part of a period when the face covers less, else
/// whole periods (a helical face winds several times). With `on_grid` the periods
/// start at first + k T: GeomConvert turns a whole period of an elementary surface
/// into its periodic form, whose arcs begin there, and the angle maps need whole
/// arcs. Otherwise they start where the face does (up to p-curve noise).
Target periodic_target(double a, double b, double first, double period, bool on_grid) {
  Target t;
  t.period = period;
  if (b - a < period * (1 - 1e-9)) {
    t.range = {a, b};
    return t;
  }
  const double off = std::remainder(a - first, period);
  double lo = std::fabs(off) <= 1e-9 * period ? a - off : a;
  if (on_grid) lo = first + std::floor((lo - first) / period) * period;
  t.periods = std::max(1, static_cast<int>(std::ceil((b - lo) / period - 1e-9)));
  t.range = {lo, lo + t.periods * period};
  return t;
}

bool clamped_ends(const opencascade::handle<Geom_BSplineSurface>& bs, bool u) {
  const int p = u ? bs->UDegree() : bs->VDegree();
  const int n = u ? bs->NbUPoles() + p + 1 : bs->NbVPoles() + p + 1;
  TColStd_Array1OfReal seq(1, n);
  if (u)
    bs->UKnotSequence(seq);
  else
    bs->VKnotSequence(seq);
  return seq(1) == seq(p + 1) && seq(n - p) == seq(n);
}

/// OCCT's non-periodic B-splines may be unclamped (SetUNotPeriodic makes them so):
/// the domain is then an inner knot range. Segment to that range clamps the ends by
/// knot insertion, which leaves the surface and its parameters as they are.
void clamp_ends(const opencascade::handle<Geom_BSplineSurface>& bs) {
  if (clamped_ends(bs, true) && clamped_ends(bs, false)) return;
  double u1, u2, v1, v2;
  bs->Bounds(u1, u2, v1, v2);
  bs->Segment(u1, u2, v1, v2);
}

/// `copies` copies of a clamped one-period B-spline, end to end in u: S(u + T) =
/// S(u), so every copy has the same poles and the row that ends one copy is the
/// row that starts the next (kept once; the knot there gets multiplicity p).
Handle(Geom_BSplineSurface)
    unroll_u(const opencascade::handle<Geom_BSplineSurface>& b, int copies, double period) {
  const int nu = b->NbUPoles(), nv = b->NbVPoles(), p = b->UDegree(), m = b->NbUKnots();
  double scale = 0.0;
  for (int i = 1; i <= nu; ++i)
    for (int j = 1; j <= nv; ++j) scale = std::max(scale, b->Pole(i, j).XYZ().Modulus());
  for (int j = 1; j <= nv; ++j)
    if (b->Pole(1, j).Distance(b->Pole(nu, j)) > 1e-12 * (1 + scale) ||
        std::fabs(b->Weight(1, j) - b->Weight(nu, j)) > 1e-12 * b->Weight(1, j))
      face_error("its periodic B-spline does not close up, so it cannot be unrolled over " +
                 std::to_string(copies) + " periods");
  const int rows = (nu - 1) * copies + 1, knots = (m - 1) * copies + 1;
  TColgp_Array2OfPnt poles(1, rows, 1, nv);
  TColStd_Array2OfReal weights(1, rows, 1, nv);
  TColStd_Array1OfReal uk(1, knots);
  TColStd_Array1OfInteger um(1, knots);
  for (int c = 0; c < copies; ++c) {
    for (int i = c == 0 ? 1 : 2; i <= nu; ++i)
      for (int j = 1; j <= nv; ++j) {
        poles((nu - 1) * c + i, j) = b->Pole(i, j);
        weights((nu - 1) * c + i, j) = b->Weight(i, j);
      }
    for (int i = c == 0 ? 1 : 2; i <= m; ++i) {
      uk((m - 1) * c + i) = b->UKnot(i) + c * period;
      um((m - 1) * c + i) = (i == m && c + 1 < copies) ? p : b->UMultiplicity(i);
    }
  }
  TColStd_Array1OfReal vk(1, b->NbVKnots());
  TColStd_Array1OfInteger vm(1, b->NbVKnots());
  b->VKnots(vk);
  b->VMultiplicities(vm);
  return new Geom_BSplineSurface(poles, weights, uk, vk, um, vm, p, b->VDegree());
}

/// Whole periods to subtract from OCCT's knots so that the domain starts where the face does.
double period_shift(double placed, const Target& t) {
  if (t.period <= 0) return 0.0;
  return std::round((placed - t.range.lo) / t.period) * t.period;
}

/// Non-periodic and clamped, same surface and parameters.
void make_clamped(const opencascade::handle<Geom_BSplineSurface>& bs) {
  if (bs->IsUPeriodic()) bs->SetUNotPeriodic();
  if (bs->IsVPeriodic()) bs->SetVNotPeriodic();
  clamp_ends(bs);
}

Converted to_bspline(const opencascade::handle<Geom_Surface>& s, const Range& fu, const Range& fv) {
  Converted c;
  Target tu{fu}, tv{fv};
  double u1, u2, v1, v2;
  if (const auto given = Handle(Geom_BSplineSurface)::DownCast(s)) {
    // Our copy: the face's surface is shared with other faces and OCCT users.
    c.bs = Handle(Geom_BSplineSurface)::DownCast(given->Copy());
    c.bs->Bounds(u1, u2, v1, v2);
    // The file's whole B-spline, unless a periodic direction must move off its base
    // period to contain the face.
    tu = {{u1, u2}};
    tv = {{v1, v2}};
    bool segment = false;
    if (c.bs->IsUPeriodic()) {
      const double T = c.bs->UPeriod();
      tu = {{u1, u2}, T, 1};
      if (fu.lo < u1 - 1e-9 * T || fu.hi > u2 + 1e-9 * T) {
        tu = periodic_target(fu.lo, fu.hi, u1, T, false);
        if (tu.periods == 0) tu = {{fu.lo, fu.lo + T}, T, 1};
        segment = true;
      }
    }
    if (c.bs->IsVPeriodic()) {
      const double T = c.bs->VPeriod();
      tv = {{v1, v2}, T, 1};
      if (fv.lo < v1 - 1e-9 * T || fv.hi > v2 + 1e-9 * T) {
        tv = periodic_target(fv.lo, fv.hi, v1, T, false);
        if (tv.periods == 0) tv = {{fv.lo, fv.lo + T}, T, 1};
        segment = true;
      }
    }
    // Segment keeps the parameters (it may move a periodic range by whole periods).
    if (segment)
      c.bs->Segment(tu.range.lo, tu.period > 0 ? tu.range.lo + tu.period : tu.range.hi, tv.range.lo,
                    tv.period > 0 ? tv.range.lo + tv.period : tv.range.hi);
  } else {
    c.converted = true;
    if (const auto bz = Handle(Geom_BezierSurface)::DownCast(s)) {
      c.bs = GeomConvert::SurfaceToBSplineSurface(bz);
      clamp_ends(c.bs);
      return c;
    }
    std::tie(c.pu, c.pv) = conversion_params(s);
    s->Bounds(u1, u2, v1, v2);
    // Periodic: the face's part of a period, or whole periods; otherwise the face's
    // range within the surface's own (a sphere's latitude stops at the poles, but
    // p-curves there may overshoot by their tolerance).
    tu = s->IsUPeriodic() ? periodic_target(fu.lo, fu.hi, u1, s->UPeriod(), true)
                          : Target{{std::max(fu.lo, u1), std::min(fu.hi, u2)}};
    tv = s->IsVPeriodic() ? periodic_target(fv.lo, fv.hi, v1, s->VPeriod(), true)
                          : Target{{std::max(fv.lo, v1), std::min(fv.hi, v2)}};
    if (!(tu.range.hi > tu.range.lo) || !(tv.range.hi > tv.range.lo))
      face_error("the face has an empty (u, v) range");
    // Part of a period or no period: the domain is to end where the face does.
    if (c.pu == Param::Angle && tu.periods == 0) c.ends_u = tu.range;
    if (c.pv == Param::Angle && tv.periods == 0) c.ends_v = tv.range;
    auto one = [](const Target& t) { return t.periods > 0 ? t.range.lo + t.period : t.range.hi; };
    const Handle(Geom_RectangularTrimmedSurface) trimmed =
        new Geom_RectangularTrimmedSurface(s, tu.range.lo, one(tu), tv.range.lo, one(tv));
    c.bs = GeomConvert::SurfaceToBSplineSurface(trimmed);
    if (c.bs.IsNull()) face_error("GeomConvert returned no surface");
  }
  make_clamped(c.bs);
  if (tu.periods > 1) c.bs = unroll_u(c.bs, tu.periods, tu.period);
  if (tv.periods > 1) {
    c.bs->ExchangeUV();
    c.bs = unroll_u(c.bs, tv.periods, tv.period);
    c.bs->ExchangeUV();
  }
  c.bs->Bounds(u1, u2, v1, v2);
  c.shift_u = period_shift(u1, tu);
  c.shift_v = period_shift(v1, tv);
  c.period_u = tu.period;
  c.period_v = tv.period;
  return c;
}

/// GeomConvert puts the knots of an arc from U1 to U2 at U1 + i (U2 - U1) / n: the
/// last one a rounding away from U2 (and, after a shift by whole periods, the first
/// from U1). They are OCCT's bounds of the face; a knot vector that is not within a
/// rounding of them is left as it is (check_mapping judges it).
void put_ends(std::vector<double>& k, const Range& ends) {
  if (!(ends.hi > ends.lo)) return;
  const double tol = 1e-9 * (ends.hi - ends.lo);
  const double lo = k.front(), hi = k.back();
  if (!(std::fabs(lo - ends.lo) <= tol && std::fabs(hi - ends.hi) <= tol)) return;
  for (double& t : k) {
    if (t == lo) t = ends.lo;
    if (t == hi) t = ends.hi;
  }
}

std::vector<double> flat_knots(const opencascade::handle<Geom_BSplineSurface>& bs, bool u,
                               double shift, const Range& ends) {
  const int n = u ? bs->NbUPoles() + bs->UDegree() + 1 : bs->NbVPoles() + bs->VDegree() + 1;
  TColStd_Array1OfReal seq(1, n);
  if (u)
    bs->UKnotSequence(seq);
  else
    bs->VKnotSequence(seq);
  std::vector<double> k;
  k.reserve(static_cast<std::size_t>(n));
  for (int i = 1; i <= n; ++i) k.push_back(seq(i) - shift);
  put_ends(k, ends);
  return k;
}

NurbsSurface to_nurbs(const Converted& c) {
  const Handle(Geom_BSplineSurface)& bs = c.bs;
  const int nu = bs->NbUPoles(), nv = bs->NbVPoles();
  std::vector<Vec3> points;
  std::vector<double> weights;
  points.reserve(static_cast<std::size_t>(nu * nv));
  const bool rational = bs->IsURational() || bs->IsVRational();
  for (int i = 1; i <= nu; ++i)
    for (int j = 1; j <= nv; ++j) {
      const gp_Pnt& p = bs->Pole(i, j);
      points.emplace_back(p.X(), p.Y(), p.Z());
      if (rational) weights.push_back(bs->Weight(i, j));
    }
  try {
    return NurbsSurface(bs->UDegree(), bs->VDegree(), flat_knots(bs, true, c.shift_u, c.ends_u),
                        flat_knots(bs, false, c.shift_v, c.ends_v), std::move(points),
                        std::move(weights));
  } catch (const NurbsError& e) {
    face_error(std::string("its B-spline is not valid for regionmill: ") + e.what());
  }
}

/// OCCT's range of the face along one direction (see cad_reader.h): the face's
/// bounds, within the surface's own range [lo, hi] unless that is periodic.
Range occt_range(const Range& face, double lo, double hi, bool periodic) {
  return periodic ? face : Range{std::max(face.lo, lo), std::min(face.hi, hi)};
}

/// The map of one direction. OCCT's range overhangs the domain only where a face goes
/// all the way round (or a conversion's end knot rounds inside the face's bound), by
/// at most the 1e-9 of a period that periodic_target and to_bspline allow; beyond
/// that nothing is taken onto the domain's ends.
ParameterMap parameter_map(Param p, const KnotVector& k, const Range& occt) {
  ParameterMap m;
  if (p == Param::Angle) m.breaks = k.breakpoints();
  const double reach = 1e-9 * (k.back() - k.front());
  m.occt_lo = std::max(occt.lo, k.front() - reach);
  m.occt_hi = std::min(occt.hi, k.back() + reach);
  m.domain_lo = k.front();
  m.domain_hi = k.back();
  return m;
}

// ---------------------------------------------------------------------------
// Trims.

/// Where the face lives, for the trim sampler.
struct FaceFrame {
  const NurbsSurface& surface;      ///< ours, model parameters
  const BRepAdaptor_Surface& occt;  ///< OCCT's face, OCCT parameters
  const CadFace& info;              ///< the parameter maps
  double period_u, period_v;        ///< model periods (0: none)
  double tol3;                      ///< 3-D chordal tolerance
  double diagonal;                  ///< the part's
};

class TrimSampler {
 public:
  explicit TrimSampler(const FaceFrame& f)
      : f_(f),
        tol_uv_(kTrimUvTolerance *
                std::hypot(f.surface.knots_u().back() - f.surface.knots_u().front(),
                           f.surface.knots_v().back() - f.surface.knots_v().front())) {}

  /// Appends the p-curve from t0 to t1 (either order), both ends included.
  void edge(const opencascade::handle<Geom2d_Curve>& c, double t0, double t1,
            std::vector<Vec2>& out) {
    c_ = c;
    count_ = 0;
    Handle(Geom2d_Curve) base = c;
    while (const auto t = Handle(Geom2d_TrimmedCurve)::DownCast(base)) base = t->BasisCurve();
    const bool straight =
        base->IsKind(STANDARD_TYPE(Geom2d_Line)) && f_.info.u.identity() && f_.info.v.identity();
    // Several pieces from the start: a closed edge has equal ends, and a curve that
    // returns to its chord between probes is not missed.
    const int pieces = straight ? 1 : 8;
    Vec2 pa = at(t0);
    out.push_back(pa);
    double ta = t0;
    for (int k = 1; k <= pieces; ++k) {
      const double tb = k == pieces ? t1 : t0 + (t1 - t0) * k / pieces;
      const Vec2 pb = at(tb);
      refine(ta, pa, tb, pb, 0, out);
      ta = tb;
      pa = pb;
    }
  }

  /// Largest relative distance by which a p-curve left the surface's domain, and
  /// how far in 3-D clamping it back moved the trim from OCCT's (extended) surface.
  double overshoot() const { return overshoot_; }
  double clamp_shift() const { return clamp_shift_; }

 private:
  Vec2 at(double t) {
    const gp_Pnt2d p = c_->Value(t);
    const double u = f_.info.u.to_model(p.X()), v = f_.info.v.to_model(p.Y());
    const KnotVector &ku = f_.surface.knots_u(), &kv = f_.surface.knots_v();
    const double cu = std::clamp(u, ku.front(), ku.back()),
                 cv = std::clamp(v, kv.front(), kv.back());
    if (cu != u || cv != v) {
      overshoot_ = std::max({overshoot_, std::fabs(u - cu) / (ku.back() - ku.front()),
                             std::fabs(v - cv) / (kv.back() - kv.front())});
      const gp_Pnt q = f_.occt.Value(p.X(), p.Y());
      clamp_shift_ =
          std::max(clamp_shift_, (f_.surface.evaluate(cu, cv) - Vec3(q.X(), q.Y(), q.Z())).norm());
    }
    return {cu, cv};
  }

  void refine(double ta, const Vec2& pa, double tb, const Vec2& pb, int depth,
              std::vector<Vec2>& out) {
    bool fine = true;
    for (double fr : {0.5, 0.25, 0.75}) {
      const Vec2 q = at(ta + fr * (tb - ta));
      const Vec2 chord = pa + fr * (pb - pa);
      if ((q - chord).norm() > tol_uv_ ||
          (f_.surface.evaluate(q.x(), q.y()) - f_.surface.evaluate(chord.x(), chord.y())).norm() >
              f_.tol3) {
        fine = false;
        break;
      }
    }
    if (fine || depth >= 40) {
      out.push_back(pb);
      if (++count_ > kMaxEdgePoints) face_error("a trim edge needs more than 2^20 polyline points");
      return;
    }
    const double tm = 0.5 * (ta + tb);
    const Vec2 pm = at(tm);
    refine(ta, pa, tm, pm, depth + 1, out);
    refine(tm, pm, tb, pb, depth + 1, out);
  }

  const FaceFrame& f_;
  const double tol_uv_;
  Handle(Geom2d_Curve) c_;
  std::size_t count_ = 0;
  double overshoot_ = 0.0, clamp_shift_ = 0.0;
};

/// Checks where one edge's polyline meets the next: within the vertex's tolerance in
/// 3-D, and without a jump of half a period (a loop around a periodic surface that
/// lacks its seam edge is no loop in (u, v)). Returns the 3-D gap.
double junction(const FaceFrame& f, const Vec2& from, const Vec2& to, double vertex_tolerance,
                const std::string& where) {
  const Vec2 d = to - from;
  if ((f.period_u > 0 && std::fabs(d.x()) > 0.5 * f.period_u) ||
      (f.period_v > 0 && std::fabs(d.y()) > 0.5 * f.period_v))
    face_error(where +
               " jumps by a period in (u, v): around a periodic surface it needs a seam edge");
  const double gap =
      (f.surface.evaluate(to.x(), to.y()) - f.surface.evaluate(from.x(), from.y())).norm();
  const double allowed = 2 * vertex_tolerance + kMappingTolerance * f.diagonal;
  if (gap > allowed)
    face_error(where + ": consecutive edges do not meet (3-D gap " + number_text(gap) +
               " > twice the vertex tolerance)");
  return gap;
}

/// The face's wires as loops in model parameters, face on the left.
std::vector<TrimLoop> trim_loops(const TopoDS_Face& fwd, const FaceFrame& frame, CadFace& info) {
  TrimSampler sampler(frame);
  const TopoDS_Wire outer = BRepTools::OuterWire(fwd);
  std::vector<TrimLoop> loops;
  double edge_tolerance = 0.0;
  int w = 0;
  for (TopExp_Explorer wx(fwd, TopAbs_WIRE); wx.More(); wx.Next(), ++w) {
    const TopoDS_Wire& wire = TopoDS::Wire(wx.Current());
    const std::string where = "wire " + std::to_string(w);
    int edges = 0;
    for (TopExp_Explorer ex(wire, TopAbs_EDGE); ex.More(); ex.Next()) ++edges;
    TrimLoop loop;
    loop.outer = wire.IsSame(outer);
    int visited = 0;
    double first_vertex_tolerance = 0.0;
    std::vector<Vec2> piece;
    for (BRepTools_WireExplorer we(wire, fwd); we.More(); we.Next(), ++visited) {
      const TopoDS_Edge& edge = we.Current();
      const std::string at_edge = where + ", edge " + std::to_string(visited);
      double first = 0, last = 0;
      const Handle(Geom2d_Curve) pc = BRep_Tool::CurveOnSurface(edge, fwd, first, last);
      if (pc.IsNull()) face_error(at_edge + " has no p-curve on the face");
      edge_tolerance = std::max(edge_tolerance, BRep_Tool::Tolerance(edge));
      const TopoDS_Vertex& vertex = we.CurrentVertex();
      const double vertex_tolerance = std::max(vertex.IsNull() ? 0.0 : BRep_Tool::Tolerance(vertex),
                                               BRep_Tool::Tolerance(edge));
      const bool reversed = edge.Orientation() == TopAbs_REVERSED;
      piece.clear();
      sampler.edge(pc, reversed ? last : first, reversed ? first : last, piece);
      if (loop.uv.empty()) {
        first_vertex_tolerance = vertex_tolerance;
      } else {
        // The edge starts where the previous one ended, up to the vertex tolerance.
        info.max_trim_gap =
            std::max(info.max_trim_gap,
                     junction(frame, loop.uv.back(), piece.front(), vertex_tolerance, at_edge));
        piece.erase(piece.begin());
      }
      loop.uv.insert(loop.uv.end(), piece.begin(), piece.end());
    }
    if (visited != edges)
      face_error(where + " is not one connected loop (" + std::to_string(visited) + " of " +
                 std::to_string(edges) + " edges in order)");
    if (loop.uv.size() < 2) face_error(where + " has no edges with p-curves");
    info.max_trim_gap =
        std::max(info.max_trim_gap, junction(frame, loop.uv.back(), loop.uv.front(),
                                             first_vertex_tolerance, where + " (closing)"));
    loop.uv.pop_back();  // the closing point repeats the first
    const double area = signed_area(loop.uv);
    if ((loop.outer && area < 0) || (!loop.outer && area > 0)) {
      std::reverse(loop.uv.begin(), loop.uv.end());
      ++info.reoriented_loops;
    }
    loops.push_back(std::move(loop));
  }
  info.max_trim_clamp = sampler.clamp_shift();
  // Clamping is one more deviation of the trim from its p-curve: allowed as far as
  // the sampling's own (or the edges' tolerance, when that is larger).
  if (sampler.overshoot() > kDomainOvershoot &&
      sampler.clamp_shift() > std::max(2 * edge_tolerance, frame.tol3))
    face_error("its trims leave the surface's parameter domain (by " +
               number_text(sampler.overshoot()) + " of its width, moving them by " +
               number_text(sampler.clamp_shift()) + " in 3-D when clamped)");
  return loops;
}

// ---------------------------------------------------------------------------
// One face.

/// Proves the (u, v) mapping: our surface at the mapped parameters against OCCT's face.
void check_mapping(const BRepAdaptor_Surface& occt, const NurbsSurface& s, const CadFace& info,
                   const Range& fu, const Range& fv, double tol) {
  constexpr int n = 5;
  // The face's bounds exactly (fu.lo + (fu.hi - fu.lo) may round past fu.hi): there
  // the maps take an overhang of the domain onto its ends.
  auto at = [](const Range& r, int i) {
    return i == 0 ? r.lo : i == n - 1 ? r.hi : r.lo + (r.hi - r.lo) * i / (n - 1);
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = at(fu, i), v = at(fv, j);
      const double mu = info.u.to_model(u), mv = info.v.to_model(v);
      // Beyond OCCT's range of the face (a p-curve's overshoot past a pole or an
      // end knot) the trims check the 3-D shift.
      if (!s.contains(mu, mv)) continue;
      const gp_Pnt p = occt.Value(u, v);
      const double d = (s.evaluate(mu, mv) - Vec3(p.X(), p.Y(), p.Z())).norm();
      if (!(d <= tol))
        face_error("its B-spline form does not reproduce OCCT's surface: off by " + number_text(d) +
                   " at OCCT (u, v) = (" + number_text(u) + ", " + number_text(v) + ")");
    }
}

/// The face's analytic definition (kernel/analytic_form.h): an elementary surface
/// placed by a rigid motion (a scaling would change what its parameters measure, so
/// such a face keeps only its B-spline), with the face's parameter maps. Checked like
/// the B-spline: the closed form at OCCT's (u, v) must be OCCT's point, or the face is
/// refused (our transcription of OCCT's surface would be wrong).
std::optional<AnalyticForm> analytic_form(const opencascade::handle<Geom_Surface>& s,
                                          const TopLoc_Location& loc, const CadFace& info,
                                          const BRepAdaptor_Surface& occt, const Range& fu,
                                          const Range& fv, double tol) {
  const auto e = Handle(Geom_ElementarySurface)::DownCast(s);
  if (e.IsNull()) return std::nullopt;
  gp_Ax3 ax = e->Position();
  if (!loc.IsIdentity()) {
    const gp_Trsf t = loc.Transformation();
    if (std::fabs(std::fabs(t.ScaleFactor()) - 1) > 1e-12) return std::nullopt;
    ax.Transform(t);
  }
  auto vec = [](const gp_XYZ& p) { return Vec3(p.X(), p.Y(), p.Z()); };
  const Frame f{vec(ax.Location().XYZ()), vec(ax.XDirection().XYZ()), vec(ax.YDirection().XYZ()),
                vec(ax.Direction().XYZ())};
  std::optional<AnalyticForm> form;
  try {
    if (Handle(Geom_Plane)::DownCast(s))
      form = AnalyticForm::plane(f, info.u, info.v);
    else if (const auto c = Handle(Geom_CylindricalSurface)::DownCast(s))
      form = AnalyticForm::cylinder(f, c->Radius(), info.u, info.v);
    else if (const auto k = Handle(Geom_ConicalSurface)::DownCast(s))
      form = AnalyticForm::cone(f, k->RefRadius(), k->SemiAngle(), info.u, info.v);
    else if (const auto p = Handle(Geom_SphericalSurface)::DownCast(s))
      form = AnalyticForm::sphere(f, p->Radius(), info.u, info.v);
    else if (const auto t = Handle(Geom_ToroidalSurface)::DownCast(s))
      form = AnalyticForm::torus(f, t->MajorRadius(), t->MinorRadius(), info.u, info.v);
  } catch (const ArgumentError&) {
    // A definition our validation refuses (a frame orthonormal only to OCCT's own
    // precision, say): the face keeps its B-spline, which is all it had before.
    return std::nullopt;
  }
  if (!form) return std::nullopt;
  constexpr int n = 5;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = fu.lo + (fu.hi - fu.lo) * i / (n - 1);
      const double v = fv.lo + (fv.hi - fv.lo) * j / (n - 1);
      const gp_Pnt p = occt.Value(u, v);
      const double d = (form->evaluate_source(u, v) - Vec3(p.X(), p.Y(), p.Z())).norm();
      if (!(d <= tol))
        face_error("its analytic definition does not reproduce OCCT's surface: off by " +
                   number_text(d) + " at OCCT (u, v) = (" + number_text(u) + ", " + number_text(v) +
                   ")");
    }
  return form;
}

ModelSurface convert_face(const TopoDS_Face& face, int k, double diagonal,
                          const CadReadOptions& options, CadFace& info) {
  const TopoDS_Face fwd = TopoDS::Face(face.Oriented(TopAbs_FORWARD));
  TopLoc_Location loc;
  const Handle(Geom_Surface) raw = BRep_Tool::Surface(fwd, loc);
  if (raw.IsNull()) face_error("the face has no surface");
  const Handle(Geom_Surface) s = base_surface(raw, info.occt_type);

  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  BRepTools::UVBounds(fwd, u0, u1, v0, v1);
  if (!(std::isfinite(u0) && std::isfinite(u1) && std::isfinite(v0) && std::isfinite(v1)) ||
      std::fabs(u0) > 1e99 || std::fabs(u1) > 1e99 || std::fabs(v0) > 1e99 || std::fabs(v1) > 1e99)
    face_error("the face is unbounded (no trimming wires on an infinite surface)");
  const Range fu{u0, u1}, fv{v0, v1};

  Converted c = to_bspline(s, fu, fv);
  // Move the B-spline's poles rather than the analytic surface: that keeps the
  // parameters for any affine map (a Geom_Plane under a scaling would change them).
  if (!loc.IsIdentity()) c.bs->Transform(loc.Transformation());
  info.face = k;
  info.converted = c.converted;
  NurbsSurface ns = to_nurbs(c);
  double su0, su1, sv0, sv1;
  s->Bounds(su0, su1, sv0, sv1);
  info.u = parameter_map(c.pu, ns.knots_u(), occt_range(fu, su0, su1, s->IsUPeriodic()));
  info.v = parameter_map(c.pv, ns.knots_v(), occt_range(fv, sv0, sv1, s->IsVPeriodic()));
  const BRepAdaptor_Surface occt(face, false);
  check_mapping(occt, ns, info, fu, fv, kMappingTolerance * diagonal);
  const FaceFrame frame{
      ns, occt, info, c.period_u, c.period_v, options.trim_tolerance * diagonal, diagonal};
  std::vector<TrimLoop> trims = trim_loops(fwd, frame, info);
  std::optional<AnalyticForm> form =
      analytic_form(s, loc, info, occt, fu, fv, kMappingTolerance * diagonal);
  return ModelSurface{"face " + std::to_string(k),
                      std::move(ns),
                      face.Orientation() == TopAbs_REVERSED,
                      std::move(trims),
                      "",
                      std::move(form)};
}

std::string origin_text(CadFormat format, int k, const CadFace& info) {
  std::string s = std::string(to_string(format)) + " face " + std::to_string(k);
  if (!info.entity.empty()) s += " (" + info.entity + ")";
  s += ": " + info.occt_type;
  if (info.converted) {
    s += ", converted exactly to a B-spline";
    if (!info.u.identity() || !info.v.identity())
      s += std::string("; model ") +
           (info.u.identity()   ? "v is"
            : info.v.identity() ? "u is"
                                : "u, v are") +
           " rational, not OCCT's angle (equal at the knots)";
  }
  return s;
}

CadModel convert_shape(const std::string& path, CadFormat format, const Source& src,
                       const CadReadOptions& options, std::string& place) {
  CadModel out;
  Bnd_Box box;
  BRepBndLib::Add(src.shape, box, false);
  if (box.IsVoid()) throw InputError(path, "", "the file holds no geometry");
  out.diagonal = std::sqrt(box.SquareExtent());
  if (!(out.diagonal > 0) || !std::isfinite(out.diagonal))
    throw InputError(
        path, "",
        "the part's bounding box is degenerate (diagonal " + number_text(out.diagonal) + ")");

  std::vector<std::pair<std::string, std::string>> failed;  // place, reason
  int k = 0;
  for (TopExp_Explorer ex(src.shape, TopAbs_FACE); ex.More(); ex.Next(), ++k) {
    const TopoDS_Face& face = TopoDS::Face(ex.Current());
    CadFace info;
    info.face = k;
    info.entity = entity_text(src, face, format);
    place = "face " + std::to_string(k) + (info.entity.empty() ? "" : " (" + info.entity + ")");
    try {
      ModelSurface ms = convert_face(face, k, out.diagonal, options, info);
      ms.origin = origin_text(format, k, info);
      out.model.surfaces.push_back(std::move(ms));
      out.faces.push_back(std::move(info));
    } catch (const FaceError& e) {
      failed.emplace_back(place, (info.occt_type.empty() ? "" : info.occt_type + ": ") + e.reason);
    } catch (const Standard_Failure& e) {
      failed.emplace_back(place,
                          (info.occt_type.empty() ? "" : info.occt_type + ": ") + failure_text(e));
    }
  }
  place.clear();
  if (k == 0)
    throw InputError(path, "", std::string("the ") + to_string(format) + " file holds no faces");
  if (!failed.empty()) {
    std::string detail = "cannot convert: " + failed.front().second;
    if (failed.size() > 1) {
      detail += "; " + std::to_string(failed.size() - 1) + " more face" +
                (failed.size() > 2 ? "s" : "") + " cannot be converted:";
      for (std::size_t i = 1; i < failed.size() && i <= 5; ++i)
        detail += (i > 1 ? ";" : "") + std::string(" ") + failed[i].first + ": " + failed[i].second;
      if (failed.size() > 6) detail += "; ...";
    }
    throw InputError(path, failed.front().first, detail);
  }
  out.model.units = "mm";
  return out;
}

void check_readable(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "", "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw InputError(path, "",
                     std::string("cannot open: ") + (err ? std::strerror(err) : "unknown error"));
  }
}

CadModel read_locked(const std::string& path, CadFormat format, const CadReadOptions& options,
                     const OcctSession& session, std::string& place) {
  const Source src = read_source(path, format, session);
  return convert_shape(path, format, src, options, place);
}

}  // namespace

CadModel occt_read_cad_model(const std::string& path, CadFormat format,
                             const CadReadOptions& options) {
  check_readable(path);
  if (!(options.trim_tolerance > 0) || !std::isfinite(options.trim_tolerance))
    throw ArgumentError("read_cad_model: trim_tolerance must be positive and finite");
  const std::lock_guard<std::mutex> lock(cad_mutex());
  const OcctSession session;
  std::string place;
  try {
    // All the work happens in a callee: when a signal inside OCCT jumps back here,
    // no object of this frame is skipped over.
    OCC_CATCH_SIGNALS
    return read_locked(path, format, options, session, place);
  } catch (const Standard_Failure& e) {
    throw InputError(path, place, failure_text(e) + captured(session));
  }
}

}  // namespace regionmill

extern "C" __attribute__((visibility("default"))) const regionmill::CadModuleApi*
regionmill_cad_module_api() {
  static const regionmill::CadModuleApi api{regionmill::kCadModuleAbi,
                                            &regionmill::occt_read_cad_model};
  return &api;
}
