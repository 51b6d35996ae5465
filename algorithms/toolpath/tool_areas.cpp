#include <regionmill/toolpath/tool_areas.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <regionmill/gouge/gouge_classifier.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/parallel_for.h>
#include <regionmill/kernel/parameter_interval.h>
#include <regionmill/kernel/trimmed_domain.h>

namespace regionmill {

ToolAreaTotals& ToolAreaTotals::operator+=(const ToolAreaTotals& o) {
  total += o.total;
  flat += o.flat;
  ball += o.ball;
  unreachable += o.unreachable;
  unassigned += o.unassigned;
  convex += o.convex;
  convex_certified += o.convex_certified;
  convex_near_parabolic += o.convex_near_parabolic;
  eligible_ball += o.eligible_ball;
  eligible_unreachable += o.eligible_unreachable;
  return *this;
}

namespace {

enum class Cut { Flat, Ball, Unreachable };

/// One piece of an iso curve: where it runs and what cuts it.
struct PassPiece {
  double iso = 0, lo = 0, hi = 0;
  Cut cut = Cut::Ball;
};

/// The passes of one surface sorted by iso value; nearest() answers which piece serves a
/// point of the domain.
class PieceIndex {
 public:
  explicit PieceIndex(std::vector<PassPiece> p) : p_(std::move(p)) {
    std::sort(p_.begin(), p_.end(),
              [](const PassPiece& a, const PassPiece& b) { return a.iso < b.iso; });
  }
  /// The piece whose running range contains t and whose iso value is nearest to w;
  /// nullptr when no piece within `scan` entries on either side contains t.
  const PassPiece* nearest(double w, double t) const {
    const auto at = std::lower_bound(p_.begin(), p_.end(), w,
                                     [](const PassPiece& a, double x) { return a.iso < x; });
    const std::ptrdiff_t mid = at - p_.begin(), n = static_cast<std::ptrdiff_t>(p_.size());
    const PassPiece* best = nullptr;
    double best_d = std::numeric_limits<double>::infinity();
    // Below and above w, each until a piece contains t (pieces farther away cannot be
    // nearer) or the scan bound is reached.
    for (std::ptrdiff_t i = mid - 1, k = 0; i >= 0 && k < kScan; --i, ++k) {
      const PassPiece& q = p_[static_cast<std::size_t>(i)];
      if (w - q.iso >= best_d) break;
      if (q.lo <= t && t <= q.hi) {
        best = &q, best_d = w - q.iso;
        break;
      }
    }
    for (std::ptrdiff_t i = mid, k = 0; i < n && k < kScan; ++i, ++k) {
      const PassPiece& q = p_[static_cast<std::size_t>(i)];
      if (q.iso - w >= best_d) break;
      if (q.lo <= t && t <= q.hi) {
        best = &q;
        break;
      }
    }
    return best;
  }

 private:
  static constexpr std::ptrdiff_t kScan = 512;
  std::vector<PassPiece> p_;
};

/// The region map's pieces of one surface, bucketed on a grid over its domain: label()
/// finds the piece that contains a point.
class LabelIndex {
 public:
  LabelIndex(const std::vector<const RegionPiece*>& pieces, double u0, double u1, double v0,
             double v1)
      : u0_(u0), v0_(v0), du_((u1 - u0) / kGrid), dv_((v1 - v0) / kGrid), grid_(kGrid * kGrid) {
    for (const RegionPiece* p : pieces) {
      if (p->uv.size() < 3) continue;
      double a0 = p->uv[0].x(), a1 = a0, b0 = p->uv[0].y(), b1 = b0;
      for (const Vec2& q : p->uv) {
        a0 = std::min(a0, q.x()), a1 = std::max(a1, q.x());
        b0 = std::min(b0, q.y()), b1 = std::max(b1, q.y());
      }
      const int i0 = cell(a0, u0_, du_), i1 = cell(a1, u0_, du_);
      const int j0 = cell(b0, v0_, dv_), j1 = cell(b1, v0_, dv_);
      for (int i = i0; i <= i1; ++i)
        for (int j = j0; j <= j1; ++j) grid_[static_cast<std::size_t>(i * kGrid + j)].push_back(p);
    }
  }
  /// The label of the piece containing (u, v); Undecided when none does.
  RegionLabel label(double u, double v) const {
    for (const RegionPiece* p :
         grid_[static_cast<std::size_t>(cell(u, u0_, du_) * kGrid + cell(v, v0_, dv_))])
      if (contains(*p, u, v)) return p->label;
    return RegionLabel::Undecided;
  }

