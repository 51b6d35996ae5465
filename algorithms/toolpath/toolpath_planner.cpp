#include <regionmill/toolpath/toolpath_planner.h>

#include <regionmill/toolpath/detail/planner.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <tuple>

#include <regionmill/classification/curvature_numerators.h>
#include <regionmill/classification/point_classifier.h>
#include <regionmill/gouge/gouge_classifier.h>
#include <regionmill/kernel/bernstein_roots.h>
#include <regionmill/kernel/distance.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/iso_curve.h>
#include <regionmill/kernel/number_text.h>
#include <regionmill/kernel/parallel_for.h>
#include <regionmill/kernel/parameter_interval.h>
#include <regionmill/kernel/trim_loops.h>
#include <regionmill/kernel/trimmed_domain.h>
#include <regionmill/mesh/tessellation.h>

namespace regionmill {

const char* to_string(MillStrategy s) {
  return s == MillStrategy::Paper      ? "paper"
         : s == MillStrategy::Adaptive ? "adaptive"
                                       : "ball-only";
}
const char* to_string(GougeCheck g) {
  return g == GougeCheck::Paper ? "paper" : "strict";
}
const char* to_string(BallAxis a) {
  return a == BallAxis::Normal ? "normal" : "z";
}

const char* to_string(DirectionChoice d) {
  return d == DirectionChoice::Auto ? "auto" : d == DirectionChoice::U ? "u" : "v";
}

double ball_stepover(double rho, double h, double kappa) {
  const double k =
      std::isnan(kappa) ? std::numeric_limits<double>::infinity() : std::max(0.0, kappa);
  if (std::isinf(k)) return 0;
  if (h >= rho) return 2 * rho / (1 + k * rho);
  // A circle of radius R = 1/k, the balls' centres on the circle R + rho, theta apart: the
  // cusp is at R + h where cos(theta/2) = ((R+h)^2 + (R+rho)^2 - rho^2) / (2 (R+h)(R+rho)).
  // With a = 1 - cos(theta/2) = q k^2 and q = h (2 rho - h) / (2 (1 + k h)(1 + k rho)), the
  // chord 2 R sin(theta/2) is 2 sqrt(q (2 - q k^2)), stable as k -> 0 (the plane's
  // 2 sqrt(2 rho h - h^2)). The effective-radius rule 1/rho' = 1/rho + k it replaces
  // underestimates the cusp where k h is not small (a fillet of 0.2 under a ball of 0.25,
  // h = 0.08: 0.11).
  const double q = h * (2 * rho - h) / (2 * (1 + k * h) * (1 + k * rho));
  const double a = q * k * k;
  if (a >= 1) return 2 / k;  // more than half the circle: its diameter
  return 2 * std::sqrt(q * (2 - a));
}

double flat_stepover(double r, double h, double kappa, double cap) {
  const double top = cap * 2 * r;
  if (std::isnan(kappa) || std::isinf(kappa)) return 0;
  if (kappa <= 0) return top;
  // Two disks tangent to a circle of curvature k at points theta apart leave a cusp of
  // (1/cos(theta/2) - 1) / k in the middle: h there at the chord
  // 2 sqrt(h (2 + k h) / k) / (1 + k h) (sqrt(8 h / k) while k h is small; that rule
  // underestimated the cusp on small fillets: 0.083 for h = 0.079).
  const double x = kappa * h;
  return std::min(2 * std::sqrt(h * (2 + x) / kappa) / (1 + x), top);
}

/// An axis-aligned box that contains the rational Bezier curve c (homogeneous, every
/// weight > 0): the box of its projected control points (convex hull property), in
/// outward-rounded interval arithmetic. Empty optional: a weight not certainly > 0.
static std::optional<std::pair<Vec3, Vec3>> hull_box(const HomogeneousCurve& c) {
  [[maybe_unused]] RoundingGuard<Interval> guard;
  const std::size_t n = c[3].coefficients().size();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    const Interval w = c[3].coefficients()[i];
    if (!(w.inf() > 0)) return std::nullopt;
    for (int q = 0; q < 3; ++q) {
      const Interval x = c[static_cast<std::size_t>(q)].coefficients()[i] / w;
      lo[q] = std::min(lo[q], x.inf());
      hi[q] = std::max(hi[q], x.sup());
    }
  }
  if (!(lo.allFinite() && hi.allFinite())) return std::nullopt;
  return std::make_pair(lo, hi);
}

bool curve_piece_far(const HomogeneousCurve& c, const GougeClassifier& tree, double r) {
  const auto box = hull_box(c);
  if (!box) return false;
  const auto& [lo, hi] = *box;
  // The ball around the box's centre through its corners, grown by relative 1e-9
  // against the rounding of centre and radius, must be clear of r.
  const Vec3 centre = 0.5 * (lo + hi);
  const double half = 0.5 * (hi - lo).norm();
  return !tree.closer_than(centre, r * (1 + 1e-9) + half * (1 + 1e-9));
}

namespace detail {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

void push_merged(Intervals& v, double lo, double hi) {
  if (!v.empty() && v.back().hi >= lo)
    v.back().hi = std::max(v.back().hi, hi);
  else
    v.push_back({lo, hi});
}

}  // namespace

// cut_ranges: see detail/planner.h.
std::vector<Intervals> cut_ranges(const TrimmedDomain& dom, Direction d,
                                  const std::vector<IsoPiece>& curves, double i0, double i1) {
  std::vector<Intervals> out(curves.size());
  if (dom.surface().trims.empty()) {
    for (std::size_t k = 0; k < curves.size(); ++k) out[k] = curves[k].ranges;
    return out;
  }
  std::vector<double> br;
  for (const IsoPiece& c : curves)
    for (const ParamInterval& r : c.ranges) br.insert(br.end(), {r.lo, r.hi});
  std::sort(br.begin(), br.end());
  br.erase(std::unique(br.begin(), br.end()), br.end());
  const bool closed = !curves.empty() && curves.back().iso < i1;
  std::vector<std::vector<std::pair<double, double>>> parts(curves.size());
  std::vector<std::size_t> active;
  for (std::size_t e = 0; e + 1 < br.size(); ++e) {
    const double e0 = br[e], e1 = br[e + 1], mid = 0.5 * (e0 + e1);
    active.clear();
    for (std::size_t k = 0; k < curves.size(); ++k)
      for (const ParamInterval& r : curves[k].ranges)
        if (r.lo <= mid && mid <= r.hi) {
          active.push_back(k);
          break;
        }
    for (std::size_t p = 0; p < active.size(); ++p) {
      const std::size_t k = active[p];
      const double w0 = p > 0 ? curves[active[p - 1]].iso : i0;
      const double w1 = p + 1 < active.size() ? curves[active[p + 1]].iso : i1;
      auto add = [&](double a, double b) {
        for (const auto& x : dom.band_shadow(d, a, b, e0, e1)) parts[k].push_back(x);
      };
      add(std::min(w0, curves[k].iso), std::max(w1, curves[k].iso));
      if (closed && p == 0 && active.size() > 1) add(curves[active.back()].iso, i1);
    }
  }
  for (std::size_t k = 0; k < curves.size(); ++k) {
    std::sort(parts[k].begin(), parts[k].end());
    for (const auto& [a, b] : parts[k])
      if (b > a) push_merged(out[k], a, b);
  }
  return out;
}

struct SurfaceContext {
  const ModelSurface* ms;
  TrimmedDomain domain;  ///< ms's trimmed domain, indexed for the cut ranges' iso lines
  std::shared_ptr<const NurbsSurface> surface;
  bool flip;
  SurfaceBernstein sb;
  PointClassifier classifier;
  std::vector<std::unique_ptr<PatchCurvature>> curvature;           // a * nv + b, lazily
  std::vector<std::optional<Bernstein2<Interval>>> mean_curvature;  // lazily
  std::vector<signed char> flat_end_safe;                           // -1: not yet known
  static constexpr int kGrid = 32;
  std::vector<std::vector<std::optional<BoxBounds>>> cells;  // per patch, kGrid^2, lazily
  SurfaceContext(const ModelSurface& m, bool flip_all)
      : ms(&m),
        domain(m),
        surface(std::make_shared<const NurbsSurface>(m.surface)),
        flip(m.flip_normal != flip_all),
        sb(surface),
        classifier(surface, flip) {
    const std::size_t n = static_cast<std::size_t>(sb.spans(Direction::U) * sb.spans(Direction::V));
    curvature.resize(n);
    mean_curvature.resize(n);
    flat_end_safe.assign(n, -1);
    cells.resize(n);
  }
  const PatchCurvature& patch_curvature(int a, int b) {
    auto& p = curvature[static_cast<std::size_t>(a * sb.spans(Direction::V) + b)];
    if (!p) p = std::make_unique<PatchCurvature>(surface, a, b);
    return *p;
  }
  const Bernstein2<Interval>& mean_numerator(int a, int b) {
    auto& e = mean_curvature[static_cast<std::size_t>(a * sb.spans(Direction::V) + b)];
    if (!e) e = mean_curvature_numerator(extract_bezier_patch<Interval>(*surface, a, b));
    return *e;
  }
  /// Patch (a, b) is certainly one the flat end cuts everywhere without a curvature of
  /// its own to fear: planar (L, M, N == 0 exactly), or developable (kappa == 0 exactly)
  /// with the mean-curvature numerator certainly bending away on all of it (Bernstein
  /// coefficients of one strict sign: a cylinder seen from outside). split_piece gives
  /// such a patch the flat end wherever it labels it.
  bool flat_end_patch(int a, int b) {
    signed char& known = flat_end_safe[static_cast<std::size_t>(a * sb.spans(Direction::V) + b)];
    if (known < 0) {
      const PatchShape shape = classifier.patch_shape(a, b);
      bool safe = shape == PatchShape::Flat;
      if (shape == PatchShape::Developable) {
        safe = true;
        for (const Interval& x : mean_numerator(a, b).coefficients())
          safe = safe && (flip ? certainly_positive(x) : certainly_negative(x));
      }
      known = safe ? 1 : 0;
    }
    return known == 1;
  }
  // Sign of the mean-curvature numerator (flipped as the normal): -1 bends away.
  int mean_sign(int a, int b, double s, double t) {
    const Bernstein2<Interval>* e = &mean_numerator(a, b);
    Interval x;
    {
      [[maybe_unused]] RoundingGuard<Interval> guard;
      x = e->evaluate(Interval(s), Interval(t));
    }
    const int sg = certainly_positive(x) ? 1 : certainly_negative(x) ? -1 : 0;
    return flip ? -sg : sg;
  }
};

