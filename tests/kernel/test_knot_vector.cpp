#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include <regionmill/kernel/knot_vector.h>
#include <regionmill/kernel/nurbs_error.h>

using namespace regionmill;

namespace {
NurbsRule rule_of(int p, std::vector<double> k) {
  try {
    KnotVector kv(p, std::move(k));
  } catch (const NurbsError& e) {
    return e.rule();
  }
  FAIL("no NurbsError thrown");
  return NurbsRule::Parameter;
}
}  // namespace

TEST_CASE("KnotVector rejects every invalid definition with the rule it broke", "[kernel][knots]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(rule_of(0, {0, 0, 1, 1}) == NurbsRule::Degree);
  CHECK(rule_of(-1, {0, 1}) == NurbsRule::Degree);
  CHECK(rule_of(kMaxDegree + 1, std::vector<double>(200, 0.0)) == NurbsRule::Degree);
  CHECK(rule_of(3, {0, 0, 0, 1, 1, 1}) == NurbsRule::Count);
  CHECK(rule_of(2, {0, 0, 0, nan, 1, 1, 1}) == NurbsRule::NonFinite);
  CHECK(rule_of(2, {0, 0, 0, 0.5, 1, 1, inf}) == NurbsRule::NonFinite);
  CHECK(rule_of(2, {0, 0, 0, 0.7, 0.3, 1, 1, 1}) == NurbsRule::KnotOrder);
  CHECK(rule_of(2, {0, 0, 0, 0.5, 0.5, 0.5, 0.5, 1, 1, 1}) == NurbsRule::KnotMultiplicity);
  CHECK(rule_of(2, {0, 0, 0.5, 1, 1, 1}) == NurbsRule::KnotClamping);
  CHECK(rule_of(2, {0, 0, 0, 0.5, 1, 1}) == NurbsRule::KnotClamping);
  CHECK(rule_of(1, {0, 0, 0, 0}) == NurbsRule::KnotMultiplicity);
  // Knots spanning +-1e308 gave NaN parameters; 1e15 still resolves its spans.
  CHECK(rule_of(1, {-1e308, -1e308, 1e308, 1e308}) == NurbsRule::Magnitude);
  CHECK(rule_of(1, {0, 0, 1e16, 1e16}) == NurbsRule::Magnitude);
  CHECK_NOTHROW(KnotVector(1, {-1e15, -1e15, 1e15, 1e15}));
  // The message names the index and the value.
  try {
    KnotVector kv(2, {0, 0, 0, 0.7, 0.3, 1, 1, 1});
    FAIL("accepted decreasing knots");
  } catch (const NurbsError& e) {
    CHECK(std::string(e.what()).find("knot[4] = 0.29999999999999999") != std::string::npos);
  }
}

TEST_CASE("KnotVector spans, multiplicities and breakpoints", "[kernel][knots]") {
  const KnotVector kv(2, {0, 0, 0, 0.25, 0.5, 0.5, 1, 1, 1});
  CHECK(kv.count() == 6);
  CHECK(kv.front() == 0.0);
  CHECK(kv.back() == 1.0);
  CHECK(kv.find_span(0.0) == 2);
  CHECK(kv.find_span(0.1) == 2);
  CHECK(kv.find_span(0.25) == 3);
  CHECK(kv.find_span(0.49) == 3);
  CHECK(kv.find_span(0.5) == 5);
  CHECK(kv.find_span(1.0) == 5);
  CHECK(kv.multiplicity(0.5) == 2);
  CHECK(kv.multiplicity(0.3) == 0);
  CHECK(kv.breakpoints() == std::vector<double>{0, 0.25, 0.5, 1});
  CHECK(kv.span_count() == 3);
  // Every span found satisfies t_s <= u < t_{s+1} (or u = back in the last span).
  for (int i = 0; i <= 1000; ++i) {
    const double u = i / 1000.0;
    const int s = kv.find_span(u);
    CHECK(kv[s] <= u);
    CHECK((u < kv[s + 1] || (u == kv.back() && kv[s + 1] == u)));
    CHECK(kv[s] < kv[s + 1]);
  }
}
