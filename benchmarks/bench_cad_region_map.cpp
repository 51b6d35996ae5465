// The certified region map of whole CAD parts against OCCT's uncertified sampling,
// side by side in one run, from the file on disk each time:
//   regionmill  read_cad_model(part) + compute_region_map() at default options
//               (threads: all cores, and one thread);
//   OCCT        STEPControl_Reader / IGESControl_Reader (read + transfer), then per face
//               BRepTools::UVBounds, a 64 x 64 grid of cell centres, each classified
//               against the face's trims (BRepTopAdaptor_FClass2d) and, when inside,
//               GeomLProp_SLProps' Gaussian curvature (one thread: OCCT's sampling is serial).
// The first gives every face's convex / concave / saddle / developable areas with
// certified signs and the parabolic curves; the second a pixel map of signs that nobody
// vouches for. Parts: OCCT's samples (linkrods, hammer, bearing) and, when
// ../shared/data is beside the repository, Ventilator, ec_turbine-A and splinecage.
//
//   build/benchmarks/bench_cad_region_map   (closes with the table of times and ratios)
#include <benchmark/benchmark.h>
#include <BRepAdaptor_Surface.hxx>
#include <BRepLProp_SLProps.hxx>
#include <BRepTools.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <IGESControl_Reader.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <Precision.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <regionmill/classification/region_map.h>
#include <regionmill/io/cad_reader.h>

using namespace regionmill;

namespace {

struct Part {
  std::string name, path;
  CadFormat format;
};

std::vector<Part> parts() {
  std::vector<Part> out;
  const std::string occt = REGIONMILL_OCCT_DATA;
  const std::string shared = std::string(REGIONMILL_SOURCE_DIR) + "/../shared/data";
  const std::vector<Part> all = {{"linkrods", occt + "/step/linkrods.step", CadFormat::Step},
                                 {"hammer", occt + "/iges/hammer.iges", CadFormat::Iges},
                                 {"bearing", occt + "/iges/bearing.iges", CadFormat::Iges},
                                 {"Ventilator", shared + "/Ventilator.stp", CadFormat::Step},
                                 {"ec_turbine-A", shared + "/ec_turbine-A.stp", CadFormat::Step},
                                 {"splinecage", shared + "/splinecage.stp", CadFormat::Step}};
  for (const Part& p : all)
    if (std::filesystem::exists(p.path)) out.push_back(p);
  return out;
}

struct Outcome {
  int faces = 0;
  double undecided = 0;  ///< fraction of the part's area
  long exact_skipped = 0, nodes_skipped = 0;
  long samples = 0, occt_faces = 0;
};
std::map<std::string, Outcome> outcomes;

void BM_RegionMap(benchmark::State& state, const Part& p, unsigned threads) {
  RegionMapOptions o;
  o.threads = threads;
  for (auto _ : state) {
    const CadModel m = read_cad_model(p.path, p.format);
    const RegionMap map = compute_region_map(m.model, o);
    Outcome& out = outcomes[p.name];
    out.faces = static_cast<int>(m.model.surfaces.size());
    out.undecided = map.totals.total() > 0 ? map.totals.undecided / map.totals.total() : 0;
    out.exact_skipped = map.stats.exact_skipped;
    out.nodes_skipped = map.stats.nodes_skipped;
  }
}

TopoDS_Shape occt_read(const Part& p) {
  if (p.format == CadFormat::Iges) {
    IGESControl_Reader r;
    r.ReadFile(p.path.c_str());
    r.TransferRoots();
    return r.OneShape();
  }
  STEPControl_Reader r;
  r.ReadFile(p.path.c_str());
  r.TransferRoots();
  return r.OneShape();
}

void BM_OcctSampling(benchmark::State& state, const Part& p) {
  constexpr int kGrid = 64;
  for (auto _ : state) {
    const TopoDS_Shape shape = occt_read(p);
    long samples = 0, faces = 0, positive = 0;
    for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next(), ++faces) {
      const TopoDS_Face& face = TopoDS::Face(ex.Current());
      double u0, u1, v0, v1;
      BRepTools::UVBounds(face, u0, u1, v0, v1);
      BRepTopAdaptor_FClass2d inside(face, Precision::PConfusion());
      const BRepAdaptor_Surface surface(face);
      BRepLProp_SLProps props(surface, 2, Precision::Confusion());
      for (int i = 0; i < kGrid; ++i)
        for (int j = 0; j < kGrid; ++j) {
          const double u = u0 + (u1 - u0) * (i + 0.5) / kGrid,
                       v = v0 + (v1 - v0) * (j + 0.5) / kGrid;
          if (inside.Perform(gp_Pnt2d(u, v)) != TopAbs_IN) continue;
          props.SetParameters(u, v);
          ++samples;
          if (props.IsCurvatureDefined() && props.GaussianCurvature() > 0) ++positive;
        }
    }
    benchmark::DoNotOptimize(positive);
    outcomes[p.name].samples = samples;
    outcomes[p.name].occt_faces = faces;
  }
}

/// Console output, then one table: seconds per part and the ratios to OCCT.
class TableReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      std::string name = r.benchmark_name();
      const std::string suffix = "/real_time";
      if (name.size() > suffix.size() &&
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
        name.resize(name.size() - suffix.size());
      seconds_[name] = r.GetAdjustedRealTime() / 1e3;
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf(
        "\n| part | faces | regionmill (all cores) | regionmill (1 thread) | OCCT 64x64 sampling "
        "| ratio (all cores / OCCT) | ratio (1 thread / OCCT) | undecided area | budgets hit "
        "|\n|---|---|---|---|---|---|---|---|---|\n");
    for (const Part& p : parts()) {
      const double all = seconds_["RegionMap/" + p.name + "/threads:all"],
                   one = seconds_["RegionMap/" + p.name + "/threads:1"],
                   occt = seconds_["OcctSampling/" + p.name];
      if (!(occt > 0)) continue;
      const Outcome& o = outcomes[p.name];
      std::printf(
          "| %s | %d | %.3f s | %.3f s | %.3f s (%ld points) | %.2f | %.2f | %.1e | %s |\n",
          p.name.c_str(), o.faces, all, one, occt, o.samples, all / occt, one / occt, o.undecided,
          o.exact_skipped + o.nodes_skipped == 0 ? "none"
                                                 : (std::to_string(o.exact_skipped) + " exact, " +
                                                    std::to_string(o.nodes_skipped) + " nodes")
                                                       .c_str());
    }
  }

 private:
  std::map<std::string, double> seconds_;
};

}  // namespace

int main(int argc, char** argv) {
  Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
  static const std::vector<Part> ps = parts();
  for (const Part& p : ps) {
    benchmark::RegisterBenchmark(("RegionMap/" + p.name + "/threads:all").c_str(), BM_RegionMap, p,
                                 0u)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("RegionMap/" + p.name + "/threads:1").c_str(), BM_RegionMap, p,
                                 1u)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("OcctSampling/" + p.name).c_str(), BM_OcctSampling, p)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
