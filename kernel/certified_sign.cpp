#include <regionmill/kernel/certified_sign.h>

#include <string>

#include <regionmill/kernel/error.h>

namespace regionmill {

const char* to_string(Certificate c) {
  switch (c) {
    case Certificate::StaticFilter:
      return "static";
    case Certificate::Interval:
      return "interval";
    case Certificate::Exact:
      return "exact";
    case Certificate::Analytic:
      return "analytic";
  }
  return "exact";
}

const char* contract_name(Certificate c) {
  if (c == Certificate::Analytic) return "analytic";
  return c == Certificate::Exact ? "exact" : "interval";
}

void SignStats::count(Certificate c) {
  switch (c) {
    case Certificate::StaticFilter:
      ++static_filter;
      break;
    case Certificate::Interval:
      ++interval;
      break;
    case Certificate::Exact:
      ++exact;
      break;
    case Certificate::Analytic:
      ++analytic;
      break;
  }
}

SignStats& SignStats::operator+=(const SignStats& o) {
  static_filter += o.static_filter;
  interval += o.interval;
  exact += o.exact;
  analytic += o.analytic;
  return *this;
}

namespace {

std::vector<Exact> to_exact(const std::vector<double>& c) {
  return std::vector<Exact>(c.begin(), c.end());
}

}  // namespace

CertifiedSign certified_sign(const Bernstein<double>& f, double t) {
  {
    [[maybe_unused]] RoundingGuard<Interval> guard;
    const Interval x =
        Bernstein<Interval>(std::vector<Interval>(f.coefficients().begin(), f.coefficients().end()))
            .evaluate(Interval(t));
    if (decided(x)) return {sign_of(x), Certificate::Interval};
  }
  const Exact x = Bernstein<Exact>(to_exact(f.coefficients())).evaluate(Exact(t));
  return {sign_of(x), Certificate::Exact};
}

CertifiedSign certified_sign(const Bernstein2<double>& f, double s, double t) {
  {
    [[maybe_unused]] RoundingGuard<Interval> guard;
    const Bernstein2<Interval> fi(
        f.degree_u(), f.degree_v(),
        std::vector<Interval>(f.coefficients().begin(), f.coefficients().end()));
    const Interval x = fi.evaluate(Interval(s), Interval(t));
    if (decided(x)) return {sign_of(x), Certificate::Interval};
  }
  const Bernstein2<Exact> fe(f.degree_u(), f.degree_v(), to_exact(f.coefficients()));
  return {sign_of(fe.evaluate(Exact(s), Exact(t))), Certificate::Exact};
}

CertifiedSign certified_sign(const Bernstein<double>& f, double t, SignStats& stats) {
  const CertifiedSign r = certified_sign(f, t);
  stats.count(r.certificate);
  return r;
}

CertifiedSign certified_sign(const Bernstein2<double>& f, double s, double t, SignStats& stats) {
  const CertifiedSign r = certified_sign(f, s, t);
  stats.count(r.certificate);
  return r;
}

CertifiedSign certified_sign(const Bernstein2<Interval>& enclosure, const Bernstein2<Exact>& exact,
                             double s, double t) {
  if (enclosure.degree_u() != exact.degree_u() || enclosure.degree_v() != exact.degree_v())
    throw ArgumentError(
        "certified_sign: the enclosure has degrees (" + std::to_string(enclosure.degree_u()) +
        ", " + std::to_string(enclosure.degree_v()) + "), the exact polynomial (" +
        std::to_string(exact.degree_u()) + ", " + std::to_string(exact.degree_v()) + ")");
  {
    [[maybe_unused]] RoundingGuard<Interval> guard;
    const Interval x = enclosure.evaluate(Interval(s), Interval(t));
    if (decided(x)) return {sign_of(x), Certificate::Interval};
  }
  return {sign_of(exact.evaluate(Exact(s), Exact(t))), Certificate::Exact};
}

}  // namespace regionmill
