// Certified sign of the Gaussian curvature per point (PointClassifier::kappa_sign)
// against OCCT's GeomLProp_SLProps (SetParameters + GaussianCurvature) per point,
// side by side on the same faces and points: the B-spline faces of OCCT's sample
// parts (linkrods.step, hammer.iges, bearing.iges), an n x n grid of cell centres
// per face (n = 9 and 32), kept where it lies inside the face's trims. One thread.
//
// Our classifier answers densely queried patches from a certified sign tree
// (PointClassifierOptions::tree_after): "tree" times the queries once the trees exist,
// "cold" times whole passes with fresh classifiers (tree building included, amortised
// over the pass), "other points" queries elsewhere on the faces once the trees exist,
// "pointwise" the three pointwise stages alone.
//
//   build/benchmarks/bench_occt_curvature     (prints the ratios and the share of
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

#include <regionmill/classification/point_classifier.h>
#include <regionmill/io/cad_reader.h>
#include <regionmill/kernel/trim_loops.h>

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
  /// Other points of the same faces: the grid shifted by (0.31, 0.27) of a cell.
  std::vector<Query> shifted;
  std::size_t nonzero = 0;                              ///< points where K != 0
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

Workload make_workload(int grid) {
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
      for (int i = 0; i < grid; ++i)
        for (int j = 0; j < grid; ++j) {
          const double u = u0 + (u1 - u0) * (i + 0.5) / grid, v = v0 + (v1 - v0) * (j + 0.5) / grid;
          if (!inside_trims(ms, Vec2(u, v))) continue;
          out.points.push_back({static_cast<int>(out.faces.size()) - 1, u, v});
          ++points;
        }
      for (int i = 0; i < grid; ++i)
        for (int j = 0; j < grid; ++j) {
          const double u = u0 + (u1 - u0) * (i + 0.81) / grid,
                       v = v0 + (v1 - v0) * (j + 0.77) / grid;
          if (inside_trims(ms, Vec2(u, v)))
            out.shifted.push_back({static_cast<int>(out.faces.size()) - 1, u, v});
        }
    }
    out.per_part[rel] = {faces, points};
  }
  std::vector<PointClassifier> cls;
  for (const Face& f : out.faces) cls.emplace_back(f.ours, f.flip);
  for (const Query& q : out.points)
    if (cls[static_cast<std::size_t>(q.face)].kappa_sign(q.u, q.v).sign != Sign::Zero)
      ++out.nonzero;
  return out;
}

const Workload& workload(int grid) {
  static std::map<int, Workload> cache;
  auto it = cache.find(grid);
  if (it == cache.end()) it = cache.emplace(grid, make_workload(grid)).first;
  return it->second;
}

std::vector<PointClassifier> classifiers(const Workload& w, const PointClassifierOptions& o) {
  std::vector<PointClassifier> cls;
  for (const Face& f : w.faces) cls.emplace_back(f.ours, f.flip, o);
  return cls;
}

void pass(std::vector<PointClassifier>& cls, const Workload& w) {
  for (const Query& q : w.points)
    benchmark::DoNotOptimize(cls[static_cast<std::size_t>(q.face)].kappa_sign(q.u, q.v));
}

void time_queries(benchmark::State& state, std::vector<PointClassifier>& cls,
                  const std::vector<Query>& points) {
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& q = points[i];
    if (++i == points.size()) i = 0;
    benchmark::DoNotOptimize(cls[static_cast<std::size_t>(q.face)].kappa_sign(q.u, q.v));
  }
  state.SetItemsProcessed(state.iterations());
}

/// Queries once every patch that gets a tree has it (one untimed pass first).
void BM_CertifiedKappaSign_Tree(benchmark::State& state) {
  const Workload& w = workload(static_cast<int>(state.range(0)));
  std::vector<PointClassifier> cls = classifiers(w, {});
  pass(cls, w);
  time_queries(state, cls, w.points);
}
BENCHMARK(BM_CertifiedKappaSign_Tree)->ArgName("grid")->Arg(9)->Arg(32);

/// Trees built by one pass over the grid, then queries at other points (the shifted grid):
/// cells there may still be split, and points next to K = 0 are new.
void BM_CertifiedKappaSign_TreeOtherPoints(benchmark::State& state) {
  const Workload& w = workload(static_cast<int>(state.range(0)));
  std::vector<PointClassifier> cls = classifiers(w, {});
  pass(cls, w);
  time_queries(state, cls, w.shifted);
}
BENCHMARK(BM_CertifiedKappaSign_TreeOtherPoints)->ArgName("grid")->Arg(9)->Arg(32);

/// Whole passes with fresh classifiers: tree building amortised over the pass.
void BM_CertifiedKappaSign_Cold(benchmark::State& state) {
  const Workload& w = workload(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    std::vector<PointClassifier> cls = classifiers(w, {});
    pass(cls, w);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(w.points.size()));
}
BENCHMARK(BM_CertifiedKappaSign_Cold)
    ->ArgName("grid")
    ->Arg(9)
    ->Arg(32)
    ->Unit(benchmark::kMillisecond);

/// The pointwise stages alone (static filter, interval, exact) on every query.
void BM_CertifiedKappaSign_Pointwise(benchmark::State& state) {
  const Workload& w = workload(static_cast<int>(state.range(0)));
  PointClassifierOptions o;
  o.tree_after = -1;
  std::vector<PointClassifier> cls = classifiers(w, o);
  time_queries(state, cls, w.points);
}
BENCHMARK(BM_CertifiedKappaSign_Pointwise)->ArgName("grid")->Arg(9)->Arg(32);