/// The squared distance ||X_a w_b - X_b w_a||^2 of two iso-curve spans and (w_a w_b)^2, in
/// Bernstein form over a local range [lo, hi] (widened by 1e-15 so that rounding cannot
/// shrink it). Polynomial curves (both weights exactly 1) take the short way:
/// sum (X_a - X_b)^2, of half the degree, and no weight polynomial.
struct StripPolynomials {
  Bernstein<Interval> dist{0};
  std::optional<Bernstein<Interval>> ww2;  ///< empty: identically 1

  StripPolynomials() = default;
  StripPolynomials(const HomogeneousCurve& ca, const HomogeneousCurve& cb, double lo, double hi)
      : full_{&ca, &cb}, lo_(lo), hi_(hi) {
    [[maybe_unused]] RoundingGuard<Interval> guard;
    const Interval l(std::max(0.0, lo - 1e-15)), h(std::min(1.0, hi + 1e-15));
    auto unit = [](const Bernstein<Interval>& w) {
      for (const Interval& x : w.coefficients())
        if (!(x.inf() == 1 && x.sup() == 1)) return false;
      return true;
    };
    const bool polynomial = unit(ca[3]) && unit(cb[3]);
    HomogeneousCurve a, b;
    for (std::size_t k = 0; k < 4; ++k) {
      a[k] = ca[k].restrict(l, h);
      b[k] = cb[k].restrict(l, h);
    }
    for (std::size_t k = 0; k < 3; ++k) {
      const Bernstein<Interval> diff = polynomial ? a[k] - b[k] : a[k] * b[3] - b[k] * a[3];
      dist = k == 0 ? diff * diff : dist + diff * diff;
    }
    if (!polynomial) {
      const Bernstein<Interval> ww = a[3] * b[3];
      ww2 = ww * ww;
    }
    pieces_.emplace(std::array<HomogeneousCurve, 2>{std::move(a), std::move(b)});
  }
  /// Coefficient range of dist - s2 * ww2.
  std::pair<Interval, Interval> range(const Interval& s2) const {
    const std::vector<Interval>& dc = dist.coefficients();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < dc.size(); ++i) {
      const Interval f = ww2 ? dc[i] - s2 * ww2->coefficients()[i] : dc[i] - s2;
      lo = std::min(lo, f.inf());
      hi = std::max(hi, f.sup());
    }
    return {Interval(lo), Interval(hi)};
  }
  /// The two halves of the range.
  std::pair<StripPolynomials, StripPolynomials> halves() const {
    const Interval half(0.5);
    std::pair<StripPolynomials, StripPolynomials> out;
    auto [dl, dr] = dist.split(half);
    out.first.dist = std::move(dl);
    out.second.dist = std::move(dr);
    if (ww2) {
      auto [wl, wr] = ww2->split(half);
      out.first.ww2 = std::move(wl);
      out.second.ww2 = std::move(wr);
    }
    const double mid = 0.5 * (lo_ + hi_);
    out.first.full_ = out.second.full_ = full_;
    out.first.lo_ = lo_, out.first.hi_ = mid;
    out.second.lo_ = mid, out.second.hi_ = hi_;
    return out;
  }
  /// The bounding curve `side` (0: a, 1: b) over this range (homogeneous, weights > 0):
  /// its control points' hull contains the piece the pass will run over. Restricted from
  /// the whole span only when asked (the flat end's far test), not at every halving.
  const HomogeneousCurve& piece(int side) const {
    if (!pieces_) {
      [[maybe_unused]] RoundingGuard<Interval> guard;
      const Interval l(std::max(0.0, lo_ - 1e-15)), h(std::min(1.0, hi_ + 1e-15));
      std::array<HomogeneousCurve, 2> p;
      for (std::size_t q = 0; q < 2; ++q)
        for (std::size_t k = 0; k < 4; ++k) p[q][k] = (*full_[q])[k].restrict(l, h);
      pieces_ = std::move(p);
    }
    return (*pieces_)[static_cast<std::size_t>(side)];
  }

 private:
  /// The span's two curves (not owned: a strip's polynomials live while its caller's
  /// curves do).
  std::array<const HomogeneousCurve*, 2> full_{nullptr, nullptr};
  double lo_ = 0, hi_ = 1;  ///< local range in the span
  mutable std::optional<std::array<HomogeneousCurve, 2>> pieces_;
};

// ---------------------------------------------------------------- step-over

double Planner::allowed_stepover(SurfaceContext& c, Direction d, int j, double x0, double x1,
                                 double ia, double ib, bool adaptive, bool* could_be_flat,
                                 const StripPolynomials* curves) const {
  if (could_be_flat) *could_be_flat = false;
  // The flat end's step-over needs both bounding passes cut by the flat end over this
  // range: every point of both curve pieces at least r from R (then neither the symbolic
  // nor the AABB trimming moves any of it to the ball end). Tested on boxes that contain
  // the pieces themselves (their control hulls), far tighter than the strip's box.
  std::optional<bool> curves_far;
  auto pieces_far = [&]() {
    if (!curves_far) {
      bool far = curves != nullptr;
      for (int side = 0; side < 2 && far; ++side) {
        const HomogeneousCurve& hc = curves->piece(side);
        far = (!tree_ || curve_piece_far(hc, *tree_, r_gouge_)) &&
              (!strict_tree_ || curve_piece_far(hc, *strict_tree_, r_gouge_));
      }
      curves_far = far;
    }
    return *curves_far;
  };
  const Direction other = opposite(d);
  const std::vector<double>& ob = c.sb.breaks(other);
  double sigma = std::numeric_limits<double>::infinity();
  const int k0 = c.sb.span_of(other, ia), k1 = c.sb.span_of(other, ib);
  for (int k = std::min(k0, k1); k <= std::max(k0, k1); ++k) {
    const double b0 = ob[static_cast<std::size_t>(k)], b1 = ob[static_cast<std::size_t>(k + 1)];
    const double y0a = std::max(ia, b0), y1a = std::min(ib, b1);
    if (!(y1a >= y0a)) continue;
    // Local box, widened by a few ulps so that rounding of the map cannot shrink it.
    const double y0 = std::max(0.0, (y0a - b0) / (b1 - b0) - 1e-15);
    const double y1 = std::min(1.0, (y1a - b0) / (b1 - b0) + 1e-15);
    const BoxBounds bb = d == Direction::U ? cell_bounds(c, j, k, x0, x1, y0, y1)
                                           : cell_bounds(c, k, j, y0, y1, x0, x1);
    // Planar patches and developable ones bending away take the flat end as convex ones
    // do (split_piece gives it to them), with the flat end's step-over where both
    // passes keep it.
    const bool flat_end =
        bb.certainly_convex ||
        (adaptive && (d == Direction::U ? c.flat_end_patch(j, k) : c.flat_end_patch(k, j)));
    // The scallop lies in the normal section across the passes: its curvature, not the
    // largest principal one, sets the step-over.
    const double kmax = bb.bend_away_across[d == Direction::U ? 0 : 1];
    double s = ball_stepover(rho_, h_cusp_, kmax);
    Vec3 lo, hi;
    for (int q = 0; q < 3; ++q) {
      lo[q] = bb.position[static_cast<std::size_t>(q)].inf();
      hi[q] = bb.position[static_cast<std::size_t>(q)].sup();
    }
    const Vec3 centre = 0.5 * (lo + hi);
    const double half = 0.5 * (hi - lo).norm();
    if (could_be_flat && adaptive && (bb.possibly_convex || flat_end) &&
        !(tree_ && half < o_.tool_radius && tree_->closer_than(centre, o_.tool_radius - half)))
      *could_be_flat = true;
    if (adaptive && flat_end) {
      // The flat end's step-over needs the flat end on both passes: the box certainly
      // convex (no kappa root: both pieces are labelled convex) and both pieces proven
      // at least r from R (the gouge trimming keeps them). Gouging is decided at the CC
      // points, so the strip between them need not be r from R as well.
      if (pieces_far())
        s = std::max(s, flat_stepover(o_.tool_radius, h_cusp_, kmax, o_.flat_stepover_cap));
    }
    sigma = std::min(sigma, s);
  }
  return sigma;
}

// Bounds over a local box of patch (a, b) from a lazily computed 32 x 32 grid of cells:
// the union of the cells that meet the box (conservative: they contain it), so that
// each cell's interval evaluation is done once however many strips ask.
BoxBounds Planner::cell_bounds(SurfaceContext& c, int a, int b, double s0, double s1, double t0,
                               double t1) const {
  constexpr int G = SurfaceContext::kGrid;
  auto& cells = c.cells[static_cast<std::size_t>(a * c.sb.spans(Direction::V) + b)];
  if (cells.empty()) cells.resize(G * G);
  const int i0 = std::clamp(static_cast<int>(std::floor(s0 * G)), 0, G - 1);
  const int i1 = std::clamp(static_cast<int>(std::ceil(s1 * G)) - 1, i0, G - 1);
  const int j0 = std::clamp(static_cast<int>(std::floor(t0 * G)), 0, G - 1);
  const int j1 = std::clamp(static_cast<int>(std::ceil(t1 * G)) - 1, j0, G - 1);
  BoxBounds out;
  out.certainly_convex = true;
  out.possibly_convex = false;
  out.bend_away_max = -std::numeric_limits<double>::infinity();
  out.bend_away_across = {out.bend_away_max, out.bend_away_max};
  bool first = true;
  for (int i = i0; i <= i1; ++i)
    for (int j = j0; j <= j1; ++j) {
      std::optional<BoxBounds>& cell = cells[static_cast<std::size_t>(i * G + j)];
      if (!cell) {
        // The quotient rule's interval bounds of a rational patch can be loose by factors
        // of 100 near a span's ends: where they are (by more than a tenth of the ball's
        // curvature), the numerators bound the cell again. Splitting as well (depth > 0)
        // tightened ec_turbine-A's step-overs by 1 % for 15 times the iso curves' time.
        BoxBounds bb =
            c.sb.refined_box_bounds(a, b, double(i) / G, double(i + 1) / G, double(j) / G,
                                    double(j + 1) / G, c.flip, 0.1 / rho_, 0);
        if (!std::isfinite(bb.bend_away_max)) {
          // n may vanish in the cell (a collapsed edge, a pole): no interval bound.
          // Sample the curvature where n != 0 and double it; counted, and reported.
          const std::vector<double>& bu = c.sb.breaks(Direction::U);
          const std::vector<double>& bv = c.sb.breaks(Direction::V);
          const double u0 = bu[static_cast<std::size_t>(a)],
                       u1 = bu[static_cast<std::size_t>(a + 1)];
          const double v0 = bv[static_cast<std::size_t>(b)],
                       v1 = bv[static_cast<std::size_t>(b + 1)];
          double k = 0;
          for (int p = 0; p <= 4; ++p)
            for (int q = 0; q <= 4; ++q)
              k = std::max(k, sampled_bend_away(c, lerp_in(u0, u1, (i + p / 4.0) / G),
                                                lerp_in(v0, v1, (j + q / 4.0) / G)));
          bb.bend_away_max = 2 * k;
          bb.bend_away_across = {bb.bend_away_max, bb.bend_away_max};
          ++sampled_boxes_;
        }
        cell = bb;
      }
      out.bend_away_max = std::max(out.bend_away_max, cell->bend_away_max);
      for (std::size_t q = 0; q < 2; ++q)
        out.bend_away_across[q] = std::max(out.bend_away_across[q], cell->bend_away_across[q]);
      out.certainly_convex = out.certainly_convex && cell->certainly_convex;
      out.possibly_convex = out.possibly_convex || cell->possibly_convex;
      for (std::size_t q = 0; q < 3; ++q)
        out.position[q] = first
                              ? cell->position[q]
                              : Interval(std::min(out.position[q].inf(), cell->position[q].inf()),
                                         std::max(out.position[q].sup(), cell->position[q].sup()));
      first = false;
    }
  return out;
}

