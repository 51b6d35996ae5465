// Robustness benchmark suite: per surface family, the wrong-label rate
// of naive double, interval-only and certified point labels against exact
// rational truth, their undecided rates and time per label, and the agreement of
// the mesh path with the symbolic region map. Writes CSV and a Markdown table.
//
//   build/benchmarks/bench_robustness --csv robustness.csv --md robustness.md
//   build/benchmarks/bench_robustness --quick          (a few seconds: 200 points per row, no
//   timing repeats)
//
// Options: --csv PATH, --md PATH (the table is printed to stdout as well), --quick,
// --points N, --seed S, --family TEXT (only rows whose "family variant" contains
// TEXT), --no-mesh. Exit status 1 when a certified label disagrees
// with exact truth (every such point is listed on stderr), 2 on bad usage.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "robustness_suite.h"

using namespace regionmill;
using namespace regionmill::robustness;

namespace {

int usage(const char* msg) {
  std::fprintf(stderr,
               "bench_robustness: %s\nusage: bench_robustness [--csv PATH] [--md PATH] [--quick] "
               "[--points N] [--seed S] [--family TEXT] [--no-mesh]\n",
               msg);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  SuiteOptions o;
  std::string csv_path, md_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    if (a == "--csv" || a == "--md" || a == "--points" || a == "--seed" || a == "--family") {
      const char* v = value();
      if (!v) return usage(("missing value after " + a).c_str());
      if (a == "--csv") csv_path = v;
      if (a == "--md") md_path = v;
      if (a == "--points") {
        o.points = std::atoi(v);
        if (o.points < 1) return usage("--points needs a positive integer");
      }
      if (a == "--seed") o.seed = std::strtoull(v, nullptr, 10);
      if (a == "--family") o.family_filter = v;
    } else if (a == "--quick") {
      o.points = 200;
      o.min_timing_seconds = 0;
      o.mesh_surfaces = 1;
    } else if (a == "--no-mesh") {
      o.mesh = false;
    } else if (a == "--help" || a == "-h") {
      usage("robustness benchmark suite");
      return 0;
    } else {
      return usage(("unknown option " + a).c_str());
    }
  }

  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Case> cases = build_cases(o);
  std::vector<CaseResult> results;
  for (const Case& c : cases) {
    results.push_back(run_case(c, o));
    const CaseResult& r = results.back();
    std::fprintf(stderr,
                 "%-16s %-34s naive wrong %5ld  interval undecided %5ld  certified wrong %ld  "
                 "(%.2f s, mesh %.2f s)\n",
                 r.family.c_str(), r.variant.c_str(), r.naive.wrong, r.interval.undecided,
                 r.certified.wrong, r.seconds, r.mesh.seconds);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::string md = markdown(results);
  char tail[160];
  std::snprintf(tail, sizeof tail, "\n%d points per row, seed %llu, %s; whole suite %.1f s.\n",
                o.points, static_cast<unsigned long long>(o.seed),
                o.mesh ? "mesh comparison on" : "no mesh comparison", seconds);
  md += tail;
  std::cout << md;
  if (!md_path.empty()) {
    std::ofstream f(md_path);
    if (!(f << md)) return usage(("cannot write " + md_path).c_str());
  }
  if (!csv_path.empty()) {
    std::ofstream f(csv_path);
    if (!(f << csv(results))) return usage(("cannot write " + csv_path).c_str());
  }
  int bad = 0;
  for (const CaseResult& r : results) {
    for (const Mismatch& m : r.mismatches) {
      std::fprintf(stderr,
                   "CERTIFIED MISMATCH %s / %s surface %d (u, v) = (%.17g, %.17g): expected %s, "
                   "got %s (%s)\n",
                   m.family.c_str(), m.variant.c_str(), m.surface, m.u, m.v, to_string(m.expected),
                   to_string(m.got), m.what.c_str());
      ++bad;
    }
  }
  return bad ? 1 : 0;
}
