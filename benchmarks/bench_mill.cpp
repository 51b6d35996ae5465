// Teapot toolpath: plan_toolpath at r = rho = 2 % of the teapot's size and
// scallop h = 1e-3 and 1e-4 of it, per strategy; counters give the lengths and the
// ratio to the ball-only toolpath of the same h.
//
//   build/benchmarks/bench_mill
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include <regionmill/io/surface_reader.h>
#include <regionmill/toolpath/toolpath_planner.h>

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
BENCHMARK(BM_MillTeapot)
    ->ArgsProduct({{3, 4}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond)
    // Wall time: the planner runs on all cores (the main thread's CPU time undercounts).
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