namespace {

/// The principal curvatures at a point measured bending away from the tool side's normal
/// (flip: -n), smaller first; nothing next to a collapsed edge, where n is tiny and the
/// curvature formula meaningless.
std::optional<std::array<double, 2>> bend_away_curvatures(const SurfaceDerivatives& sd, bool flip) {
  Vec3 n = sd.normal();
  const double l = n.norm();
  if (!(l > 1e-9 * (sd.su.squaredNorm() + sd.sv.squaredNorm())) || !std::isfinite(l)) return {};
  n /= (flip ? -l : l);
  const double E = sd.su.dot(sd.su), F = sd.su.dot(sd.sv), G = sd.sv.dot(sd.sv);
  const double L = sd.suu.dot(n), M = sd.suv.dot(n), N = sd.svv.dot(n);
  const double det = E * G - F * F;
  if (!(det > 0)) return {};
  const double K = (L * N - M * M) / det, H = (L * G - 2 * M * F + N * E) / (2 * det);
  const double root = std::sqrt(std::max(0.0, H * H - K));
  return std::array<double, 2>{-H - root, -H + root};
}

}  // namespace

double Planner::sampled_bend_away(SurfaceContext& c, double u, double v) const {
  const auto k = bend_away_curvatures(c.surface->derivatives(u, v), c.flip);
  return k ? (*k)[1] : 0;
}

// D(s) = ||X_a w_b - X_b w_a||^2 - sigma^2 w_a^2 w_b^2 on [lo, hi] (local to span j):
// every coefficient <= 0 proves the two curves closer than sigma there, every one > 0
// farther. The two polynomials are formed once per strip and span and split in half down
// the recursion (a split is exact up to the intervals' rounding), not formed again from
// the curves on every sub-range.
bool Planner::strip_needs(SurfaceContext& c, Direction d, int j, const StripPolynomials& sp,
                          double lo, double hi, double ia, double ib, bool adaptive,
                          Intervals& out) const {
  CoefficientSign sign;
  bool could_be_flat = false;
  // Curves that coincide here (a closed surface's seam, a collapsed edge) need nothing.
  if (sp.dist.coefficient_range().second.sup() <= 0) return false;
  const double sigma = allowed_stepover(c, d, j, lo, hi, ia, ib, adaptive, &could_be_flat, &sp);
  {
    [[maybe_unused]] RoundingGuard<Interval> guard;
    const auto [mn, mx] = sp.range(Interval(sigma) * Interval(sigma));
    sign = mx.sup() <= 0  ? CoefficientSign::Negative
           : mn.inf() > 0 ? CoefficientSign::Positive
                          : CoefficientSign::Mixed;
  }
  if (sign == CoefficientSign::Negative) return false;
  const std::vector<double>& rb = c.sb.breaks(d);
  const double g0 = rb[static_cast<std::size_t>(j)], g1 = rb[static_cast<std::size_t>(j + 1)];
  if (sign == CoefficientSign::Positive && could_be_flat && hi - lo > 8 * o_.min_subrange) {
    // Too far apart for this box's step-over; but smaller boxes may be the flat end's,
    // whose step-over is wider. Only if even the widest flat step-over fails is this final.
    [[maybe_unused]] RoundingGuard<Interval> guard;
    const double top = o_.flat_stepover_cap * 2 * o_.tool_radius;
    if (!(sp.range(Interval(top) * Interval(top)).first.inf() > 0)) sign = CoefficientSign::Mixed;
  }
  if (sign == CoefficientSign::Positive || hi - lo <= o_.min_subrange) {
    // Widened by 1e-14 of the span: the polynomials' halves are the exact halves of the
    // (widened) top range, the doubles lo, mid, hi their rounded ends.
    const double a = std::max(0.0, lo - 1e-14), b = std::min(1.0, hi + 1e-14);
    push_merged(out, g0 + a * (g1 - g0), b >= 1 ? g1 : g0 + b * (g1 - g0));
    return true;
  }
  const double mid = 0.5 * (lo + hi);
  const auto [left, right] = sp.halves();
  const bool l = strip_needs(c, d, j, left, lo, mid, ia, ib, adaptive, out);
  const bool r = strip_needs(c, d, j, right, mid, hi, ia, ib, adaptive, out);
  return l || r;
}

std::vector<IsoPiece> Planner::iso_curves(SurfaceContext& c, Direction d, bool adaptive,
                                          long& floor_hits, std::size_t limit) const {
  const Direction other = opposite(d);
  const std::vector<double>& rb = c.sb.breaks(d);
  const std::vector<double>& ob = c.sb.breaks(other);
  const double i0 = ob.front(), i1 = ob.back();
  const double min_gap = o_.min_iso_gap * (i1 - i0);
  // The boundary curves and the curves on the knot lines between Bezier spans start
  // the refinement: on a closed surface the two boundary curves coincide, and patch-
  // aligned strips keep the curvature bounds tight.
  std::vector<IsoPiece> out;
  struct Strip {
    double ia, ib;
    Intervals ranges;
  };
  std::vector<Strip> work;
  // A closed surface: the last boundary curve is the first one again (cut once, below).
  bool closed = true;
  const double scale = c.surface->control_box().diagonal();
  for (int k = 0; k <= 16 && closed; ++k) {
    const double t = lerp_in(rb.front(), rb.back(), k / 16.0);
    const Vec2 a = uv(d, i0, t), b = uv(d, i1, t);
    closed = (c.surface->evaluate(a.x(), a.y()) - c.surface->evaluate(b.x(), b.y())).norm() <=
             1e-12 * scale;
  }
  const Intervals all{{rb.front(), rb.back()}};
  for (std::size_t k = 0; k < ob.size(); ++k) {
    out.push_back({ob[k], all});
    if (k + 1 < ob.size()) work.push_back({ob[k], ob[k + 1], all});
  }
  if (closed && ob.size() == 2) {
    // One span all the way round: the strip's two curves are the same curve, so their
    // distance says nothing about the surface between them (MODERN_Sink_1.brep face 54,
    // degree 6 around, was cut along its seam only). Its middle curve is needed.
    const double im = 0.5 * (i0 + i1);
    out.push_back({im, all});
    work = {{i0, im, all}, {im, i1, all}};
  }
  while (!work.empty()) {
    Strip s = std::move(work.back());
    work.pop_back();
    Intervals need;
    for (const ParamInterval& r : s.ranges) {
      for (int j = c.sb.span_of(d, r.lo); j < c.sb.spans(d); ++j) {
        const double g0 = rb[static_cast<std::size_t>(j)], g1 = rb[static_cast<std::size_t>(j + 1)];
        if (g0 >= r.hi) break;
        const double lo = std::max(0.0, (std::max(r.lo, g0) - g0) / (g1 - g0));
        const double hi = std::min(1.0, (std::min(r.hi, g1) - g0) / (g1 - g0));
        if (!(hi > lo)) continue;
        const HomogeneousCurve ca = c.sb.iso_span(d, s.ia, j), cb = c.sb.iso_span(d, s.ib, j);
        strip_needs(c, d, j, StripPolynomials(ca, cb, lo, hi), lo, hi, s.ia, s.ib, adaptive, need);
      }
    }
    if (need.empty()) continue;
    if (s.ib - s.ia <= min_gap) {
      ++floor_hits;
      continue;
    }
    const double im = 0.5 * (s.ia + s.ib);
    out.push_back({im, need});
    // The curves only grow: past the limit, this direction has lost already.
    if (out.size() - 1 > limit) return {};
    work.push_back({s.ia, im, need});
    work.push_back({im, s.ib, std::move(need)});
  }
  std::sort(out.begin(), out.end(),
            [](const IsoPiece& a, const IsoPiece& b) { return a.iso < b.iso; });
  if (closed && out.size() > 2) out.pop_back();
  return out;
}

// ---------------------------------------------------------------- split at kappa roots

namespace {

ToolPiece piece_for(SurfaceLabel l, int mean_sign, double lo, double hi) {
  switch (l) {
    case SurfaceLabel::Convex:
      return {lo, hi, ToolKind::Flat, PassReason::Convex};
    case SurfaceLabel::Concave:
      return {lo, hi, ToolKind::Ball, PassReason::Concave};
    case SurfaceLabel::Saddle:
      return {lo, hi, ToolKind::Ball, PassReason::Saddle};
    case SurfaceLabel::Parabolic:
      return {lo, hi, ToolKind::Ball, PassReason::Parabolic};
    case SurfaceLabel::Developable:
      // The flat end may cut where the non-zero principal curvature bends away.
      return {lo, hi, mean_sign < 0 ? ToolKind::Flat : ToolKind::Ball, PassReason::Developable};
    case SurfaceLabel::Flat:
      return {lo, hi, ToolKind::Flat, PassReason::Flat};
    case SurfaceLabel::Degenerate:
      return {lo, hi, ToolKind::Ball, PassReason::Undecided};
  }
  return {lo, hi, ToolKind::Ball, PassReason::Undecided};
}

}  // namespace

