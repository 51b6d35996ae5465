// Toolpaths, two benchmarks:
//  * MillTeapot: plan_toolpath on the teapot at r = rho = 2 % of its size and scallop
//    h = 1e-3 and 1e-4 of it, per strategy; the label gives the lengths and the ratio to
//    the ball-only toolpath of the same h.
//  * MillPart: whole real parts as `regionmill mill` and `verify` take them (orientation
//    auto, r = rho = 1 %, h = 0.05 % of the control box's diagonal): the region map alone
//    (compute_region_map at default options, what `classify` computes), the mill job
//    (plan, link, documents in memory) and the independent check of its report.json,
//    side by side. Parts: the teapot (5 runs, the median), OCCT's samples (linkrods,
//    hammer, bearing) and, when ../shared/data is beside the repository, Ventilator,
//    ec_turbine-A and splinecage. It closes with a table of times, ratios and the flat
//    end's area share.
//
//   build/benchmarks/bench_mill                       (all)
//   build/benchmarks/bench_mill --benchmark_filter=MillPart
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <regionmill/classification/region_map.h>
#include <regionmill/io/loaded_model.h>
#include <regionmill/io/mill_job.h>
#include <regionmill/io/surface_reader.h>
#include <regionmill/io/toolpath_report_reader.h>
#include <regionmill/toolpath/toolpath_planner.h>
#include <regionmill/verify/toolpath_check.h>

using namespace regionmill;

