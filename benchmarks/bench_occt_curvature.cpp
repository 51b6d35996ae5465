// Certified sign of the Gaussian curvature per point (PointClassifier::kappa_sign)
// against OCCT's GeomLProp_SLProps (SetParameters + GaussianCurvature) per point,
// side by side on the same faces and points: the B-spline faces of OCCT's sample
// parts (linkrods.step, hammer.iges, bearing.iges), a 9 x 9 grid of cell centres
// per face, kept where it lies inside the face's trims. One thread.
//
//   build/benchmarks/bench_occt_curvature     (prints the ratio and the share of
//                                               signs that needed exact arithmetic)
#include <benchmark/benchmark.h>
#include <BRepAdaptor_Surface.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <GeomLProp_SLProps.hxx>
#include <IGESControl_Reader.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <Precision.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/point_classifier.h"
#include "io/cad_reader.h"
#include "kernel/trim_loops.h"

using namespace regionmill;

namespace {

struct Face {
  std::string part;
  std::shared_ptr<const NurbsSurface> ours;
  bool flip = false;
  Handle(Geom_Surface) occt;  ///< the face's surface, located, as OCCT users evaluate it
};

struct Query {
  int face;
  double u, v;
};

struct Workload {
  std::vector<Face> faces;
  std::vector<Query> points;
  /// The points where K != 0: there the sign needs no proof that something vanishes,
  /// which (on developable patches) only exact arithmetic can give.
  std::vector<Query> nonzero;
  std::map<std::string, std::pair<int, int>> per_part;  ///< faces, points
};

TopoDS_Shape occt_shape(const std::string& path, bool iges) {
  if (iges) {
    IGESControl_Reader r;
    r.ReadFile(path.c_str());
    r.TransferRoots();
    return r.OneShape();
  }
  STEPControl_Reader r;
  r.ReadFile(path.c_str());
  r.TransferRoots();
  return r.OneShape();
}

const Workload& workload() {
  static const Workload w = [] {
    Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
    Workload out;
    const std::string data = REGIONMILL_OCCT_DATA;
    for (const auto& [rel, iges] :
         std::vector<std::pair<std::string, bool>>{{"step/linkrods.step", false},
                                                   {"iges/hammer.iges", true},
                                                   {"iges/bearing.iges", true}}) {
      const std::string path = data + "/" + rel;
      const CadModel m = read_cad_model(path, iges ? CadFormat::Iges : CadFormat::Step);
      const TopoDS_Shape shape = occt_shape(path, iges);
      int k = 0, faces = 0, points = 0;
      for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next(), ++k) {
        const TopoDS_Face& face = TopoDS::Face(ex.Current());
        if (BRepAdaptor_Surface(face, false).GetType() != GeomAbs_BSplineSurface) continue;
        const ModelSurface& ms = m.model.surfaces[static_cast<std::size_t>(k)];
        out.faces.push_back({rel, std::make_shared<const NurbsSurface>(ms.surface), ms.flip_normal,
                             BRep_Tool::Surface(face)});
        ++faces;
        double u0, u1, v0, v1;
        BRepTools::UVBounds(face, u0, u1, v0, v1);
        for (int i = 0; i < 9; ++i)
          for (int j = 0; j < 9; ++j) {
            const double u = u0 + (u1 - u0) * (i + 0.5) / 9, v = v0 + (v1 - v0) * (j + 0.5) / 9;
            if (!inside_trims(ms, Vec2(u, v))) continue;
            out.points.push_back({static_cast<int>(out.faces.size()) - 1, u, v});
            ++points;
          }
      }
      out.per_part[rel] = {faces, points};
    }
    std::vector<PointClassifier> cls;
    for (const Face& f : out.faces) cls.emplace_back(f.ours, f.flip);
    for (const Query& q : out.points)
      if (cls[static_cast<std::size_t>(q.face)].kappa_sign(q.u, q.v).sign != Sign::Zero)
        out.nonzero.push_back(q);
    return out;
  }();
  return w;
}