std::vector<ToolPiece> Planner::split_piece(SurfaceContext& c, Direction d, double iso, double lo,
                                            double hi, long& undecided) const {
  const Direction other = opposite(d);
  const std::vector<double>& rb = c.sb.breaks(d);
  const std::vector<double>& ob = c.sb.breaks(other);
  const int k = c.sb.span_of(other, iso);
  const double o0 = ob[static_cast<std::size_t>(k)], o1 = ob[static_cast<std::size_t>(k + 1)];
  std::vector<ToolPiece> out;
  auto add = [&](ToolPiece p) {
    if (!(p.hi > p.lo)) return;
    if (!out.empty() && out.back().tool == p.tool && out.back().reason == p.reason &&
        out.back().hi == p.lo)
      out.back().hi = p.hi;
    else
      out.push_back(p);
  };
  for (int j = c.sb.span_of(d, lo); j < c.sb.spans(d); ++j) {
    const double g0 = rb[static_cast<std::size_t>(j)], g1 = rb[static_cast<std::size_t>(j + 1)];
    if (g0 >= hi) break;
    const double a = std::max(lo, g0), b = std::min(hi, g1);
    if (!(b > a)) continue;
    const int pa = d == Direction::U ? j : k, pb = d == Direction::U ? k : j;
    const PatchCurvature& pc = c.patch_curvature(pa, pb);
    auto label_at = [&](double t0, double t1) {
      const double t = 0.5 * (t0 + t1);
      const Vec2 q = uv(d, iso, t);
      const CertifiedLabel pl = c.classifier.label(q.x(), q.y());
      int ms = 0;
      if (pl.label == SurfaceLabel::Developable) {
        const double s = (q.x() - pc.u0()) / (pc.u1() - pc.u0()),
                     tt = (q.y() - pc.v0()) / (pc.v1() - pc.v0());
        ms = c.mean_sign(pa, pb, s, tt);
      }
      return piece_for(pl.label, ms, t0, t1);
    };
    const PatchShape shape = c.classifier.patch_shape(pa, pb);
    if (shape != PatchShape::Generic) {
      add(label_at(a, b));
      continue;
    }
    RootIsolation roots;
    const double la = (a - g0) / (g1 - g0), lb = (b - g0) / (g1 - g0);
    {
      [[maybe_unused]] RoundingGuard<Interval> guard;
      const Interval t = local_parameter(iso, o0, o1);
      const Bernstein<Interval> kr =
          d == Direction::U ? pc.enclosure().kappa.at_v(t) : pc.enclosure().kappa.at_u(t);
      const Bernstein<Interval> piece = kr.restrict(Interval(la), Interval(lb));
      roots = isolate_roots(piece);
    }
    if (!roots.complete) {
      // Either kappa vanishes along the whole iso curve (it lies on the parabolic set,
      // e.g. the teapot rim), or the enclosure cannot separate the roots: decide exactly.
      const Exact te = (Exact(iso) - Exact(o0)) / (Exact(o1) - Exact(o0));
      const Bernstein<Exact> full =
          d == Direction::U ? pc.exact().kappa.at_v(te) : pc.exact().kappa.at_u(te);
      const Bernstein<Exact> ke = full.restrict(Exact(la), Exact(lb));
      if (ke.coefficient_sign() == CoefficientSign::Zero) {
        add({a, b, ToolKind::Ball, PassReason::Parabolic});
        continue;
      }
      // Roots at the piece's ends (kappa = 0 where n = 0 on a collapsed edge) defeat
      // the interval isolation: divide them out exactly, f = s^a (1-s)^b g, and isolate g.
      std::vector<Exact> cf = ke.coefficients();
      while (cf.size() > 1 && CGAL::sign(cf.back()) == CGAL::ZERO) {
        const int n = static_cast<int>(cf.size()) - 1;
        std::vector<Exact> g(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i)
          g[static_cast<std::size_t>(i)] =
              cf[static_cast<std::size_t>(i)] * Exact(n) / Exact(n - i);
        cf = std::move(g);
      }
      while (cf.size() > 1 && CGAL::sign(cf.front()) == CGAL::ZERO) {
        const int n = static_cast<int>(cf.size()) - 1;
        std::vector<Exact> g(static_cast<std::size_t>(n));
        for (int i = 1; i <= n; ++i)
          g[static_cast<std::size_t>(i - 1)] =
              cf[static_cast<std::size_t>(i)] * Exact(n) / Exact(i);
        cf = std::move(g);
      }
      std::vector<Interval> ci(cf.size());
      for (std::size_t i = 0; i < cf.size(); ++i) {
        const auto [l, h] = CGAL::to_interval(cf[i]);
        ci[i] = Interval(l, h);
      }
      roots = isolate_roots(Bernstein<Interval>(std::move(ci)));
      if (!roots.complete) {
        ++undecided;
        add({a, b, ToolKind::Ball, PassReason::Undecided});
        continue;
      }
    }
    double prev = a;
    for (const RootBracket& r : roots.roots) {
      const double x = a + r.mid() * (b - a);
      if (x > prev) add(label_at(prev, x));
      prev = std::max(prev, x);
    }
    if (b > prev) add(label_at(prev, b));
  }
  return out;
}

// ---------------------------------------------------------------- trimming (AABB side)

Intervals Planner::aabb_near(SurfaceContext& c, Direction d, double iso, double lo, double hi,
                             const GougeClassifier& tree) const {
  // Samples dense enough that a gouge interval of CL length r/4 cannot hide between two.
  auto point = [&](double t) {
    const Vec2 q = uv(d, iso, t);
    return c.surface->evaluate(q.x(), q.y());
  };
  double length = 0;
  {
    Vec3 prev = point(lo);
    for (int k = 1; k <= 32; ++k) {
      const Vec3 p = point(lerp_in(lo, hi, k / 32.0));
      length += (p - prev).norm();
      prev = p;
    }
  }
  const int n = std::clamp(static_cast<int>(std::ceil(8 * length / o_.tool_radius)), 16, 20000);
  auto near = [&](double t) { return tree.closer_than(point(t), r_gouge_); };
  auto boundary = [&](double a, double b, bool near_a) {
    while (b - a > o_.trim_resolution) {
      const double m = 0.5 * (a + b);
      if (m <= a || m >= b) break;
      (near(m) == near_a ? a : b) = m;
    }
    return 0.5 * (a + b);
  };
  Intervals out;
  double t_prev = lo;
  bool n_prev = near(lo);
  double start = lo;
  for (int k = 1; k <= n; ++k) {
    const double t = k == n ? hi : lo + (hi - lo) * k / n;
    const bool nt = near(t);
    if (nt != n_prev) {
      const double x = boundary(t_prev, t, n_prev);
      if (n_prev) push_merged(out, start, x);
      start = x;
    }
    t_prev = t;
    n_prev = nt;
  }
  if (n_prev) push_merged(out, start, hi);
  return out;
}

// ---------------------------------------------------------------- CL points

Vec3 Planner::unit_normal(SurfaceContext& c, Direction d, double iso, double t, double lo,
                          double hi) const {
  const std::vector<double>& ob = c.sb.breaks(opposite(d));
  const double towards = 0.5 * (ob.front() + ob.back());
  {
    // The running derivative vanishes (the iso curve collapses to a point here: a pole,
    // an apex): n has the limit from inside the surface across the iso curve. With
    // S_t(w) ~ (w - iso) S_uv, that is sign(w - iso) S_uv x S_v (iso = v) or
    // sign(w - iso) S_u x S_uv (iso = u).
    const Vec2 q = uv(d, iso, t);
    const SurfaceDerivatives sd = c.surface->derivatives(q.x(), q.y());
    const Vec3& st = d == Direction::U ? sd.su : sd.sv;
    const Vec3& sw = d == Direction::U ? sd.sv : sd.su;
    if (st.norm() <= 1e-9 * sw.norm() && sw.norm() > 0) {
      const Vec3 m = (towards >= iso ? 1.0 : -1.0) *
                     (d == Direction::U ? Vec3(sd.suv.cross(sd.sv)) : Vec3(sd.su.cross(sd.suv)));
      const double l = m.norm();
      if (l > 0 && std::isfinite(l)) return (c.flip ? -m : m) / l;
    }
  }
  for (int attempt = 0; attempt < 8; ++attempt) {
    const Vec2 q = uv(d, iso, t);
    const Vec3 n = c.surface->derivatives(q.x(), q.y()).normal();
    const double l = n.norm();
    if (l > 0 && std::isfinite(l)) return (c.flip ? -n : n) / l;
    // n = 0 (a collapsed edge): the limit from inside the piece.
    t = t + (0.5 * (lo + hi) - t) * 1e-10 * std::pow(10.0, attempt);
  }
  // Still none: nudge across the iso curve.
  for (int attempt = 0; attempt < 8; ++attempt) {
    const double w = iso + (towards - iso) * 1e-10 * std::pow(10.0, attempt);
    const Vec2 q = uv(d, w, 0.5 * (lo + hi));
    const Vec3 n = c.surface->derivatives(q.x(), q.y()).normal();
    const double l = n.norm();
    if (l > 0 && std::isfinite(l)) return (c.flip ? -n : n) / l;
  }
  return Vec3::UnitZ();
}

Pass Planner::sample(SurfaceContext& c, Direction d, double iso, const ToolPiece& p,
                     int surface_file) const {
  Pass pass;
  pass.surface = surface_file;
  pass.tool = p.tool;
  pass.reason = p.reason;
  pass.direction = d;
  pass.iso = iso;
  pass.t0 = p.lo;
  pass.t1 = p.hi;
  const bool flat = p.tool == ToolKind::Flat;
  struct Sample {
    double t;
    Vec3 cc;
    ClPoint cl;
  };
  auto at = [&](double t) {
    const Vec2 q = uv(d, iso, t);
    Sample s{t, c.surface->evaluate(q.x(), q.y()), {}};
    const Vec3 n = unit_normal(c, d, iso, t, p.lo, p.hi);
    if (flat || o_.ball_axis == BallAxis::Normal) {
      s.cl.tip = s.cc;  // flat: the disk's centre on S; ball along n: centre - rho n = S
      s.cl.axis = n;
    } else {
      s.cl.axis = Vec3::UnitZ();
      s.cl.tip = s.cc + rho_ * n - rho_ * s.cl.axis;
    }
    return s;
  };
  std::vector<Sample> pts{at(p.lo)};
  // Recursive bisection: the chord between two CL points stays within chordal of the
  // CL curve's midpoint, and the axis turns by at most max_axis_step.
  std::vector<std::pair<Sample, int>> stack{{at(p.hi), 0}};
  const int min_depth = 2, max_depth = 16;
  while (!stack.empty()) {
    const Sample& a = pts.back();
    auto [b, depth] = stack.back();
    const Sample m = at(0.5 * (a.t + b.t));
    const double dev = point_segment_distance(m.cl.tip, a.cl.tip, b.cl.tip);
    const double dev_cc = (m.cc - 0.5 * (a.cc + b.cc)).norm();
    const double angle = std::acos(std::clamp(a.cl.axis.dot(b.cl.axis), -1.0, 1.0));
    const bool fine =
        depth >= min_depth && dev <= chordal_ && dev_cc <= chordal_ && angle <= o_.max_axis_step;
    if (fine || depth >= max_depth) {
      pts.push_back(b);
      stack.pop_back();
    } else {
      stack.back().second = depth + 1;
      stack.push_back({m, depth + 1});
    }
  }
  for (const Sample& s : pts) {
    pass.uv.push_back(uv(d, iso, s.t));
    pass.cc.push_back(s.cc);
    pass.cl.push_back(s.cl);
  }
  return pass;
}

