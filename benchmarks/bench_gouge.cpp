// Gouge queries: AABB-gathered exact decisions vs an exact brute-force scan, at 1e4 and
// 1e5 segments (random short segments in a box, the query points uniformly in it), and
// the teapot's tessellation + tagging + split at the default chordal tolerance.
//
//   build/benchmarks/bench_gouge
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>

#include <regionmill/gouge/gouge_classifier.h>
#include <regionmill/io/surface_reader.h>
#include <regionmill/mesh/tessellation.h>

using namespace regionmill;

namespace {

std::vector<std::array<Vec3, 2>> segments(int n) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0, 100), d(-0.5, 0.5);
  std::vector<std::array<Vec3, 2>> s;
  for (int i = 0; i < n; ++i) {
    const Vec3 a(u(rng), u(rng), u(rng));
    s.push_back({a, a + Vec3(d(rng), d(rng), d(rng))});
  }
  return s;
}

std::vector<Vec3> points(int n) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 100);
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), u(rng));
  return p;
}

const GougeClassifier& classifier(int n) {
  static std::map<int, std::unique_ptr<GougeClassifier>> cache;
  auto& c = cache[n];
  if (!c) c = std::make_unique<GougeClassifier>(segments(n));
  return *c;
}

constexpr double kRadius = 2.0;

void BM_AabbExact(benchmark::State& st) {
  const GougeClassifier& g = classifier(static_cast<int>(st.range(0)));
  const std::vector<Vec3> p = points(4096);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(g.closer_than(p[i++ % p.size()], kRadius));
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_AabbExact)->Arg(10000)->Arg(100000);

void BM_BruteForceExact(benchmark::State& st) {
  const GougeClassifier& g = classifier(static_cast<int>(st.range(0)));
  const std::vector<Vec3> p = points(4096);
  std::size_t i = 0;
  for (auto _ : st) benchmark::DoNotOptimize(g.brute_force_closer_than(p[i++ % p.size()], kRadius));
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_BruteForceExact)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);

void BM_AabbBatch2Threads(benchmark::State& st) {
  const GougeClassifier& g = classifier(static_cast<int>(st.range(0)));
  const std::vector<Vec3> p = points(100000);
  GougeClassifierOptions o;
  o.threads = 2;
  for (auto _ : st) benchmark::DoNotOptimize(g.query_batch(p, kRadius, o));
  st.SetItemsProcessed(st.iterations() * static_cast<long>(p.size()));
}
BENCHMARK(BM_AabbBatch2Threads)
    ->Arg(10000)
    ->Arg(100000)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_TeapotTessellateTagSplit(benchmark::State& st) {
  const Model teapot = read_model(std::string(REGIONMILL_SOURCE_DIR) + "/data/teapot.bpt");
  TessellationOptions o;
  o.flip_normals = true;
  long faces = 0;
  for (auto _ : st) {
    const TaggedMesh m = tessellate(teapot, o);
    faces = static_cast<long>(m.mesh.number_of_faces());
    benchmark::DoNotOptimize(faces);
  }
  st.counters["faces"] = static_cast<double>(faces);
}
BENCHMARK(BM_TeapotTessellateTagSplit)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