void BM_OcctGaussianCurvature(benchmark::State& state) {
  const Workload& w = workload(static_cast<int>(state.range(0)));
  std::vector<GeomLProp_SLProps> props;
  for (const Face& f : w.faces) props.emplace_back(f.occt, 2, Precision::Confusion());
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& q = w.points[i];
    if (++i == w.points.size()) i = 0;
    GeomLProp_SLProps& p = props[static_cast<std::size_t>(q.face)];
    p.SetParameters(q.u, q.v);
    benchmark::DoNotOptimize(p.IsCurvatureDefined() ? p.GaussianCurvature() : 0.0);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OcctGaussianCurvature)->ArgName("grid")->Arg(9)->Arg(32);

/// How the signs were obtained, per part, in one pass with default options: answered by a
/// tree cell, by a zero patch, or pointwise by stage; and exact computations per query
/// (pointwise exact evaluations plus the one exact proof per developable patch).
std::string stage_shares(int grid) {
  const Workload& w = workload(grid);
  std::string out;
  std::uint64_t all_queries = 0, all_exact = 0, all_zero = 0;
  for (const auto& [part, counts] : w.per_part) {
    std::map<int, std::unique_ptr<PointClassifier>> cls;
    for (const Query& q : w.points) {
      const Face& f = w.faces[static_cast<std::size_t>(q.face)];
      if (f.part != part) continue;
      auto& c = cls[q.face];
      if (!c) c = std::make_unique<PointClassifier>(f.ours, f.flip);
      c->kappa_sign(q.u, q.v);
    }
    // The first pass (fresh classifiers: the first queries of a patch go pointwise, then
    // the trees are built) ...
    SignStats s;
    PointClassifierStats t;
    for (const auto& [k, c] : cls) {
      s += c->stats();
      t.tree_cells += c->cache_stats().tree_cells;
      t.zero_patches += c->cache_stats().zero_patches;
      t.pointwise += c->cache_stats().pointwise;
      t.pointwise_exact += c->cache_stats().pointwise_exact;
      t.patch_exact_proofs += c->cache_stats().patch_exact_proofs;
      t.zero_patch_proofs += c->cache_stats().zero_patch_proofs;
    }
    // ... and a second pass over the same points, as the timed "tree" benchmark runs.
    for (const Query& q : w.points)
      if (w.faces[static_cast<std::size_t>(q.face)].part == part) cls[q.face]->kappa_sign(q.u, q.v);
    std::uint64_t after = 0;
    for (const auto& [k, c] : cls) after += c->cache_stats().pointwise;
    const double n = static_cast<double>(s.total());
    char line[640];
    std::snprintf(
        line, sizeof line,
        "  %-20s %3d B-spline faces, %6d points: tree cell %6.2f %%, zero patch %6.2f %%, "
        "pointwise "
        "%6.2f %% (exact %.3f %%); exact computations %.3f %% of queries "
        "(%llu pointwise + %llu patches, %llu of them K == 0); second pass: pointwise %.3f %%\n",
        part.c_str(), counts.first, counts.second, 100.0 * t.tree_cells / n,
        100.0 * t.zero_patches / n, 100.0 * t.pointwise / n, 100.0 * t.pointwise_exact / n,
        100.0 * static_cast<double>(t.pointwise_exact + t.patch_exact_proofs) / n,
        static_cast<unsigned long long>(t.pointwise_exact),
        static_cast<unsigned long long>(t.patch_exact_proofs),
        static_cast<unsigned long long>(t.zero_patch_proofs),
        100.0 * static_cast<double>(after - t.pointwise) / n);
    out += line;
    all_queries += s.total();
    all_exact += t.pointwise_exact + t.patch_exact_proofs;
    all_zero += t.zero_patch_proofs;
  }
  char line[200];
  std::snprintf(line, sizeof line,
                "  all parts: exact computations %.3f %% of %llu queries (%llu, of which %llu "
                "prove K == 0 on a patch)\n",
                100.0 * static_cast<double>(all_exact) / static_cast<double>(all_queries),
                static_cast<unsigned long long>(all_queries),
                static_cast<unsigned long long>(all_exact),
                static_cast<unsigned long long>(all_zero));
  out += line;
  return out;
}

/// Console output plus the closing ratios and the stage shares.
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
    for (int grid : {9, 32}) {
      const std::string g = "/grid:" + std::to_string(grid);
      const double occt = rate_["BM_OcctGaussianCurvature" + g];
      if (occt <= 0) continue;
      const Workload& w = workload(grid);
      std::printf(
          "grid %d x %d per face (%zu points, %zu with K != 0): OCCT GeomLProp_SLProps %.3f M "
          "points/s\n",
          grid, grid, w.points.size(), w.nonzero, occt / 1e6);
      for (const char* m : {"Tree", "TreeOtherPoints", "Cold", "Pointwise"}) {
        const double ours = rate_[std::string("BM_CertifiedKappaSign_") + m + g];
        if (ours > 0)
          std::printf("  certified (%-15s) %8.3f M points/s, ratio certified/OCCT = %.3f\n", m,
                      ours / 1e6, ours / occt);
      }
      std::printf("  how the signs were obtained (default options, one pass):\n%s",
                  stage_shares(grid).c_str());
    }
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