double Planner::path_length(SurfaceContext& c, Direction d,
                            const std::vector<IsoPiece>& curves) const {
  const std::vector<double>& ob = c.sb.breaks(opposite(d));
  const std::vector<Intervals> cut = cut_ranges(c.domain, d, curves, ob.front(), ob.back());
  double length = 0;
  for (std::size_t k = 0; k < curves.size(); ++k)
    for (const ParamInterval& r : cut[k])
      length +=
          sample(c, d, curves[k].iso, {r.lo, r.hi, ToolKind::Ball, PassReason::Convex}, 0).length();
  return length;
}

// ---------------------------------------------------------------- the run

MillResult Planner::run() {
  const auto start = std::chrono::steady_clock::now();
  check_inputs();
  check_work_estimate();
  MillResult res = empty_result();
  find_parabolic_set(res);
  std::vector<SurfacePlan> plans = plan_iso_curves(res);
  std::vector<Pass> flat_passes, ball_passes;
  plan_surfaces(plans, res, flat_passes, ball_passes);
  for (const Pass& p : flat_passes) res.summary.planned_flat_length += p.length();
  for (const Pass& p : ball_passes) res.summary.planned_ball_length += p.length();
  if (o_.interference) check_interference(plans, res, flat_passes, ball_passes);
  summarise(res, std::move(flat_passes), std::move(ball_passes));
  const auto t_areas = Clock::now();
  res.areas = measure_tool_areas(model_, index_, res.directions, res.toolpath.passes,
                                 res.unreachable, res.regions, tree_.get(), o_.tool_radius);
  res.summary.seconds_areas = since(t_areas);
  res.summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

void Planner::check_inputs() {
  if (model_.surfaces.empty()) throw ArgumentError("plan_toolpath: empty model");
  if (const std::optional<std::string> problem = model_size_problem(model_))
    throw ArgumentError("plan_toolpath: " + *problem);
  check_mill_options(o_);
  if (!index_.empty() && index_.size() != model_.surfaces.size())
    throw ArgumentError("plan_toolpath: one file index per surface");
  rho_ = o_.ball_radius > 0 ? o_.ball_radius : o_.tool_radius;
  chordal_ = o_.chordal > 0 ? o_.chordal : 0.1 * o_.scallop;
  // The chord error along a pass lifts the tool off the surface by up to `chordal`
  // where the pass bends toward the tool: the cross-feed cusps get the rest of h.
  h_cusp_ = o_.scallop - chordal_;
  diag_ = model_.control_box().diagonal();
}

void Planner::check_work_estimate() const {
  const bool check = o_.interference && o_.max_check_positions > 0;
  if (!check && !(o_.max_cl_points > 0)) return;
  // Before any planning: a pass cuts a strip no wider than the widest step-over there
  // (the tool's on a circle of the smallest curvature bending away from it: flat_stepover
  // and ball_stepover, each at most their plane's value), so the passes are at least
  // sum(area / widest) long over a 16 x 16 grid per surface (midpoint rule, inside the
  // trims); the interference check places a position every `spacing` along them
  // (check_budget), and where the surface curves in every direction (principal
  // curvatures of one sign) the chord error needs a CL point every sqrt(8 chordal /
  // kappa) at least, kappa the smaller magnitude. Above a limit the planning would take
  // minutes and gigabytes before the check refused, or write documents beyond any use.
  const double spacing = position_spacing(interference_tolerance());
  const bool flat = o_.strategy != MillStrategy::BallOnly;
  double length = 0, area = 0, cl_points = 0;
  for (const ModelSurface& ms : model_.surfaces) {
    const NurbsSurface& S = ms.surface;
    const bool flip = ms.flip_normal != o_.flip_normals;
    const double u0 = S.knots_u().front(), u1 = S.knots_u().back();
    const double v0 = S.knots_v().front(), v1 = S.knots_v().back();
    constexpr int kN = 16;
    for (int i = 0; i < kN; ++i)
      for (int j = 0; j < kN; ++j) {
        const double u = lerp_in(u0, u1, (i + 0.5) / kN), v = lerp_in(v0, v1, (j + 0.5) / kN);
        if (!ms.trims.empty() && !inside_trims(ms, Vec2(u, v))) continue;
        const SurfaceDerivatives d = S.derivatives(u, v);
        const double dA = d.normal().norm() * (u1 - u0) * (v1 - v0) / (kN * kN);
        const auto k = bend_away_curvatures(d, flip);
        if (!(dA > 0) || !std::isfinite(dA) || !k) continue;
        const double away = std::max(0.0, (*k)[0]);
        if (!std::isfinite(away)) continue;
        const double widest = std::max(
            ball_stepover(rho_, h_cusp_, away),
            flat ? flat_stepover(o_.tool_radius, h_cusp_, away, o_.flat_stepover_cap) : 0.0);
        area += dA;
        length += dA / widest;
        const double bend =
            (*k)[0] * (*k)[1] > 0 ? std::min(std::fabs((*k)[0]), std::fabs((*k)[1])) : 0.0;
        if (std::isfinite(bend)) cl_points += dA / widest * std::sqrt(bend / (8 * chordal_));
      }
  }
  const double n = length / spacing;
  char msg[600];
  if (check && n > static_cast<double>(o_.max_check_positions)) {
    std::snprintf(msg, sizeof msg,
                  "the interference check would test at least about %.3g tool positions "
                  "(limit %ld; passes of at least %.3g over an area of %.3g, a position every "
                  "%.3g): a larger scallop or tool, fewer faces, or no interference check "
                  "makes it smaller",
                  n, o_.max_check_positions, length, area, spacing);
    throw ToolpathLimitError(ToolpathLimitError::Bound::CheckPositions, msg);
  }
  if (o_.max_cl_points > 0 && cl_points > static_cast<double>(o_.max_cl_points)) {
    std::snprintf(msg, sizeof msg,
                  "the toolpath would have at least about %.3g CL points (limit %ld; passes of "
                  "at least %.3g over an area of %.3g, chordal %.3g): a larger scallop or "
                  "chordal, a larger tool, or fewer faces makes it smaller",
                  cl_points, o_.max_cl_points, length, area, chordal_);
    throw ToolpathLimitError(ToolpathLimitError::Bound::ClPoints, msg);
  }
}

MillResult Planner::empty_result() const {
  MillResult res;
  res.chordal = chordal_;
  const Box3 box = model_.control_box();
  const double diag = box.diagonal();
  res.toolpath.units = model_.units;
  res.toolpath.flat = {ToolKind::Flat, o_.tool_radius, 1};
  res.toolpath.ball = {ToolKind::Ball, rho_, 2};
  res.toolpath.safe_centre = 0.5 * (box.lo + box.hi);
  res.toolpath.safe_radius = 0.5 * diag + (o_.clearance > 0 ? o_.clearance : 0.05 * diag) + rho_;
  return res;
}

void Planner::find_parabolic_set(MillResult& res) {
  // The parabolic set R: the region map's curves (every kind: each bounds a region)
  // and its unresolved singular points, as segments in 3-D.
  RegionMapOptions ro;
  ro.tolerance = o_.region_tolerance;
  ro.flip_normals = o_.flip_normals;
  ro.progress = o_.progress;
  const auto t_phase = Clock::now();
  res.regions = compute_region_map(model_, ro);
  res.summary.seconds_region_map = since(t_phase);
  for (const ParabolicCurve& pc : res.regions.curves) {
    const std::size_t n = pc.xyz.size();
    for (std::size_t i = 0; i + 1 < n; ++i) segments_.push_back({pc.xyz[i], pc.xyz[i + 1]});
    if (pc.closed && n > 2) segments_.push_back({pc.xyz[n - 1], pc.xyz[0]});
    if (n == 1) segments_.push_back({pc.xyz[0], pc.xyz[0]});
  }
  // Unresolved points (undecided cells) may hide a parabolic piece: they count as R.
  // Degenerate ones (n = 0 on a collapsed edge, e.g. a sphere's pole) are artefacts of
  // the parametrisation, not of the shape.
  for (const SingularPoint& sp : res.regions.singular_points)
    if (sp.kind != SingularKind::Degenerate) segments_.push_back({sp.xyz, sp.xyz});
  res.gouge.segments = static_cast<long>(segments_.size());
  {
    // The polylines' vertices lie within `band` (parameters) of the true curves and
    // their chords within chord_tolerance * diag: the flat end keeps r plus that from
    // them. The parameter band is turned into xyz with twice the largest sampled
    // first derivative of the surfaces.
    double band = 0;
    for (const ParabolicCurve& pc : res.regions.curves) band = std::max(band, pc.band);
    double lip = 0;
    if (band > 0)
      for (const ModelSurface& ms : model_.surfaces) {
        const NurbsSurface& S = ms.surface;
        const double u0 = S.knots_u().front(), u1 = S.knots_u().back();
        const double v0 = S.knots_v().front(), v1 = S.knots_v().back();
        for (int i = 0; i <= 32; ++i)
          for (int j = 0; j <= 32; ++j) {
            const SurfaceDerivatives sd =
                S.derivatives(lerp_in(u0, u1, i / 32.0), lerp_in(v0, v1, j / 32.0));
            if (std::isfinite(sd.su.norm()) && std::isfinite(sd.sv.norm()))
              lip = std::max({lip, sd.su.norm(), sd.sv.norm()});
          }
      }
    r_gouge_ = o_.tool_radius + ro.chord_tolerance * diag_ + 2 * band * lip;
  }
  if (!segments_.empty()) tree_ = std::make_unique<GougeClassifier>(segments_);
  if (o_.gouge_check == GougeCheck::Strict) {
    TessellationOptions to;
    to.flip_normals = o_.flip_normals;
    std::vector<std::array<Vec3, 3>> tris = concave_saddle_triangles(tessellate(model_, to));
    if (!tris.empty())
      strict_tree_ = std::make_unique<GougeClassifier>(Segments{}, std::move(tris));
  }
}

std::vector<Planner::SurfacePlan> Planner::plan_iso_curves(MillResult& res) const {
  const bool adaptive = o_.strategy == MillStrategy::Adaptive;
  // Every surface in parallel (each has its own caches); the rest of the planning runs
  // in order.
  std::vector<SurfacePlan> plans(model_.surfaces.size());
  const auto t_phase = Clock::now();
  ProgressCounter done(o_.progress, "iso curves", static_cast<long>(plans.size()));
  parallel_for(plans.size(), 0, [&](unsigned, std::size_t si) {
    const ProgressStep step(done);
    SurfacePlan& sp = plans[si];
    sp.c = context(si);
    SurfaceContext& c = *sp.c;
    // Direction: the one with fewer passes (iso curves) under this strategy; ties: the
    // shorter toolpath (its CL length over the cut ranges, before trimming and
    // interference). The shorter direction alone can need several times the passes (many
    // short ones: more linking moves and checking), so it only breaks ties.
    auto shorter_v = [&](const std::vector<IsoPiece>& cu, const std::vector<IsoPiece>& cv) {
      if (cv.size() != cu.size()) return cv.size() < cu.size();
      return path_length(c, Direction::V, cv) < path_length(c, Direction::U, cu);
    };
    if (o_.direction == DirectionChoice::Auto) {
      long fu = 0, fv = 0;
      // v is planned only as far as it can still win (a closed surface drops one curve
      // at the end, hence the one extra).
      std::vector<IsoPiece> cu = iso_curves(c, Direction::U, adaptive, fu),
                            cv = iso_curves(c, Direction::V, adaptive, fv, cu.size());
      if (!cv.empty() && shorter_v(cu, cv)) {
        sp.d = Direction::V, sp.curves = std::move(cv), sp.floor_hits = fv;
      } else {
        sp.d = Direction::U, sp.curves = std::move(cu), sp.floor_hits = fu;
      }
    } else {
      sp.d = o_.direction == DirectionChoice::U ? Direction::U : Direction::V;
      sp.curves = iso_curves(c, sp.d, adaptive, sp.floor_hits);
    }
    // The ball-only toolpath of the same h, for the comparison (the same curves as
    // paper and ball-only; adaptive has its own).
    // Its direction is the one the ball-only strategy itself would pick (auto: fewer
    // ball-only passes), not necessarily the adaptive toolpath's.
    if (adaptive) {
      long ignored = 0;
      sp.ball_only_curves = iso_curves(
          c, o_.direction == DirectionChoice::Auto ? Direction::U : sp.d, false, ignored);
      sp.ball_only_d = o_.direction == DirectionChoice::Auto ? Direction::U : sp.d;
      if (o_.direction == DirectionChoice::Auto) {
        std::vector<IsoPiece> bv =
            iso_curves(c, Direction::V, false, ignored, sp.ball_only_curves.size());
        if (!bv.empty() && shorter_v(sp.ball_only_curves, bv))
          sp.ball_only_curves = std::move(bv), sp.ball_only_d = Direction::V;
      }
    }
  });
  res.summary.seconds_iso_curves = since(t_phase);
  return plans;
}

void Planner::plan_surfaces(std::vector<SurfacePlan>& plans, MillResult& res,
                            std::vector<Pass>& flat_passes, std::vector<Pass>& ball_passes) const {
  // On all cores: each surface fills its own result, merged in surface order below (the
  // toolpath does not depend on the threads).
  std::vector<SurfaceOut> outs(model_.surfaces.size());
  const auto t_surfaces = Clock::now();
  ProgressCounter done(o_.progress, "passes", static_cast<long>(model_.surfaces.size()));
  parallel_for(model_.surfaces.size(), 0, [&](unsigned, std::size_t si) {
    outs[si] = plan_surface(si, plans[si]);
    done.step();
  });
  // The per-surface phases' wall time, shared out in proportion to their CPU time.
  const double wall = since(t_surfaces);
  double cpu = 0;
  MillSummary& S = res.summary;
  for (SurfaceOut& o : outs) {
    const MillSummary& s = o.res.summary;
    cpu += s.seconds_ball_only + s.seconds_split + s.seconds_trimming + s.seconds_sampling;
    res.directions.push_back(o.res.directions.front());
    S.iso_gap_floor_hits += s.iso_gap_floor_hits;
    S.iso_curves += s.iso_curves;
    S.ball_only_iso_curves += s.ball_only_iso_curves;
    S.ball_only_length += s.ball_only_length;
    S.ball_only_cc_length += s.ball_only_cc_length;
    S.undecided_pieces += s.undecided_pieces;
    S.collapsed_pieces += s.collapsed_pieces;
    S.seconds_ball_only += s.seconds_ball_only;
    S.seconds_split += s.seconds_split;
    S.seconds_trimming += s.seconds_trimming;
    S.seconds_sampling += s.seconds_sampling;
    GougeReport& g = o.res.gouge;
    res.gouge.flat_pieces_checked += g.flat_pieces_checked;
    res.gouge.symbolic_unresolved += g.symbolic_unresolved;
    for (auto* v : {&g.symbolic, &g.aabb, &g.strict}) {
      std::vector<TrimInterval>& to = v == &g.symbolic ? res.gouge.symbolic
                                      : v == &g.aabb   ? res.gouge.aabb
                                                       : res.gouge.strict;
      to.insert(to.end(), v->begin(), v->end());
    }
    const CrossCheck& x = o.res.cross_check;
    res.cross_check.matched += x.matched;
    res.cross_check.symbolic_only += x.symbolic_only;
    res.cross_check.aabb_only += x.aabb_only;
    res.cross_check.max_boundary_difference =
        std::max(res.cross_check.max_boundary_difference, x.max_boundary_difference);
    for (Pass& p : o.res.unreachable) res.unreachable.push_back(std::move(p));
    for (Pass& p : o.flat_passes) flat_passes.push_back(std::move(p));
    for (Pass& p : o.ball_passes) ball_passes.push_back(std::move(p));
    o = SurfaceOut{};
  }
  if (cpu > 0)
    for (double* x :
         {&S.seconds_ball_only, &S.seconds_split, &S.seconds_trimming, &S.seconds_sampling})
      *x *= wall / cpu;
}

Planner::SurfaceOut Planner::plan_surface(std::size_t si, SurfacePlan& sp) const {
  SurfaceOut out;
  MillResult& res = out.res;
  const bool adaptive = o_.strategy == MillStrategy::Adaptive;
  const int file = static_cast<int>(index_.empty() ? si : index_[si]);
  SurfaceContext& c = *sp.c;
  const Direction d = sp.d;
  const std::vector<IsoPiece>& curves = sp.curves;
  res.directions.push_back(d);
  res.summary.iso_gap_floor_hits += sp.floor_hits;
  res.summary.iso_curves += static_cast<long>(curves.size());
  auto t_phase = Clock::now();
  const std::vector<IsoPiece>& bo = adaptive ? sp.ball_only_curves : curves;
  res.summary.ball_only_iso_curves += static_cast<long>(bo.size());
  const std::vector<double>& ob = c.sb.breaks(opposite(d));
  const Direction bd = adaptive ? sp.ball_only_d : d;
  const std::vector<double>& bob = c.sb.breaks(opposite(bd));
  const std::vector<Intervals> bo_cut = cut_ranges(c.domain, bd, bo, bob.front(), bob.back());
  for (std::size_t k = 0; k < bo.size(); ++k)
    for (const ParamInterval& r : bo_cut[k]) {
      ToolPiece tp{r.lo, r.hi, ToolKind::Ball, PassReason::Convex};
      const Pass bp = sample(c, bd, bo[k].iso, tp, file);
      res.summary.ball_only_length += bp.length();
      res.summary.ball_only_cc_length += bp.cc_length();
    }
  res.summary.seconds_ball_only += since(t_phase);
  const std::vector<Intervals> cut =
      adaptive ? cut_ranges(c.domain, d, curves, ob.front(), ob.back()) : bo_cut;
  sp.cut = cut;
  for (std::size_t ci = 0; ci < curves.size(); ++ci) {
    const IsoPiece& ip = curves[ci];
    t_phase = Clock::now();
    std::vector<ToolPiece> pieces;
    for (const ParamInterval& r : cut[ci])
      for (const ToolPiece& tp :
           split_piece(c, d, ip.iso, r.lo, r.hi, res.summary.undecided_pieces))
        pieces.push_back(tp);
    res.summary.seconds_split += since(t_phase);
    t_phase = Clock::now();
    std::vector<ToolPiece> final_pieces;
    for (ToolPiece tp : pieces) {
      if (o_.strategy == MillStrategy::BallOnly) tp.tool = ToolKind::Ball;
      if (tp.tool != ToolKind::Flat) {
        final_pieces.push_back(tp);
        continue;
      }
      trim_near_parabolic(c, d, ip.iso, tp, file, res, final_pieces);
    }
    res.summary.seconds_trimming += since(t_phase);
    t_phase = Clock::now();
    std::vector<Pass> flat_here, ball_here;
    sample_pieces(c, d, ip.iso, merge_pieces(final_pieces), file, res, flat_here, ball_here);
    // Zig-zag: every other iso value runs backwards.
    if (ci % 2 == 1) {
      for (auto* group : {&flat_here, &ball_here}) {
        std::reverse(group->begin(), group->end());
        for (Pass& p : *group) {
          std::reverse(p.uv.begin(), p.uv.end());
          std::reverse(p.cc.begin(), p.cc.end());
          std::reverse(p.cl.begin(), p.cl.end());
          std::swap(p.t0, p.t1);
        }
      }
    }
    res.summary.seconds_sampling += since(t_phase);
    for (Pass& p : flat_here) out.flat_passes.push_back(std::move(p));
    for (Pass& p : ball_here) out.ball_passes.push_back(std::move(p));
  }
  return out;
}

void Planner::trim_near_parabolic(SurfaceContext& c, Direction d, double iso, const ToolPiece& tp,
                                  int file, MillResult& res, std::vector<ToolPiece>& out) const {
  // Local-gouge trimming: symbolic and AABB, cross-checked; the union moves to ball.
  ++res.gouge.flat_pieces_checked;
  Intervals near;
  if (!segments_.empty()) {
    Intervals sym;
    for (int j = c.sb.span_of(d, tp.lo); j < c.sb.spans(d); ++j) {
      const std::vector<double>& rb = c.sb.breaks(d);
      const double g0 = rb[static_cast<std::size_t>(j)], g1 = rb[static_cast<std::size_t>(j + 1)];
      if (g0 >= tp.hi) break;
      const double a = std::max(tp.lo, g0), b = std::min(tp.hi, g1);
      if (!(b > a)) continue;
      ProximityOptions po;
      po.resolution = o_.trim_resolution;
      const ProximityResult pr =
          near_intervals(c.sb.iso_span(d, iso, j), g0, g1, a, b, segments_, r_gouge_, po);
      res.gouge.symbolic_unresolved += pr.unresolved;
      for (const ParamInterval& x : pr.near) push_merged(sym, x.lo, x.hi);
    }
    const Intervals ab = aabb_near(c, d, iso, tp.lo, tp.hi, *tree_);
    for (const ParamInterval& x : sym) res.gouge.symbolic.push_back({file, d, iso, x.lo, x.hi});
    for (const ParamInterval& x : ab) res.gouge.aabb.push_back({file, d, iso, x.lo, x.hi});
    // Cross-check: match intervals by overlap.
    std::vector<bool> used(ab.size(), false);
    for (const ParamInterval& x : sym) {
      bool found = false;
      for (std::size_t k = 0; k < ab.size(); ++k)
        if (ab[k].hi >= x.lo && ab[k].lo <= x.hi) {
          found = true;
          used[k] = true;
          const double diff = std::max(std::abs(ab[k].lo - x.lo), std::abs(ab[k].hi - x.hi));
          res.cross_check.max_boundary_difference =
              std::max(res.cross_check.max_boundary_difference, diff);
          ++res.cross_check.matched;
        }
      if (!found) ++res.cross_check.symbolic_only;
    }
    for (bool u : used) res.cross_check.aabb_only += !u;
    Intervals all = sym;
    all.insert(all.end(), ab.begin(), ab.end());
    std::sort(all.begin(), all.end(), [](auto& x, auto& y) { return x.lo < y.lo; });
    for (const ParamInterval& x : all) push_merged(near, x.lo, x.hi);
  }
  if (strict_tree_) {
    const Intervals st = aabb_near(c, d, iso, tp.lo, tp.hi, *strict_tree_);
    for (const ParamInterval& x : st) res.gouge.strict.push_back({file, d, iso, x.lo, x.hi});
    Intervals all = near;
    all.insert(all.end(), st.begin(), st.end());
    std::sort(all.begin(), all.end(), [](auto& x, auto& y) { return x.lo < y.lo; });
    near.clear();
    for (const ParamInterval& x : all) push_merged(near, x.lo, x.hi);
  }
  double at = tp.lo;
  for (const ParamInterval& x : near) {
    const double a = std::max(tp.lo, x.lo), b = std::min(tp.hi, x.hi);
    if (!(b > a)) continue;
    if (a > at) out.push_back({at, a, tp.tool, tp.reason});
    out.push_back({a, b, ToolKind::Ball, PassReason::NearParabolic});
    at = b;
  }
  if (tp.hi > at) out.push_back({at, tp.hi, tp.tool, tp.reason});
}

std::vector<ToolPiece> Planner::merge_pieces(const std::vector<ToolPiece>& pieces) {
  std::vector<ToolPiece> merged;
  for (const ToolPiece& tp : pieces) {
    if (!merged.empty() && merged.back().tool == tp.tool && merged.back().reason == tp.reason &&
        merged.back().hi == tp.lo)
      merged.back().hi = tp.hi;
    else
      merged.push_back(tp);
  }
  return merged;
}

void Planner::sample_pieces(SurfaceContext& c, Direction d, double iso,
                            const std::vector<ToolPiece>& pieces, int file, MillResult& res,
                            std::vector<Pass>& flat_here, std::vector<Pass>& ball_here) const {
  for (const ToolPiece& tp : pieces) {
    Pass pass = sample(c, d, iso, tp, file);
    double cc_length = 0;
    for (std::size_t k = 1; k < pass.cc.size(); ++k)
      cc_length += (pass.cc[k] - pass.cc[k - 1]).norm();
    if (cc_length <= 1e-12 * diag_) {
      ++res.summary.collapsed_pieces;
      Pass point = sample_collapsed(c, d, iso, tp, file, pass);
      (point.tool == ToolKind::Flat ? flat_here : ball_here).push_back(std::move(point));
      continue;
    }
    if (tp.tool == ToolKind::Flat) {
      flat_here.push_back(std::move(pass));
      continue;
    }
    if (o_.ball_axis == BallAxis::Z) {
      split_by_reach(c, d, iso, tp, pass, res, ball_here);
      continue;
    }
    ball_here.push_back(std::move(pass));
  }
}

Pass Planner::sample_collapsed(SurfaceContext& c, Direction d, double iso, const ToolPiece& tp,
                               int file, const Pass& pass) const {
  // A collapsed iso curve (a pole, an apex) is one point, but it must be cut: the next
  // curve may be a step-over away. Its label is the limit from inside the surface (n = 0
  // on the point itself): classify a point just off it.
  const std::vector<double>& ob = c.sb.breaks(opposite(d));
  const double inward = iso + (0.5 * (ob.front() + ob.back()) - iso) * 1e-6;
  long ignored = 0;
  const std::vector<ToolPiece> near_pole = split_piece(c, d, inward, tp.lo, tp.hi, ignored);
  ToolPiece keep = tp;
  if (near_pole.size() == 1 && o_.strategy != MillStrategy::BallOnly) {
    keep.tool = near_pole.front().tool;
    keep.reason = near_pole.front().reason;
  }
  if (keep.tool == ToolKind::Flat && tree_ && tree_->closer_than(pass.cc.front(), r_gouge_))
    keep = {tp.lo, tp.hi, ToolKind::Ball, PassReason::NearParabolic};
  Pass point = sample(c, d, iso, keep, file);
  point.uv.resize(1), point.cc.resize(1), point.cl.resize(1);
  return point;
}

void Planner::split_by_reach(SurfaceContext& c, Direction d, double iso, const ToolPiece& tp,
                             const Pass& pass, MillResult& res,
                             std::vector<Pass>& ball_here) const {
  // 3-axis: the ball reaches a point only where the normal points up.
  Pass cur = pass;
  cur.uv.clear(), cur.cc.clear(), cur.cl.clear();
  bool up_prev = true;
  auto flush = [&](bool up) {
    if (cur.cl.size() >= 2 || (!up && !cur.cc.empty())) {
      if (up) {
        cur.t0 = d == Direction::U ? cur.uv.front().x() : cur.uv.front().y();
        cur.t1 = d == Direction::U ? cur.uv.back().x() : cur.uv.back().y();
        ball_here.push_back(cur);
      } else {
        Pass u = cur;
        u.reason = PassReason::Unreachable;
        u.cl.clear();
        res.unreachable.push_back(u);
      }
    }
    cur.uv.clear(), cur.cc.clear(), cur.cl.clear();
  };
  for (std::size_t k = 0; k < pass.cc.size(); ++k) {
    const Vec2 q = pass.uv[k];
    const double t = d == Direction::U ? q.x() : q.y();
    const bool up = unit_normal(c, d, iso, t, tp.lo, tp.hi).z() > 1e-9;
    if (k > 0 && up != up_prev) flush(up_prev);
    cur.uv.push_back(pass.uv[k]);
    cur.cc.push_back(pass.cc[k]);
    cur.cl.push_back(pass.cl[k]);
    up_prev = up;
  }
  flush(up_prev);
}

void Planner::check_interference(std::vector<SurfacePlan>& plans, MillResult& res,
                                 std::vector<Pass>& flat_passes,
                                 std::vector<Pass>& ball_passes) const {
  // Global interference: flat positions that meet the model go to the ball end, ball
  // axes tilt, positions with no clear axis are reported and not emitted.
  InterferenceOptions io;
  io.tolerance = interference_tolerance();
  io.tool_length = o_.tool_length;
  io.max_tilt = o_.max_tilt;
  check_budget(io, flat_passes, ball_passes);
  const auto t_check = Clock::now();
  const InterferenceChecker checker(obstacles_, io);
  // Surface points for positions moved across their iso curve (file index -> model).
  std::map<int, std::size_t> model_of;
  std::vector<TrimmedDomain> domains;
  domains.reserve(model_.surfaces.size());
  for (std::size_t si = 0; si < model_.surfaces.size(); ++si) {
    model_of[static_cast<int>(index_.empty() ? si : index_[si])] = si;
    domains.emplace_back(model_.surfaces[si]);
  }
  const SurfacePointFn evaluate = [&](int file,
                                      const Vec2& q) -> std::optional<std::pair<Vec3, Vec3>> {
    const auto it = model_of.find(file);
    if (it == model_of.end()) return std::nullopt;
    const ModelSurface& ms = model_.surfaces[it->second];
    if (!ms.surface.contains(q.x(), q.y())) return std::nullopt;
    if (!ms.trims.empty() && !domains[it->second].contains(q)) return std::nullopt;
    const SurfaceDerivatives der = ms.surface.derivatives(q.x(), q.y());
    const Vec3 n = der.normal();
    const double l = n.norm();
    if (!(l > 0) || !std::isfinite(l)) return std::nullopt;
    const bool flip = ms.flip_normal != o_.flip_normals;
    return std::make_pair(der.s, Vec3((flip ? -n : n) / l));
  };
  // Flat and ball passes together: a pass's neighbours may belong to either group.
  std::vector<Pass> all = std::move(flat_passes);
  for (Pass& p : ball_passes) all.push_back(std::move(p));
  flat_passes.clear(), ball_passes.clear();
  // What the check's intermediate passes take as a pass's neighbours (every iso value
  // of its surface and direction), and the planned flat ranges per curve.
  std::map<std::pair<int, Direction>, std::vector<double>> family;
  std::map<std::pair<int, double>, Intervals> flat_ranges;
  for (const Pass& p : all) {
    family[{p.surface, p.direction}].push_back(p.iso);
    if (p.tool == ToolKind::Flat)
      flat_ranges[{p.surface, p.iso}].push_back({std::min(p.t0, p.t1), std::max(p.t0, p.t1)});
  }
  for (auto& [key, w] : family) {
    std::sort(w.begin(), w.end());
    w.erase(std::unique(w.begin(), w.end()), w.end());
  }
  const double s_ball = ball_stepover(rho_, h_cusp_, 1 / rho_);
  InterferenceResult ir =
      resolve_interference(std::move(all), res.toolpath.flat, res.toolpath.ball, checker, evaluate,
                           // Conservative for surfaces bending away by up to 1 / rho.
                           s_ball, o_.progress);
  std::vector<Pass> extra =
      strip_completion_passes(plans, ir, family, flat_ranges, model_of, s_ball);
  if (!extra.empty()) {
    const long added = static_cast<long>(extra.size());
    InterferenceResult ex = resolve_interference(std::move(extra), res.toolpath.flat,
                                                 res.toolpath.ball, checker, evaluate, s_ball);
    for (Pass& p : ex.passes) ir.passes.push_back(std::move(p));
    for (Pass& p : ex.inaccessible) ir.inaccessible.push_back(std::move(p));
    ir.report.positions_checked += ex.report.positions_checked;
    ir.report.tilted += ex.report.tilted;
    ir.report.inaccessible += ex.report.inaccessible;
    ir.report.shifted += ex.report.shifted;
    ir.report.intermediate_passes += added;
    ir.report.max_tilt_used = std::max(ir.report.max_tilt_used, ex.report.max_tilt_used);
  }
  std::vector<Pass> converted;
  for (Pass& p : ir.passes) {
    if (p.tool == ToolKind::Flat)
      flat_passes.push_back(std::move(p));
    else if (p.reason == PassReason::Interference)
      converted.push_back(std::move(p));
    else
      ball_passes.push_back(std::move(p));
  }
  for (Pass& p : converted) ball_passes.push_back(std::move(p));
  for (Pass& p : ir.inaccessible) res.unreachable.push_back(std::move(p));
  res.interference = ir.report;
  res.interference.tool_length = o_.tool_length;
  res.interference.seconds = since(t_check);
}

std::vector<Pass> Planner::strip_completion_passes(
    std::vector<SurfacePlan>& plans, const InterferenceResult& ir,
    const std::map<std::pair<int, Direction>, std::vector<double>>& family,
    const std::map<std::pair<int, double>, Intervals>& flat_ranges,
    const std::map<int, std::size_t>& model_of, double s_ball) const {
  // The check adds ball passes across the strips of flat positions it hands to the
  // ball end, up to the next iso value of the surface. Elber-Cohen curves run only
  // where they are needed: the next iso value may belong to a curve that does not run
  // here, and the strip's real neighbour lies beyond it (its far half uncut). Such
  // strips get the missing ball passes here, at the ball's step-over across the
  // planned strip up to its middle, and go through the check as ball passes.
  // (--ball-axis z: not added; the check's own intermediate passes are 5-axis too.)
  std::vector<Pass> extra;
  for (const std::vector<Pass>* group : {&ir.passes, &ir.inaccessible})
    for (const Pass& q : *group) {
      if (o_.ball_axis != BallAxis::Normal) break;
      if (q.tool != ToolKind::Ball || q.uv.empty()) continue;
      const auto mit = model_of.find(q.surface);
      if (mit == model_of.end()) continue;
      SurfacePlan& sp = plans[mit->second];
      if (q.direction != sp.d) continue;
      const auto fr = flat_ranges.find({q.surface, q.iso});
      if (fr == flat_ranges.end()) continue;
      const auto cit = std::lower_bound(sp.curves.begin(), sp.curves.end(), q.iso,
                                        [](const IsoPiece& a, double x) { return a.iso < x; });
      if (cit == sp.curves.end() || cit->iso != q.iso) continue;
      const std::size_t k = static_cast<std::size_t>(cit - sp.curves.begin());
      const auto fam_it = family.find({q.surface, q.direction});
      static const std::vector<double> kNone;
      const std::vector<double>& w = fam_it == family.end() ? kNone : fam_it->second;
      const std::size_t pos =
          static_cast<std::size_t>(std::lower_bound(w.begin(), w.end(), q.iso) - w.begin());
      SurfaceContext& c = *sp.c;
      const Direction d = sp.d;
      auto running = [&](const Vec2& x) { return d == Direction::U ? x.x() : x.y(); };
      auto inside = [](const Intervals& v, double t) {
        for (const ParamInterval& x : v)
          if (x.lo <= t && t <= x.hi) return true;
        return false;
      };
      for (int side : {-1, 1}) {
        const double fam =
            side < 0 ? (pos > 0 ? w[pos - 1] : NAN) : (pos + 1 < w.size() ? w[pos + 1] : NAN);
        // Per sample: the strip's real neighbour on this side (NaN: none, or the one
        // the check used); runs of samples with one neighbour.
        std::vector<double> nb(q.uv.size(), NAN);
        for (std::size_t i = 0; i < q.uv.size(); ++i) {
          const double t = running(q.uv[i]);
          if (!inside(fr->second, t)) continue;
          for (std::size_t m = k;;) {
            if (side < 0 ? m == 0 : m + 1 >= sp.curves.size()) break;
            m = side < 0 ? m - 1 : m + 1;
            if (inside(sp.cut[m], t)) {
              if (sp.curves[m].iso != fam) nb[i] = sp.curves[m].iso;
              break;
            }
          }
        }
        for (std::size_t i = 0; i < nb.size();) {
          if (std::isnan(nb[i])) {
            ++i;
            continue;
          }
          std::size_t e = i;
          while (e + 1 < nb.size() && nb[e + 1] == nb[i]) ++e;
          const double other = nb[i];
          // The run widened to the samples on either side (the strip's change of
          // neighbour lies between two samples).
          const double ta = running(q.uv[i > 0 ? i - 1 : i]);
          const double tb = running(q.uv[e + 1 < nb.size() ? e + 1 : e]);
          double width = 0;
          for (std::size_t m = i; m <= e; ++m) {
            const double t = running(q.uv[m]);
            const Vec2 a = uv(d, q.iso, t), b = uv(d, other, t);
            width = std::max(
                width,
                (c.surface->evaluate(a.x(), a.y()) - c.surface->evaluate(b.x(), b.y())).norm());
          }
          const int parts = static_cast<int>(std::ceil(width / s_ball));
          for (int m = 1; m <= (parts + 1) / 2 && m < parts; ++m) {
            const double iso = q.iso + (other - q.iso) * m / parts;
            const ToolPiece tp{std::min(ta, tb), std::max(ta, tb), ToolKind::Ball,
                               PassReason::Interference};
            if (!(tp.hi > tp.lo)) continue;
            extra.push_back(sample(c, d, iso, tp, q.surface));
          }
          i = e + 1;
        }
      }
    }
  return extra;
}

void Planner::check_budget(const InterferenceOptions& io, const std::vector<Pass>& flat_passes,
                           const std::vector<Pass>& ball_passes) const {
  if (!(o_.max_check_positions > 0)) return;
  // The positions resolve_interference() will test, before it starts (the sub-
  // position spacing of the smaller tool; bisections and axis searches come on top).
  const double spacing = position_spacing(io.tolerance);
  double n = 0;
  for (const std::vector<Pass>* group : {&flat_passes, &ball_passes})
    for (const Pass& p : *group) n += static_cast<double>(p.cl.size()) + p.length() / spacing;
  if (n > static_cast<double>(o_.max_check_positions)) {
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "the interference check would test about %.3g tool positions (limit %ld): "
                  "a larger scallop or tool, fewer faces, or no interference check makes "
                  "it smaller",
                  n, o_.max_check_positions);
    throw ToolpathLimitError(ToolpathLimitError::Bound::CheckPositions, msg);
  }
}

