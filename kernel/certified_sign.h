#pragma once
// Certified signs: a floating-point stage that can prove a sign, then exact
// rational arithmetic when it cannot (CGAL's filtered-predicate pattern).
#include <cstdint>

#include <regionmill/kernel/bernstein.h>
#include <regionmill/kernel/bernstein2.h>

namespace regionmill {

/// Which stage decided a sign.
enum class Certificate {
  StaticFilter,  ///< double evaluation with a forward error bound (static_filter.h)
  Interval,      ///< interval arithmetic (CGAL::Interval_nt)
  Exact,         ///< exact rational arithmetic (GMP)
  Analytic,      ///< the closed form of the face's analytic definition (analytic_form.h)
};
/// "static", "interval", "exact", "analytic".
const char* to_string(Certificate c);
/// The file-contract class of a certificate: "interval" for both floating-point
/// enclosures (static filter and interval arithmetic), "analytic" for Analytic, "exact"
/// otherwise.
const char* contract_name(Certificate c);

struct CertifiedSign {
  Sign sign;
  Certificate certificate;
};

/// How often each stage decided.
struct SignStats {
  std::uint64_t static_filter = 0;
  std::uint64_t interval = 0;
  std::uint64_t exact = 0;
  std::uint64_t analytic = 0;
  std::uint64_t total() const { return static_filter + interval + exact + analytic; }
  void count(Certificate c);
  SignStats& operator+=(const SignStats& o);
};

/// Sign of f(t) for a polynomial whose double coefficients are taken as exact
/// rationals: interval de Casteljau, exact fallback. The overloads with a
/// SignStats also count the deciding stage there.
CertifiedSign certified_sign(const Bernstein<double>& f, double t);
CertifiedSign certified_sign(const Bernstein2<double>& f, double s, double t);
CertifiedSign certified_sign(const Bernstein<double>& f, double t, SignStats& stats);
CertifiedSign certified_sign(const Bernstein2<double>& f, double s, double t, SignStats& stats);

/// Sign of f(s, t) for a polynomial known by an interval enclosure of its
/// coefficients and (only if that does not decide) its exact coefficients. The sign is
/// certified for the exact polynomial when the intervals enclose its coefficients, as
/// the callers build them (both from the same patch).
/// @throws ArgumentError when the two have different degrees
CertifiedSign certified_sign(const Bernstein2<Interval>& enclosure, const Bernstein2<Exact>& exact,
                             double s, double t);

}  // namespace regionmill
