// Teapot classification (region map + parabolic curves) at tolerances 1e-3 .. 1e-6,
// with the share of quadtree cells decided by interval vs exact arithmetic.
//
//   build/benchmarks/bench_classify
#include <benchmark/benchmark.h>

#include <string>

#include "algorithms/region_map.h"
#include "io/surface_reader.h"

using namespace regionmill;

namespace {

const Model& teapot() {
  static const Model m = read_model(std::string(REGIONMILL_SOURCE_DIR) + "/data/teapot.bpt");
  return m;
}

void BM_ClassifyTeapot(benchmark::State& state) {
  RegionMapOptions o;
  o.tolerance = std::pow(10.0, -static_cast<double>(state.range(0)));
  o.flip_normals = true;
  RegionMap last;
  for (auto _ : state) {
    last = compute_region_map(teapot(), o);
    double sink = last.totals.convex;  // a copy (see bench_mill.cpp)
    benchmark::DoNotOptimize(sink);
  }
  const RegionStats& s = last.stats;
  const double decided = static_cast<double>(s.interval + s.exact);
  state.counters["cells"] = static_cast<double>(s.cells);
  state.counters["strips"] = static_cast<double>(s.strips);
  state.counters["interval%"] = decided > 0 ? 100.0 * s.interval / decided : 0;
  state.counters["exact%"] = decided > 0 ? 100.0 * s.exact / decided : 0;
  state.counters["edge_proofs"] = static_cast<double>(s.exact_edge_proofs);
  state.counters["undecided_frac"] = last.totals.undecided / last.totals.total();
}
BENCHMARK(BM_ClassifyTeapot)->DenseRange(3, 6)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