void Planner::summarise(MillResult& res, std::vector<Pass> flat_passes,
                        std::vector<Pass> ball_passes) const {
  for (const Pass& p : flat_passes) {
    res.summary.flat_length += p.length();
    res.summary.cc_length += p.cc_length();
    ++res.summary.flat_passes;
  }
  for (const Pass& p : ball_passes) {
    res.summary.ball_length += p.length();
    res.summary.cc_length += p.cc_length();
    ++res.summary.ball_passes;
  }
  res.summary.unreachable_passes = static_cast<long>(res.unreachable.size());
  for (const Pass& p : res.unreachable) res.summary.unreachable_cc_length += p.cc_length();
  res.toolpath.passes = std::move(flat_passes);
  for (Pass& p : ball_passes) res.toolpath.passes.push_back(std::move(p));
  for (const Pass& p : res.toolpath.passes)
    if (p.reason == PassReason::NearParabolic) res.gouge.length_moved += p.length();
  res.summary.flat_time = res.summary.flat_length / o_.feed_flat;
  res.summary.ball_time = res.summary.ball_length / o_.feed_ball;
  res.summary.ball_only_time = res.summary.ball_only_length / o_.feed_ball;
  res.cross_check.agree = res.cross_check.symbolic_only == 0 && res.cross_check.aabb_only == 0 &&
                          res.cross_check.max_boundary_difference <= res.cross_check.tolerance;
  res.summary.sampled_curvature_boxes = sampled_boxes_;
}