/// Which points a benchmark runs over: all of them (arg 0) or those with K != 0.
const std::vector<Query>& points_for(const benchmark::State& state) {
  return state.range(0) == 0 ? workload().points : workload().nonzero;
}

void BM_CertifiedKappaSign(benchmark::State& state) {
  const Workload& w = workload();
  const std::vector<Query>& points = points_for(state);
  std::vector<PointClassifier> cls;
  for (const Face& f : w.faces) cls.emplace_back(f.ours, f.flip);
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& q = points[i];
    if (++i == points.size()) i = 0;
    benchmark::DoNotOptimize(cls[static_cast<std::size_t>(q.face)].kappa_sign(q.u, q.v));
  }
  state.SetItemsProcessed(state.iterations());
  SignStats total;
  for (const PointClassifier& c : cls) total += c.stats();
  const double n = static_cast<double>(total.total());
  state.counters["static%"] = 100.0 * total.static_filter / n;
  state.counters["interval%"] = 100.0 * total.interval / n;
  state.counters["exact%"] = 100.0 * total.exact / n;
}
BENCHMARK(BM_CertifiedKappaSign)->ArgName("nonzero_only")->Arg(0)->Arg(1);

void BM_OcctGaussianCurvature(benchmark::State& state) {
  const Workload& w = workload();
  const std::vector<Query>& points = points_for(state);
  std::vector<GeomLProp_SLProps> props;
  for (const Face& f : w.faces) props.emplace_back(f.occt, 2, Precision::Confusion());
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& q = points[i];
    if (++i == points.size()) i = 0;
    GeomLProp_SLProps& p = props[static_cast<std::size_t>(q.face)];
    p.SetParameters(q.u, q.v);
    benchmark::DoNotOptimize(p.IsCurvatureDefined() ? p.GaussianCurvature() : 0.0);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OcctGaussianCurvature)->ArgName("nonzero_only")->Arg(0)->Arg(1);

/// Who decided the signs, per part: one untimed pass over every point.
std::string stage_shares() {
  const Workload& w = workload();
  std::string out;
  for (const auto& [part, counts] : w.per_part) {
    std::map<int, std::unique_ptr<PointClassifier>> cls;
    SignStats s;
    for (const Query& q : w.points) {
      const Face& f = w.faces[static_cast<std::size_t>(q.face)];
      if (f.part != part) continue;
      auto& c = cls[q.face];
      if (!c) c = std::make_unique<PointClassifier>(f.ours, f.flip);
      c->kappa_sign(q.u, q.v);
    }
    for (const auto& [k, c] : cls) s += c->stats();
    const double n = static_cast<double>(s.total());
    char line[256];
    std::snprintf(
        line, sizeof line,
        "  %-20s %3d B-spline faces, %5d points: static filter %6.2f %%, interval %5.2f %%, "
        "exact %5.2f %%\n",
        part.c_str(), counts.first, counts.second, 100.0 * s.static_filter / n,
        100.0 * s.interval / n, 100.0 * s.exact / n);
    out += line;
  }
  return out;
}

/// Console output plus the closing ratio and the stage shares.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      auto it = r.counters.find("items_per_second");
      if (it != r.counters.end()) rate_[r.benchmark_name()] = it->second.value;
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const Workload& w = workload();
    for (const char* arg : {"0", "1"}) {
      const double ours = rate_[std::string("BM_CertifiedKappaSign/nonzero_only:") + arg];
      const double occt = rate_[std::string("BM_OcctGaussianCurvature/nonzero_only:") + arg];
      if (ours > 0 && occt > 0)
        std::printf(
            "%s (%zu): certified sign of K %.3f M points/s, OCCT GeomLProp_SLProps K %.3f M "
            "points/s, ratio certified/OCCT = %.3f\n",
            *arg == '0' ? "all points" : "points with K != 0",
            *arg == '0' ? w.points.size() : w.nonzero.size(), ours / 1e6, occt / 1e6, ours / occt);
    }
    std::printf("who decided the sign of K (same points):\n%s", stage_shares().c_str());
  }

 private:
  std::map<std::string, double> rate_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