 private:
  static constexpr int kGrid = 64;
  static int cell(double x, double x0, double dx) {
    if (!(dx > 0)) return 0;
    return std::clamp(static_cast<int>(std::floor((x - x0) / dx)), 0, kGrid - 1);
  }
  /// The polygon is convex and counter-clockwise: (u, v) is on the left of every edge.
  static bool contains(const RegionPiece& p, double u, double v) {
    const std::size_t n = p.uv.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2& a = p.uv[k];
      const Vec2& b = p.uv[(k + 1) % n];
      if ((b.x() - a.x()) * (v - a.y()) - (b.y() - a.y()) * (u - a.x()) < 0) return false;
    }
    return true;
  }
  double u0_, v0_, du_, dv_;
  std::vector<std::vector<const RegionPiece*>> grid_;
};

/// Length of the iso line of `s` (direction d at iso) over [lo, hi] in 16 chords.
double iso_length(const NurbsSurface& s, Direction d, double iso, double lo, double hi) {
  double len = 0;
  Vec3 prev = d == Direction::U ? s.evaluate(lo, iso) : s.evaluate(iso, lo);
  for (int k = 1; k <= 16; ++k) {
    const double t = lerp_in(lo, hi, k / 16.0);
    const Vec3 p = d == Direction::U ? s.evaluate(t, iso) : s.evaluate(iso, t);
    len += (p - prev).norm();
    prev = p;
  }
  return len;
}

ToolAreaTotals measure_surface(const ModelSurface& ms, Direction d, const PieceIndex& passes,
                               const LabelIndex& labels, const GougeClassifier* parabolic, double r,
                               long target, long& samples) {
  const NurbsSurface& s = ms.surface;
  const TrimmedDomain domain(ms);
  const double u0 = s.knots_u().front(), u1 = s.knots_u().back();
  const double v0 = s.knots_v().front(), v1 = s.knots_v().back();
  // Grid aspect from the lengths of the middle iso lines, so that cells are about square.
  const double lu = std::max(iso_length(s, Direction::U, 0.5 * (v0 + v1), u0, u1), 1e-300);
  const double lv = std::max(iso_length(s, Direction::V, 0.5 * (u0 + u1), v0, v1), 1e-300);
  const double t = static_cast<double>(std::max<long>(target, 64));
  const int nu = std::clamp(static_cast<int>(std::ceil(std::sqrt(t * lu / lv))), 8, 4096);
  const int nv = std::clamp(static_cast<int>(std::ceil(t / nu)), 8, 4096);
  const double du = (u1 - u0) / nu, dv = (v1 - v0) / nv;
  ToolAreaTotals a;
  for (int j = 0; j < nv; ++j) {
    const double v = v0 + (j + 0.5) * dv;
    const auto inside = domain.clip_iso_line(Direction::U, v, u0, u1);
    std::size_t seg = 0;
    for (int i = 0; i < nu; ++i) {
      const double u = u0 + (i + 0.5) * du;
      while (seg < inside.size() && inside[seg].second < u) ++seg;
      if (seg == inside.size()) break;
      if (u < inside[seg].first) continue;
      const SurfaceDerivatives sd = s.derivatives(u, v);
      const double w = sd.normal().norm() * du * dv;
      if (!std::isfinite(w)) continue;
      ++samples;
      a.total += w;
      const double run = d == Direction::U ? u : v, iso = d == Direction::U ? v : u;
      const PassPiece* p = passes.nearest(iso, run);
      (p == nullptr          ? a.unassigned
       : p->cut == Cut::Flat ? a.flat
       : p->cut == Cut::Ball ? a.ball
                             : a.unreachable) += w;
      if (labels.label(u, v) == RegionLabel::Convex) {
        a.convex += w;
        if (parabolic && parabolic->closer_than(sd.s, r))
          a.convex_near_parabolic += w;
        else if (p && p->cut == Cut::Ball)
          a.eligible_ball += w;
        else if (p && p->cut == Cut::Unreachable)
          a.eligible_unreachable += w;
      }
    }
  }
  return a;
}

}  // namespace

