#include <regionmill/kernel/bernstein_roots.h>

#include <cmath>
#include <string>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/number_text.h>

namespace regionmill {

int sign_variations(const std::vector<Interval>& c) {
  int v = 0, last = 0;
  for (const Interval& x : c) {
    int s = 0;
    if (x.inf() > 0)
      s = 1;
    else if (x.sup() < 0)
      s = -1;
    else if (x.inf() == 0 && x.sup() == 0)
      s = 0;
    else
      return -1;
    if (s == 0) continue;
    if (last != 0 && s != last) ++v;
    last = s;
  }
  return v;
}

namespace {

void check_bracket(const char* who, const RootBracket& b, double width) {
  if (!(0 <= b.lo && b.lo <= b.hi && b.hi <= 1))
    throw ArgumentError(std::string(who) + ": the bracket [" + format_double(b.lo) + ", " +
                        format_double(b.hi) + "] is not an interval of [0, 1]");
  if (!(width > 0))
    throw ArgumentError(std::string(who) + ": width must be > 0 (it is " + format_double(width) +
                        ")");
}

int certain_sign(const Interval& x) {
  if (x.inf() > 0) return 1;
  if (x.sup() < 0) return -1;
  return 0;
}

// f on [a, b] of the original domain is `g` reparametrised to [0, 1].
void isolate(const Bernstein<Interval>& g, double a, double b, const RootOptions& o,
             RootIsolation& out, int& budget) {
  if (o.stop_when_incomplete && !out.complete) return;
  const int v = sign_variations(g.coefficients());
  if (v == 0) return;
  // Straddling coefficients rarely get decided by subdividing a small piece further
  // (the enclosure is too wide or f vanishes there); bound the work and say so.
  if ((v < 0 && b - a < 1.0 / 1024) || --budget < 0) {
    out.complete = false;
    return;
  }
  const int n = g.degree();
  const int s0 = certain_sign(g[0]), s1 = certain_sign(g[n]);
  const bool z0 = g[0].inf() == 0 && g[0].sup() == 0, z1 = g[n].inf() == 0 && g[n].sup() == 0;
  if (v == 1 && (s0 != 0 || z0) && (s1 != 0 || z1)) {
    // One simple root in (a, b) (Descartes; a zero end coefficient is a root at that
    // end, recorded by the caller, and does not count). The sign just right of a is
    // that of the first non-zero coefficient.
    int left = s0;
    for (int i = 0; left == 0 && i <= n; ++i) left = certain_sign(g[i]);
    out.roots.push_back({a, b, left});
    return;
  }
  if (b - a < o.min_piece) {
    out.complete = false;
    return;
  }
  const double m = 0.5 * (a + b);
  const auto halves = g.split(Interval(0.5));
  // A root exactly at the split point: the right half's first coefficient is g(1/2).
  isolate(halves.first, a, m, o, out, budget);
  const Interval gm = halves.second[0];
  if (gm.inf() == 0 && gm.sup() == 0) {
    out.roots.push_back({m, m, 0});
  } else if (gm.inf() <= 0 && gm.sup() >= 0) {
    out.complete = false;  // cannot tell whether the split point is a root
  }
  isolate(halves.second, m, b, o, out, budget);
}

}  // namespace

RootBracket refine_root(const Bernstein<Interval>& f, RootBracket b, double width) {
  check_bracket("refine_root", b, width);
  [[maybe_unused]] RoundingGuard<Interval> guard;
  if (b.lo == b.hi || b.sign_lo == 0) return b;
  // Split points to try: the midpoint, and off-centre ones when the enclosure cannot
  // decide there (the root is then within rounding distance of that point).
  static constexpr double kSplits[] = {0.5, 0.375, 0.625, 0.25, 0.75};
  while (b.hi - b.lo > width) {
    bool moved = false;
    for (double fr : kSplits) {
      const double m = b.lo + fr * (b.hi - b.lo);
      if (m <= b.lo || m >= b.hi) continue;
      const int sm = certain_sign(f.evaluate(Interval(m)));
      if (sm == 0) continue;
      if (sm == b.sign_lo)
        b.lo = m;
      else
        b.hi = m;
      moved = true;
      break;
    }
    if (!moved) break;  // undecidable everywhere tried: keep the (valid) bracket
  }
  return b;
}

RootBracket solve_root(const Bernstein<Interval>& f, RootBracket b, double width) {
  check_bracket("solve_root", b, width);
  [[maybe_unused]] RoundingGuard<Interval> guard;
  if (b.lo == b.hi || b.sign_lo == 0) return b;
  const int n = f.degree();
  std::vector<double> c(static_cast<std::size_t>(n + 1));
  for (int i = 0; i <= n; ++i) c[i] = 0.5 * (f[i].inf() + f[i].sup());
  const Bernstein<double> g(c);
  const Bernstein<double> dg = g.derivative();
  double x = 0.5 * (b.lo + b.hi);
  for (int it = 0; it < 30; ++it) {
    const double fx = g.evaluate(x), d = dg.evaluate(x);
    if (!(d != 0) || !std::isfinite(fx / d)) break;
    double nx = x - fx / d;
    if (!(nx > b.lo && nx < b.hi)) nx = 0.5 * (b.lo + b.hi);  // keep inside the bracket
    if (std::fabs(nx - x) <= 0.25 * width) {
      x = nx;
      break;
    }
    x = nx;
  }
  // Certify [x - w/2, x + w/2] (clamped to the bracket); widen a few times if needed.
  for (double w = width; w <= 1e3 * width; w *= 8) {
    const double lo = std::max(b.lo, x - 0.5 * w), hi = std::min(b.hi, x + 0.5 * w);
    if (!(lo < hi)) break;
    const int sl = lo == b.lo ? b.sign_lo : certain_sign(f.evaluate(Interval(lo)));
    const int sh = certain_sign(f.evaluate(Interval(hi)));
    if (sl == b.sign_lo && sh == -b.sign_lo) return RootBracket{lo, hi, b.sign_lo};
  }
  return refine_root(f, b, width);
}

RootIsolation isolate_roots(const Bernstein<Interval>& f, const RootOptions& options) {
  if (!(options.width > 0) || !(options.min_piece > 0))
    throw ArgumentError("isolate_roots: width and min_piece must be > 0 (they are " +
                        format_double(options.width) + " and " + format_double(options.min_piece) +
                        ")");
  [[maybe_unused]] RoundingGuard<Interval> guard;
  RootIsolation out;
  const int n = f.degree();
  // Exact zeros at the ends are roots too; straddling ends cannot be decided.
  const Interval f0 = f[0], f1 = f[n];
  const bool z0 = f0.inf() == 0 && f0.sup() == 0, z1 = f1.inf() == 0 && f1.sup() == 0;
  if ((!z0 && f0.inf() <= 0 && f0.sup() >= 0) || (!z1 && f1.inf() <= 0 && f1.sup() >= 0))
    out.complete = false;
  if (!out.complete && options.stop_when_incomplete) return out;
  if (z0) out.roots.push_back({0.0, 0.0, 0});
  int budget = 4096;
  isolate(f, 0.0, 1.0, options, out, budget);
  if (!out.complete && options.stop_when_incomplete) return out;
  if (z1) out.roots.push_back({1.0, 1.0, 0});
  for (RootBracket& r : out.roots) r = solve_root(f, r, options.width);
  return out;
}

}  // namespace regionmill