void SurfaceContextDeleter::operator()(SurfaceContext* c) const {
  delete c;
}

SurfaceContextPtr Planner::context(std::size_t si) const {
  return SurfaceContextPtr(new SurfaceContext(model_.surfaces.at(si), o_.flip_normals));
}

}  // namespace detail

void check_mill_options(const MillOptions& o) {
  auto refuse = [](const std::string& what, double value) {
    throw ArgumentError("mill options: " + what + " (it is " + format_double(value) + ")");
  };
  if (!(o.tool_radius > 0) || !std::isfinite(o.tool_radius))
    refuse("the tool radius must be a finite number > 0", o.tool_radius);
  const double rho = o.ball_radius > 0 ? o.ball_radius : o.tool_radius;
  if (!std::isfinite(rho)) refuse("the ball radius must be finite", rho);
  if (!(o.scallop > 0) || !(o.scallop < rho))
    refuse("the scallop height must be > 0 and smaller than the ball radius " + format_double(rho),
           o.scallop);
  if (o.direction != DirectionChoice::U && o.direction != DirectionChoice::V &&
      o.direction != DirectionChoice::Auto)
    refuse("the direction must be u, v or auto", static_cast<double>(o.direction));
  if (!(o.flat_stepover_cap > 0 && o.flat_stepover_cap <= 1))
    refuse("flat_stepover_cap must be in (0, 1]", o.flat_stepover_cap);
  if (!(o.min_iso_gap > 0 && o.min_iso_gap < 0.5))
    refuse("min_iso_gap must be in (0, 0.5)", o.min_iso_gap);
  if (!(o.min_subrange > 0 && o.min_subrange < 1))
    refuse("min_subrange must be in (0, 1)", o.min_subrange);
  if (!(o.feed_flat > 0)) refuse("the flat end's feed must be > 0", o.feed_flat);
  if (!(o.feed_ball > 0)) refuse("the ball end's feed must be > 0", o.feed_ball);
  if (o.max_check_positions < 0)
    refuse("max_check_positions must be >= 0", static_cast<double>(o.max_check_positions));
  if (o.max_cl_points < 0)
    refuse("max_cl_points must be >= 0", static_cast<double>(o.max_cl_points));
  const double chordal = o.chordal > 0 ? o.chordal : 0.1 * o.scallop;
  if (!(chordal < o.scallop))
    refuse(
        "the chordal tolerance must be smaller than the scallop height " + format_double(o.scallop),
        chordal);
}

MillResult plan_toolpath(const Model& model, const MillOptions& options,
                         const std::vector<std::size_t>& file_index, const Model* obstacles) {
  return detail::Planner(model, options, file_index, obstacles).run();
}

}  // namespace regionmill