ToolAreas measure_tool_areas(const Model& model, const std::vector<std::size_t>& file_index,
                             const std::vector<Direction>& directions,
                             const std::vector<Pass>& passes, const std::vector<Pass>& unreachable,
                             const RegionMap& regions, const GougeClassifier* parabolic, double r,
                             const ToolAreaOptions& options) {
  const std::size_t n = model.surfaces.size();
  if (directions.size() != n) throw ArgumentError("measure_tool_areas: one direction per surface");
  if (!file_index.empty() && file_index.size() != n)
    throw ArgumentError("measure_tool_areas: one file index per surface");
  auto file_of = [&](std::size_t si) {
    return static_cast<int>(file_index.empty() ? si : file_index[si]);
  };
  std::vector<std::size_t> model_of_file;
  for (std::size_t si = 0; si < n; ++si) {
    const auto f = static_cast<std::size_t>(file_of(si));
    if (f >= model_of_file.size()) model_of_file.resize(f + 1, n);
    model_of_file[f] = si;
  }
  std::vector<std::vector<PassPiece>> pieces(n);
  auto add = [&](const Pass& p, Cut cut) {
    const auto f = static_cast<std::size_t>(p.surface);
    if (p.surface < 0 || f >= model_of_file.size() || model_of_file[f] == n) return;
    pieces[model_of_file[f]].push_back({p.iso, std::min(p.t0, p.t1), std::max(p.t0, p.t1), cut});
  };
  for (const Pass& p : passes) add(p, p.tool == ToolKind::Flat ? Cut::Flat : Cut::Ball);
  for (const Pass& p : unreachable) add(p, Cut::Unreachable);
  std::vector<std::vector<const RegionPiece*>> by_surface(n);
  for (const RegionPiece& p : regions.pieces)
    if (p.surface >= 0 && static_cast<std::size_t>(p.surface) < n)
      by_surface[static_cast<std::size_t>(p.surface)].push_back(&p);
  double area = 0;
  for (std::size_t si = 0; si < n && si < regions.per_surface.size(); ++si)
    area += regions.per_surface[si].total();

  ToolAreas out;
  out.surfaces.resize(n);
  std::vector<long> samples(n, 0);
  parallel_for(n, options.threads, [&](unsigned, std::size_t si) {
    const ModelSurface& ms = model.surfaces[si];
    const NurbsSurface& s = ms.surface;
    const double share = area > 0 && si < regions.per_surface.size()
                             ? regions.per_surface[si].total() / area
                             : 1.0 / static_cast<double>(n);
    const long target =
        std::max<long>(64, std::lround(share * static_cast<double>(options.target_samples)));
    const LabelIndex labels(by_surface[si], s.knots_u().front(), s.knots_u().back(),
                            s.knots_v().front(), s.knots_v().back());
    out.surfaces[si].surface = file_of(si);
    out.surfaces[si].areas = measure_surface(ms, directions[si], PieceIndex(std::move(pieces[si])),
                                             labels, parabolic, r, target, samples[si]);
    if (si < regions.per_surface.size())
      out.surfaces[si].areas.convex_certified = regions.per_surface[si].convex;
  });
  for (std::size_t si = 0; si < n; ++si) {
    out.totals += out.surfaces[si].areas;
    out.samples += samples[si];
  }
  return out;
}

}  // namespace regionmill