namespace {

const Model& teapot() {
  static const Model m = read_model(std::string(REGIONMILL_SOURCE_DIR) + "/data/teapot.bpt");
  return m;
}

// range(0): -log10(h / size); range(1): 0 adaptive, 1 paper, 2 ball-only.
void BM_MillTeapot(benchmark::State& state) {
  const double size = teapot().control_box().diagonal();
  MillOptions o;
  o.tool_radius = 0.02 * size;
  o.scallop = size * (state.range(0) == 3 ? 1e-3 : 1e-4);
  o.strategy = state.range(1) == 0   ? MillStrategy::Adaptive
               : state.range(1) == 1 ? MillStrategy::Paper
                                     : MillStrategy::BallOnly;
  o.flip_normals = true;
  MillResult last;
  for (auto _ : state) {
    last = plan_toolpath(teapot(), o);
    // A copy: DoNotOptimize on the member itself (GCC 12, benchmark 1.7.1, "+m,r")
    // left the member unwritten in this program.
    double sink = last.summary.flat_length;
    benchmark::DoNotOptimize(sink);
  }
  const MillSummary& s = last.summary;
  // The figures go in the label: this Google Benchmark (1.7.1, Debian) mixed up several
  // user counters of one run in our tests, so they are printed as text instead.
  char label[320];
  const double planned = s.planned_flat_length + s.planned_ball_length;
  std::snprintf(label, sizeof label,
                "%s passes=%ld planned=%.1f ball_only=%.1f planned_ratio=%.3f emitted=%.1f "
                "interference_s=%.2f trim_agree=%d",
                to_string(o.strategy), s.flat_passes + s.ball_passes, planned, s.ball_only_length,
                s.ball_only_length > 0 ? planned / s.ball_only_length : 0.0, s.total_length(),
                last.interference.seconds, last.cross_check.agree ? 1 : 0);
  state.SetLabel(label);
}
void BM_MillTeapot_register() {
  benchmark::RegisterBenchmark("BM_MillTeapot", BM_MillTeapot)
      ->ArgsProduct({{3, 4}, {0, 1, 2}})
      ->Unit(benchmark::kMillisecond)
      // Wall time: the planner runs on all cores (the main thread's CPU time undercounts).
      ->UseRealTime()
      ->Iterations(1);
}

struct Part {
  std::string name, path;
  int runs = 1;
};

std::vector<Part> parts() {
  const std::string occt = REGIONMILL_OCCT_DATA;
  const std::string shared = std::string(REGIONMILL_SOURCE_DIR) + "/../shared/data";
  const std::vector<Part> all = {
      {"teapot", std::string(REGIONMILL_SOURCE_DIR) + "/data/teapot.bpt", 5},
      {"linkrods", occt + "/step/linkrods.step"},
      {"hammer", occt + "/iges/hammer.iges"},
      {"bearing", occt + "/iges/bearing.iges"},
      {"Ventilator", shared + "/Ventilator.stp"},
      {"ec_turbine-A", shared + "/ec_turbine-A.stp"},
      {"splinecage", shared + "/splinecage.stp"}};
  std::vector<Part> out;
  for (const Part& p : all)
    if (!occt.empty() || p.name == "teapot" || p.path.find(shared) == 0)
      if (std::filesystem::exists(p.path)) out.push_back(p);
  return out;
}

/// Per part, per run: seconds of the three stages and what the plan and check found.
struct PartRun {
  double map = 0, mill = 0, verify = 0;
  int faces = 0;
  double flat_share = 0, flat_best = 0, convex = 0, ratio = 0;
  bool pass = false;
};
std::map<std::string, std::vector<PartRun>> part_runs;

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void BM_MillPart(benchmark::State& state, const Part& p) {
  // Read once, outside the timings (the three stages read the same file).
  const LoadedModel m = take_all_surfaces(read_surface_file(p.path));
  const double diag = m.model.control_box().diagonal();
  MillJobOptions o;
  o.plan.tool_radius = 0.01 * diag;
  o.plan.scallop = 0.0005 * diag;
  o.source = p.path;
  for (auto _ : state) {
    PartRun run;
    run.faces = static_cast<int>(m.model.surfaces.size());
    auto t = std::chrono::steady_clock::now();
    const RegionMap map = compute_region_map(m.model, RegionMapOptions{});
    run.map = since(t);
    benchmark::DoNotOptimize(map.totals.convex);
    t = std::chrono::steady_clock::now();
    const MillJob job = run_mill_job(m, o);
    run.mill = since(t);
    t = std::chrono::steady_clock::now();
    const ToolpathReport report = parse_toolpath_report(job.documents.report_json, "report.json");
    const ToolpathCheckResult check = check_toolpath(m.model, report.toolpath, {});
    run.verify = since(t);
    const ToolAreas& a = job.result.areas;
    run.flat_share = a.share(a.totals.flat);
    run.flat_best = a.share(a.totals.flat_eligible());
    run.convex = a.share(a.totals.convex);
    run.ratio = job.result.summary.ratio_to_ball_only();
    run.pass = check.passed();
    part_runs[p.name].push_back(run);
    state.SetIterationTime(run.map + run.mill + run.verify);
  }
}

/// Console output, then one table: the median run per part.
class TableReporter : public benchmark::ConsoleReporter {
 public:
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf(
        "\n| part | faces | region map | mill (plan, link, documents) | mill / map | verify "
        "| verify / mill | flat end's area | convex | flat end's best | ratio to ball-only | "
        "verify |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const Part& p : parts()) {
      std::vector<PartRun> runs = part_runs[p.name];
      if (runs.empty()) continue;
      // The median by mill time (the runs' other figures are the same plan's).
      std::sort(runs.begin(), runs.end(),
                [](const PartRun& x, const PartRun& y) { return x.mill < y.mill; });
      const PartRun& r = runs[runs.size() / 2];
      std::printf(
          "| %s | %d | %.2f s | %.2f s%s | %.1f | %.2f s | %.2f | %.1f %% | %.1f %% | %.1f %% | "
          "%.2f | %s |\n",
          p.name.c_str(), r.faces, r.map, r.mill,
          runs.size() > 1 ? (" (median of " + std::to_string(runs.size()) + ")").c_str() : "",
          r.mill / r.map, r.verify, r.verify / r.mill, 100 * r.flat_share, 100 * r.convex,
          100 * r.flat_best, r.ratio, r.pass ? "PASS" : "FAIL");
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  BM_MillTeapot_register();
  static const std::vector<Part> ps = parts();
  for (const Part& p : ps)
    benchmark::RegisterBenchmark(("MillPart/" + p.name).c_str(), BM_MillPart, p)
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime()
        ->Iterations(p.runs);
  benchmark::Initialize(&argc, argv);
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
