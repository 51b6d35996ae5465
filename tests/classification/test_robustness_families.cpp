// The robustness suite (benchmarks/robustness), reduced to a few dozen
// points per family: the certified labels are never wrong against exact rational
// truth and never undecided, while naive double fails where it is expected to and
// interval arithmetic alone leaves points undecided.
#include <catch2/catch.hpp>

#include <map>
#include <string>

#include "robustness/robustness_suite.h"

using namespace regionmill;
using namespace regionmill::robustness;

namespace {

struct Totals {
  long points = 0, naive_wrong = 0, interval_undecided = 0;
};

/// The reduced suite, run once for all the test cases below.
const std::vector<CaseResult>& reduced_suite() {
  static const std::vector<CaseResult> results = [] {
    SuiteOptions o;
    o.points = 60;
    o.min_timing_seconds = 0;
    o.mesh = false;  // one mesh comparison below, on its own
    o.symbolic_points = 8;
    std::vector<CaseResult> out;
    for (const Case& c : build_cases(o)) out.push_back(run_case(c, o));
    return out;
  }();
  return results;
}

std::map<std::string, Totals> by_family(const std::vector<CaseResult>& rs) {
  std::map<std::string, Totals> t;
  for (const CaseResult& r : rs) {
    Totals& x = t[r.family];
    x.points += r.points;
    x.naive_wrong += r.naive.wrong;
    x.interval_undecided += r.interval.undecided;
  }
  return t;
}

}  // namespace

TEST_CASE("robustness families: certified labels equal exact truth and are always decided",
          "[robustness]") {
  const std::vector<CaseResult>& rs = reduced_suite();
  REQUIRE(rs.size() >= 20);
  for (const CaseResult& r : rs) {
    INFO(r.family << " / " << r.variant);
    for (const Mismatch& m : r.mismatches) {
      UNSCOPED_INFO("surface " << m.surface << " (u, v) = (" << m.u << ", " << m.v << "): expected "
                               << to_string(m.expected) << ", got " << to_string(m.got) << " ("
                               << m.what << ")");
    }
    CHECK(r.points > 0);
    CHECK(r.certified.wrong == 0);
    CHECK(r.certified.undecided == 0);
    CHECK(r.mismatches.empty());
    // The direct exact evaluation (the truth) agrees with the symbolic patch numerators.
    CHECK(r.symbolic_mismatch == 0);
  }
}

TEST_CASE("robustness families: naive double fails and interval-only is undecided where expected",
          "[robustness]") {
  const std::map<std::string, Totals> t = by_family(reduced_suite());
  for (const char* f : {"on-parabolic", "developable", "developable+eps"}) {
    INFO(f);
    REQUIRE(t.count(f) == 1);
    CHECK(t.at(f).naive_wrong > 0);
  }
  for (const char* f : {"on-parabolic", "developable", "developable+eps", "near-tangential",
                        "collapsed", "scale", "degree", "interior-knots"}) {
    INFO(f);
    CHECK(t.at(f).interval_undecided > 0);
  }
  // Exactly on the parabolic set, exact truth says kappa = 0 for every point.
  for (const CaseResult& r : reduced_suite()) {
    if (r.family == "on-parabolic") CHECK(r.truth_zero == r.points);
    if (r.family == "developable") CHECK(r.truth_zero + r.truth_degenerate == r.points);
  }
  // The baseline (random points on random patches) and the umbilics are easy: interval
  // arithmetic alone decides them.
  for (const char* f : {"random-dyadic", "umbilic"}) {
    INFO(f);
    CHECK(t.at(f).interval_undecided == 0);
  }
}

TEST_CASE("robustness families: mesh vertex and face labels agree with the region map",
          "[robustness]") {
  SuiteOptions o;
  o.points = 8;
  o.min_timing_seconds = 0;
  o.mesh_surfaces = 1;
  const std::vector<Case> cases = build_cases(o);
  for (const Case& c : cases) {
    if (c.family != "random-dyadic" && c.variant != "C1 (double knot)") continue;
    INFO(c.family << " / " << c.variant);
    const CaseResult r = run_case(c, o);
    REQUIRE(r.mesh.run);
    REQUIRE(r.mesh.vertices_compared > 100);
    CHECK(r.mesh.vertices_agree >= 0.99 * r.mesh.vertices_compared);
    REQUIRE(r.mesh.faces_compared > 100);
    CHECK(r.mesh.faces_agree >= 0.97 * r.mesh.faces_compared);
  }
}
