#include <regionmill/kernel/parameter_map.h>

#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/number_text.h>

namespace regionmill {
namespace {

/// Span [a, b] of the sorted breaks with a <= x < b; its callers test front < x < back first.
std::pair<double, double> span_of(const std::vector<double>& breaks, double x) {
  const auto it = std::upper_bound(breaks.begin(), breaks.end(), x);
  return {*(it - 1), *it};
}

/// A 256-bit MPFR number for the enclosures below.
class Big {
 public:
  Big() { mpfr_init2(x_, 256); }
  explicit Big(double d) : Big() { mpfr_set_d(x_, d, MPFR_RNDN); }  // exact
  ~Big() { mpfr_clear(x_); }
  Big(const Big&) = delete;
  Big& operator=(const Big&) = delete;
  mpfr_ptr get() { return x_; }

 private:
  mpfr_t x_;
};

}  // namespace

double ParameterMap::to_model(double occt) const {
  // A bound of the face that overhangs the domain (a face all the way round, its
  // bounds as its file rounds them) is the domain's end; the comparisons fail for
  // NaN, so an unknown range takes nothing in.
  if (occt >= occt_lo && occt < domain_lo) return domain_lo;
  if (occt <= occt_hi && occt > domain_hi) return domain_hi;
  // The ends and anything beyond: the knots are the source's angles there, and a
  // parameter beyond stays outside the domain.
  if (breaks.size() < 2 || !(occt > breaks.front() && occt < breaks.back())) return occt;
  const auto [a, b] = span_of(breaks, occt);
  if (occt == a) return a;
  const double d = b - a, m = 0.5 * (a + b);
  const double s = 0.5 * (1.0 + std::tan(0.5 * (occt - m)) / std::tan(0.25 * d));
  return std::clamp(a + s * d, a, b);
}

double ParameterMap::to_occt(double model) const {
  if (breaks.size() < 2 || !(model > breaks.front() && model < breaks.back())) return model;
  const auto [a, b] = span_of(breaks, model);
  if (model == a) return a;
  const double d = b - a, m = 0.5 * (a + b);
  const double s = (model - a) / d;
  return std::clamp(m + 2.0 * std::atan((2.0 * s - 1.0) * std::tan(0.25 * d)), a, b);
}

Enclosure ParameterMap::to_model_enclosure(double occt) const {
  // The same cases as to_model; all but the tangent-half-angle span are exact.
  if (occt >= occt_lo && occt < domain_lo) return {domain_lo, domain_lo};
  if (occt <= occt_hi && occt > domain_hi) return {domain_hi, domain_hi};
  if (breaks.size() < 2 || !(occt > breaks.front() && occt < breaks.back())) return {occt, occt};
  const auto [a, b] = span_of(breaks, occt);
  if (occt == a) return {a, a};
  // An arc of pi or more is no rational quadratic arc: nothing better than its span.
  if (!(b - a < 3.0)) return {a, b};
  // t = a + (b - a) (1 + tan((x - m) / 2) / tan((b - a) / 4)) / 2 with 256-bit
  // roundings: both tangents' arguments are below pi / 4 in magnitude, so the few
  // relative errors of 2^-256 leave t within 2^-240 (|a| + |b|), far inside the
  // margin 2^-200 (|a| + |b|) taken off each side before rounding outwards.
  Big ba(a), bb(b), bx(occt), d, m, num, den, t, margin;
  mpfr_sub(d.get(), bb.get(), ba.get(), MPFR_RNDN);
  mpfr_add(m.get(), ba.get(), bb.get(), MPFR_RNDN);
  mpfr_div_2ui(m.get(), m.get(), 1, MPFR_RNDN);
  mpfr_sub(num.get(), bx.get(), m.get(), MPFR_RNDN);
  mpfr_div_2ui(num.get(), num.get(), 1, MPFR_RNDN);
  mpfr_tan(num.get(), num.get(), MPFR_RNDN);
  mpfr_div_2ui(den.get(), d.get(), 2, MPFR_RNDN);
  mpfr_tan(den.get(), den.get(), MPFR_RNDN);
  mpfr_div(t.get(), num.get(), den.get(), MPFR_RNDN);
  mpfr_add_ui(t.get(), t.get(), 1, MPFR_RNDN);
  mpfr_mul(t.get(), t.get(), d.get(), MPFR_RNDN);
  mpfr_div_2ui(t.get(), t.get(), 1, MPFR_RNDN);
  mpfr_add(t.get(), t.get(), ba.get(), MPFR_RNDN);
  mpfr_set_d(margin.get(), std::fabs(a) + std::fabs(b), MPFR_RNDU);
  mpfr_div_2ui(margin.get(), margin.get(), 200, MPFR_RNDU);
  Big lo, hi;
  mpfr_sub(lo.get(), t.get(), margin.get(), MPFR_RNDD);
  mpfr_add(hi.get(), t.get(), margin.get(), MPFR_RNDU);
  // The exact value lies in [a, b].
  return {std::max(a, mpfr_get_d(lo.get(), MPFR_RNDD)),
          std::min(b, mpfr_get_d(hi.get(), MPFR_RNDU))};
}

Enclosure ParameterMap::to_model_enclosure(double lo, double hi) const {
  if (!(lo <= hi))
    throw ArgumentError("ParameterMap::to_model_enclosure: [" + format_double(lo) + ", " +
                        format_double(hi) + "] is not an interval");
  // to_model is non-decreasing: increasing inside each span, continuous at the breaks,
  // constant on the overhangs, the identity beyond.
  return {to_model_enclosure(lo).lo, to_model_enclosure(hi).hi};
}

}  // namespace regionmill
