// Teapot classification (region map + parabolic curves) at tolerances 1e-3 .. 1e-6,
// with the share of quadtree cells decided by interval vs exact arithmetic; and how the
// time grows with the number of patches: the same teapot with every patch split k x k
// by knot insertion (32 k^2 Bezier patches, the same geometry); and with the number of
// surfaces: n separate bilinear patches (saddles), whose time per surface stays flat (it
// grew with n when every patch job kept a per-surface array of the whole model: 5 000
// surfaces took 4.9 s and 1.4 GB).
//
//   build/benchmarks/bench_classify
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include <regionmill/classification/region_map.h>
#include <regionmill/io/surface_reader.h>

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
  o.threads = 1;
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

/// The teapot with every patch split into k x k patches (knots at i / k, single).
Model split_teapot(int k) {
  Model m = teapot();
  for (ModelSurface& ms : m.surfaces)
    for (int i = 1; i < k; ++i) {
      ms.surface = ms.surface.insert_knot_u(static_cast<double>(i) / k);
      ms.surface = ms.surface.insert_knot_v(static_cast<double>(i) / k);
    }
  return m;
}

void BM_ClassifyTeapotPatches(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const Model m = split_teapot(k);
  RegionMapOptions o;
  o.tolerance = 1e-4;  // relative to each patch: finer in model units as k grows
  o.flip_normals = true;
  o.threads = 1;
  RegionMap last;
  for (auto _ : state) {
    last = compute_region_map(m, o);
    double sink = last.totals.convex;
    benchmark::DoNotOptimize(sink);
  }
  long patches = 0;
  for (const ModelSurface& ms : m.surfaces) patches += ms.surface.patch_count();
  state.counters["patches"] = static_cast<double>(patches);
  state.counters["cells"] = static_cast<double>(last.stats.cells);
  state.counters["area"] = last.totals.total();
}
// k = 4 and 8 are left out: the knot insertion rounds the control points, so the lines
// where K vanishes exactly on the teapot (patch edges: the rim's inflection line, the
// apexes) become nearly parabolic and the quadtree refines along them to its depth
// limit (k = 4: 490 k cells, 187 s; k = 8: 748 k cells, 281 s on one core).
BENCHMARK(BM_ClassifyTeapotPatches)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

/// n bilinear patches side by side on a grid, corner heights varying: n surfaces.
Model bilinear_grid(int n) {
  Model m;
  const int k = static_cast<int>(std::ceil(std::sqrt(n)));
  for (int i = 0; i < n; ++i) {
    const int x = i % k, y = i / k;
    std::vector<Vec3> pts;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        pts.emplace_back(x + a, y + b, 0.1 * (((x + a) * 7 + (y + b) * 3) % 5));
    m.surfaces.push_back(ModelSurface{"p" + std::to_string(i),
                                      NurbsSurface(1, 1, {0, 0, 1, 1}, {0, 0, 1, 1}, pts),
                                      false,
                                      {},
                                      ""});
  }
  return m;
}

void BM_ClassifySurfaces(benchmark::State& state) {
  const Model m = bilinear_grid(static_cast<int>(state.range(0)));
  RegionMapOptions o;
  o.threads = 1;
  for (auto _ : state) {
    RegionMap r = compute_region_map(m, o);
    double sink = r.totals.saddle;
    benchmark::DoNotOptimize(sink);
  }
  state.counters["us_per_surface"] = benchmark::Counter(
      static_cast<double>(state.range(0)) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert, benchmark::Counter::kIs1000);
}
BENCHMARK(BM_ClassifySurfaces)->Arg(1000)->Arg(4000)->Arg(16000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
