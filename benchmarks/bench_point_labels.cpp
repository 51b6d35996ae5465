// Certified point labels per second vs a plain-double evaluation of the same
// kappa, on the 32 bicubic patches of the Utah teapot (one thread).
//
//   build/benchmarks/bench_point_labels            (prints the ratio at the end)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <random>
#include <string>

#include <regionmill/classification/point_classifier.h>
#include <regionmill/classification/point_curvature.h>
#include <regionmill/io/surface_reader.h>

using namespace regionmill;

namespace {

struct Query {
  int surface;
  double u, v;
};

const Model& teapot() {
  static const Model m = read_model(std::string(REGIONMILL_SOURCE_DIR) + "/data/teapot.bpt");
  return m;
}

const std::vector<Query>& queries() {
  static const std::vector<Query> q = [] {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Query> out;
    const int n = static_cast<int>(teapot().surfaces.size());
    for (int k = 0; k < (1 << 16); ++k) out.push_back({k % n, unit(rng), unit(rng)});
    return out;
  }();
  return q;
}

/// The uncertified baseline: the same numerators in double, label from their signs.
int plain_label(const NurbsSurface& s, double u, double v) {
  const PointNumerators<double> pn = point_numerators<double>(s, u, v);
  if (pn.n[0] == 0 && pn.n[1] == 0 && pn.n[2] == 0) return 6;
  if (pn.kappa < 0) return 2;
  if (pn.kappa > 0) return pn.L < 0 ? 0 : 1;
  return 3;
}

void BM_PlainDoubleLabel(benchmark::State& state) {
  const Model& m = teapot();
  const std::vector<Query>& q = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = q[i++ & (q.size() - 1)];
    benchmark::DoNotOptimize(plain_label(m.surfaces[x.surface].surface, x.u, x.v));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PlainDoubleLabel);

/// PointClassifier::label (the label and its certificate; classify() also evaluates K).
/// Arg 1: default options (sign trees on densely queried patches, built while timed);
/// arg 2: the same after one untimed pass over the points (the trees' cells exist);
/// arg 0: the pointwise stages only (PointClassifierOptions::tree_after = -1).
void BM_CertifiedLabel(benchmark::State& state) {
  const Model& m = teapot();
  PointClassifierOptions o;
  if (state.range(0) == 0) o.tree_after = -1;
  std::vector<PointClassifier> cls;
  for (const ModelSurface& s : m.surfaces) cls.emplace_back(s.surface, false, o);
  const std::vector<Query>& q = queries();
  if (state.range(0) == 2)
    for (const Query& x : q) benchmark::DoNotOptimize(cls[x.surface].label(x.u, x.v));
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = q[i++ & (q.size() - 1)];
    benchmark::DoNotOptimize(cls[x.surface].label(x.u, x.v));
  }
  state.SetItemsProcessed(state.iterations());
  SignStats total;
  for (const PointClassifier& c : cls) total += c.stats();
  const double n = static_cast<double>(total.total());
  state.counters["static%"] = 100.0 * total.static_filter / n;
  state.counters["interval%"] = 100.0 * total.interval / n;
  state.counters["exact%"] = 100.0 * total.exact / n;
  std::uint64_t tree = 0, proofs = 0;
  for (const PointClassifier& c : cls) {
    tree += c.cache_stats().tree_cells;
    proofs += c.cache_stats().patch_exact_proofs;
  }
  state.counters["exact_proofs"] = static_cast<double>(proofs);
  state.counters["tree%"] = 100.0 * static_cast<double>(tree) / n;
}
BENCHMARK(BM_CertifiedLabel)->ArgName("trees")->Arg(1)->Arg(2)->Arg(0);

/// PointClassifier::classify (label, certificate and K in double), trees warm.
void BM_CertifiedClassifyWithK(benchmark::State& state) {
  const Model& m = teapot();
  std::vector<PointClassifier> cls;
  for (const ModelSurface& s : m.surfaces) cls.emplace_back(s.surface, false);
  const std::vector<Query>& q = queries();
  for (const Query& x : q) benchmark::DoNotOptimize(cls[x.surface].classify(x.u, x.v));
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = q[i++ & (q.size() - 1)];
    benchmark::DoNotOptimize(cls[x.surface].classify(x.u, x.v));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CertifiedClassifyWithK);

void BM_IntervalOnlyKappa(benchmark::State& state) {
  const Model& m = teapot();
  const std::vector<Query>& q = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = q[i++ & (q.size() - 1)];
    [[maybe_unused]] RoundingGuard<Interval> guard;
    benchmark::DoNotOptimize(
        point_numerators<Interval>(m.surfaces[x.surface].surface, x.u, x.v).kappa);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_IntervalOnlyKappa);

void BM_ExactKappa(benchmark::State& state) {
  const Model& m = teapot();
  const std::vector<Query>& q = queries();
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& x = q[i++ & (q.size() - 1)];
    benchmark::DoNotOptimize(
        CGAL::sign(point_numerators<Exact>(m.surfaces[x.surface].surface, x.u, x.v).kappa));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ExactKappa);

/// Console output plus a closing ratio line.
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
    const double plain = rate_["BM_PlainDoubleLabel"];
    const char* names[] = {"pointwise stages", "sign trees, cold", "sign trees, warm"};
    for (int arg : {1, 2, 0}) {
      const double cert = rate_["BM_CertifiedLabel/trees:" + std::to_string(arg)];
      if (plain > 0 && cert > 0)
        std::printf(
            "certified labels (%s): %.2f M/s, plain double: %.2f M/s, ratio certified/plain = "
            "%.2f\n",
            names[arg], cert / 1e6, plain / 1e6, cert / plain);
    }
    const double with_k = rate_["BM_CertifiedClassifyWithK"];
    if (plain > 0 && with_k > 0)
      std::printf(
          "certified labels + K in double (classify, trees warm): %.2f M/s, ratio to plain = "
          "%.2f\n",
          with_k / 1e6, with_k / plain);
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
