// Exact curvature numerators of one Bezier patch: the rational path
// (curvature_numerators<Exact>, products of Bernstein2<Gmpq>) against the integer one
// (scaled_curvature_numerators: scaled Bernstein basis, Kronecker products), and the
// largest product alone (kappa = L N - M^2) by Kronecker substitution against direct
// mpz convolution. Patches: a random bicubic polynomial one, a random biquadratic
// rational one, and rational (6, 3) and (6, 10) faces of OCCT's linkrods.step (random
// ones of the same degrees when the file or the CAD module is missing).
//
//   build/benchmarks/bench_exact_numerators
#include <benchmark/benchmark.h>

#include <fstream>
#include <random>
#include <string>

#include <regionmill/classification/curvature_numerators.h>
#include <regionmill/io/surface_reader.h>
#include <regionmill/kernel/scaled_bernstein2.h>

using namespace regionmill;

namespace {

/// Random NURBS with full-precision double points, weights and interior knot (so the
/// Bezier extraction has non-dyadic rational control points).
NurbsSurface random_surface(int p, int q, bool rational, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> d(-1, 1), w(0.5, 2);
  auto knots = [&](int deg) {
    std::vector<double> k(static_cast<std::size_t>(deg + 1), 0.0);
    k.push_back(0.5 + 0.2 * d(rng));
    k.insert(k.end(), static_cast<std::size_t>(deg + 1), 1.0);
    return k;
  };
  std::vector<double> ku = knots(p), kv = knots(q);
  std::vector<Vec3> pts;
  std::vector<double> ws;
  for (int i = 0; i <= p + 1; ++i)
    for (int j = 0; j <= q + 1; ++j) {
      pts.emplace_back(i + 0.3 * d(rng), j + 0.3 * d(rng), d(rng));
      ws.push_back(rational ? w(rng) : 1.0);
    }
  return NurbsSurface(p, q, std::move(ku), std::move(kv), std::move(pts),
                      rational ? std::move(ws) : std::vector<double>{});
}

struct Case {
  std::string name;
  NurbsSurface surface;
};

/// linkrods.step's first rational face of degrees (p, q), or a random one.
Case cad_or_random(int p, int q, int face) {
  const std::string path = "/usr/share/opencascade/data/step/linkrods.step";
  if (std::ifstream(path).good()) {
    try {
      static const Model m = read_model(path);
      for (std::size_t k = 0; k < m.surfaces.size(); ++k) {
        const NurbsSurface& s = m.surfaces[k].surface;
        if (face >= 0 && static_cast<int>(k) != face) continue;
        if (s.degree_u() == p && s.degree_v() == q && s.rational())
          return {"linkrods face " + std::to_string(k), s};
      }
    } catch (const Error&) {
      // no CAD module in this build: fall through to a random patch
    }
  }
  return {"random", random_surface(p, q, true, 7)};
}

const std::vector<Case>& cases() {
  static const std::vector<Case> c = {{"random", random_surface(3, 3, false, 1)},
                                      {"random", random_surface(2, 2, true, 2)},
                                      cad_or_random(6, 3, -1),
                                      cad_or_random(6, 10, 33)};
  return c;
}

void label(benchmark::State& state, const Case& c, const BezierPatch<Exact>& p) {
  state.SetLabel(c.name + (p.rational ? " rational (" : " polynomial (") +
                 std::to_string(p.degree_u) + "," + std::to_string(p.degree_v) + ")");
}

void BM_NumeratorsGmpq(benchmark::State& state) {
  const Case& c = cases()[static_cast<std::size_t>(state.range(0))];
  const BezierPatch<Exact> p = extract_bezier_patch<Exact>(c.surface, 0, 0);
  label(state, c, p);
  for (auto _ : state) {
    CurvatureNumerators<Exact> n = curvature_numerators(p);
    benchmark::DoNotOptimize(n);
  }
  state.counters["kappa_coefficients"] =
      static_cast<double>(curvature_numerators(p).kappa.coefficients().size());
}
BENCHMARK(BM_NumeratorsGmpq)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

void BM_NumeratorsInteger(benchmark::State& state) {
  const Case& c = cases()[static_cast<std::size_t>(state.range(0))];
  const BezierPatch<Exact> p = extract_bezier_patch<Exact>(c.surface, 0, 0);
  label(state, c, p);
  for (auto _ : state) {
    ScaledCurvatureNumerators n = scaled_curvature_numerators(p);
    benchmark::DoNotOptimize(n);
  }
}
BENCHMARK(BM_NumeratorsInteger)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

/// Integer scaled-basis form of a rational Bernstein polynomial, times a positive integer.
ScaledBernstein2 to_scaled(const Bernstein2<Exact>& f) {
  mpz_class d = 1;
  for (const Exact& x : f.coefficients())
    mpz_lcm(d.get_mpz_t(), d.get_mpz_t(), mpq_denref(x.mpq()));
  ScaledBernstein2 out(f.degree_u(), f.degree_v());
  mpz_class b1, b2;
  for (int i = 0; i <= f.degree_u(); ++i)
    for (int j = 0; j <= f.degree_v(); ++j) {
      const mpq_t& x = f(i, j).mpq();
      mpz_bin_uiui(b1.get_mpz_t(), static_cast<unsigned long>(f.degree_u()),
                   static_cast<unsigned long>(i));
      mpz_bin_uiui(b2.get_mpz_t(), static_cast<unsigned long>(f.degree_v()),
                   static_cast<unsigned long>(j));
      mpz_divexact(out(i, j).get_mpz_t(), d.get_mpz_t(), mpq_denref(x));
      out(i, j) *= mpz_class(mpq_numref(x)) * b1 * b2;
    }
  return out;
}

void kappa_product(benchmark::State& state, bool kronecker) {
  const Case& c = cases()[static_cast<std::size_t>(state.range(0))];
  const BezierPatch<Exact> p = extract_bezier_patch<Exact>(c.surface, 0, 0);
  label(state, c, p);
  const ScaledCurvatureNumerators n = scaled_curvature_numerators(p);
  const ScaledBernstein2 L = to_scaled(n.poly.L), M = to_scaled(n.poly.M), N = to_scaled(n.poly.N);
  for (auto _ : state) {
    ScaledBernstein2 k = kronecker ? sum_of_products({{&L, &N, 1}, {&M, &M, -1}})
                                   : multiply_naive(L, N) - multiply_naive(M, M);
    benchmark::DoNotOptimize(k);
  }
  state.counters["bits"] = static_cast<double>(L.max_bits());
}
void BM_KappaProductKronecker(benchmark::State& state) {
  kappa_product(state, true);
}
void BM_KappaProductNaive(benchmark::State& state) {
  kappa_product(state, false);
}
BENCHMARK(BM_KappaProductKronecker)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KappaProductNaive)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
