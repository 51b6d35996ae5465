#include <regionmill/classification/point_classifier.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <regionmill/classification/point_curvature.h>
#include <regionmill/kernel/nurbs_error.h>

namespace regionmill {

namespace {

/// Signs that one stage proved, or nothing.
struct Decision {
  bool degenerate;
  Sign kappa;
  Sign L;  ///< meaningful when kappa is Positive
};

/// Tri-state sign of one value in the stage's number type.
template <class T>
std::optional<Sign> proven_sign(const T& x) {
  if (certainly_positive(x)) return Sign::Positive;
  if (certainly_negative(x)) return Sign::Negative;
  if (exactly_zero(x)) return Sign::Zero;
  return std::nullopt;
}
// The static filter's bound computed once (the hot path).
template <>
std::optional<Sign> proven_sign(const Bounded& x) {
  const double b = x.error_bound();
  if (x.value() > b) return Sign::Positive;
  if (x.value() < -b) return Sign::Negative;
  if (x.magnitude() == 0) return Sign::Zero;
  return std::nullopt;
}

template <class T>
std::optional<Decision> decide(const PointNumerators<T>& pn) {
  bool all_zero = true;
  bool some_nonzero = false;
  for (const T& c : pn.n) {
    const std::optional<Sign> s = proven_sign(c);
    if (!s) {
      all_zero = false;
    } else if (*s != Sign::Zero) {
      some_nonzero = true;
      all_zero = false;
    }
  }
  if (all_zero) return Decision{true, Sign::Zero, Sign::Zero};
  if (!some_nonzero) return std::nullopt;
  const std::optional<Sign> k = proven_sign(pn.kappa);
  if (!k) return std::nullopt;
  if (*k != Sign::Positive) return Decision{false, *k, Sign::Zero};
  const std::optional<Sign> l = proven_sign(pn.L);
  if (!l || *l == Sign::Zero) return std::nullopt;  // L' != 0 when K > 0; a zero here is not proven
  return Decision{false, *k, *l};
}

std::vector<int> span_map(const KnotVector& kv) {
  std::vector<int> m(static_cast<std::size_t>(kv.size()), -1);
  int k = 0;
  for (int s = kv.degree(); s < kv.count(); ++s)
    if (kv[s] < kv[s + 1]) m[static_cast<std::size_t>(s)] = k++;
  return m;
}

double informational_k(const PointNumerators<double>& pn) {
  const double k = gaussian_curvature(pn);
  return std::isfinite(k) ? k : std::numeric_limits<double>::quiet_NaN();
}

PointNumerators<double> values_of(const PointNumerators<Bounded>& b) {
  PointNumerators<double> d;
  for (int c = 0; c < 3; ++c) d.n[c] = b.n[c].value();
  d.L = b.L.value();
  d.M = b.M.value();
  d.N = b.N.value();
  d.kappa = b.kappa.value();
  d.w = b.w.value();
  return d;
}

}  // namespace

PointClassifier::PointClassifier(const NurbsSurface& surface, bool flip_normal,
                                 const PointClassifierOptions& options)
    : PointClassifier(std::make_shared<const NurbsSurface>(surface), flip_normal, options) {}

PointClassifier::PointClassifier(std::shared_ptr<const NurbsSurface> surface, bool flip_normal,
                                 const PointClassifierOptions& options)
    : surface_(std::move(surface)),
      flip_(flip_normal),
      options_(options),
      span_to_patch_u_(span_map(surface_->knots_u())),
      span_to_patch_v_(span_map(surface_->knots_v())),
      shapes_(static_cast<std::size_t>(surface_->patch_count())),
      trees_(static_cast<std::size_t>(surface_->patch_count())),
      queries_(static_cast<std::size_t>(surface_->patch_count()), 0),
      exact_seen_(static_cast<std::size_t>(surface_->patch_count()), false),
      spans_v_(surface_->knots_v().span_count()) {
  if (options_.tree_depth < 0 || options_.tree_depth > 30)
    throw ArgumentError("PointClassifierOptions::tree_depth must be in [0, 30]");
}

PointClassifier::~PointClassifier() = default;
PointClassifier::PointClassifier(PointClassifier&&) noexcept = default;
PointClassifier& PointClassifier::operator=(PointClassifier&&) noexcept = default;

PatchShape PointClassifier::patch_shape(int a, int b) {
  const std::size_t k = static_cast<std::size_t>(a * spans_v_ + b);
  if (k >= shapes_.size()) throw NurbsError(NurbsRule::Parameter, "patch index out of range");
  if (!shapes_[k]) shapes_[k] = PatchCurvature(surface_, a, b).shape();
  return *shapes_[k];
}

namespace {

/// The three stages in order; returns the decision and the stage, plus K.
struct Staged {
  Decision d;
  Certificate c;
  double K;
};

/// The static filter and the interval stage; nothing when both leave a sign open
/// (*kappa_open: the sign of kappa is among them, not only L' or n).
std::optional<Staged> filtered_stages(const NurbsSurface& s, double u, double v,
                                      bool* kappa_open = nullptr) {
  {
    FpFlagGuard guard;
    PointNumerators<Bounded> pb = point_numerators<Bounded>(s, u, v);
    double kv = pb.kappa.value(), km = pb.kappa.magnitude(), lv = pb.L.value(),
           lm = pb.L.magnitude();
    FpFlagGuard::touch(kv, km, lv, lm);
    if (!guard.tripped()) {
      if (const std::optional<Decision> d = decide(pb))
        return Staged{*d, Certificate::StaticFilter, informational_k(values_of(pb))};
    }
  }
  [[maybe_unused]] RoundingGuard<Interval> guard;
  const PointNumerators<Interval> pi = point_numerators<Interval>(s, u, v);
  if (const std::optional<Decision> d = decide(pi))
    return Staged{*d, Certificate::Interval, informational_k(point_numerators<double>(s, u, v))};
  if (kappa_open) *kappa_open = !proven_sign(pi.kappa);
  return std::nullopt;
}

Staged exact_stage(const NurbsSurface& s, double u, double v) {
  const std::optional<Decision> d = decide(point_numerators<Exact>(s, u, v));
  // exact arithmetic always decides
  return {*d, Certificate::Exact, informational_k(point_numerators<double>(s, u, v))};
}

}  // namespace

/// The certified sign tree of one patch (see the class comment).
struct PointClassifier::PatchTree {
  enum State : signed char { Pending, Positive, Negative, Unresolved, Internal };
  struct Node {
    int first_child =
        -1;  ///< children first_child .. +3: (s lo, t lo), (s hi, t lo), (s lo, t hi), (s hi, t hi)
    State state = Pending;
    signed char label = -1;  ///< Positive cells: the SurfaceLabel (Convex/Concave) once known
    Certificate certificate = Certificate::Interval;  ///< Exact when exact coefficients decided
    std::unique_ptr<Bernstein2<Interval>> kappa;  ///< Pending cells: kappa restricted to the cell
  };
  double u0, u1, v0, v1;
  bool zero = false;           ///< kappa == 0 identically (exact proof)
  bool exact_counted = false;  ///< the exact coefficients were computed (and counted)
  /// Once the patch's exact kappa coefficients are known (a point here needed exact
  /// arithmetic, or the root's sign was tried exactly): each rounded outward to a double
  /// interval. Their rounding is relative to their own size, unlike the interval-computed
  /// numerators', so nearly flat or nearly developable patches (K ~ 1e-37 relative) are
  /// decided by them in intervals: restricted to cells the loose intervals cannot decide,
  /// and evaluated at points in cells left open. Those answers carry the certificate Exact.
  std::unique_ptr<Bernstein2<Interval>> tight_kappa;
  PatchShape shape = PatchShape::Generic;
  bool normal_nonzero = false;  ///< zero patches: a component of n has one strict sign on the patch
  /// The patch's numerators: exact coefficients for cells the intervals cannot decide
  /// although nothing says their signs differ (kappa of one sign but too small for the
  /// intervals: nearly flat or nearly developable faces).
  std::unique_ptr<PatchCurvature> curvature;
  std::vector<Node> nodes;
  int grid_level = 0;
  std::vector<int> grid;  ///< 4^grid_level node indices (-1: not yet walked), row-major in s
  /// Per grid cell decided as a whole (by its node at depth <= grid_level): the answer in
  /// one byte, so that most queries touch 4^grid_level bytes per patch and no node.
  /// 0: not known; else kAnswerKnown | kAnswerPositive? | kAnswerExact? | label << 3.
  std::vector<std::uint8_t> answers;
  static constexpr std::uint8_t kAnswerKnown = 1, kAnswerPositive = 2, kAnswerExact = 4;

  static State state_of(const Bernstein2<Interval>& f) {
    switch (f.coefficient_sign()) {
      case CoefficientSign::Positive:
        return Positive;
      case CoefficientSign::Negative:
        return Negative;
      default:
        return Pending;
    }
  }
  void expand(int k) {
    [[maybe_unused]] RoundingGuard<Interval> guard;
    const std::unique_ptr<Bernstein2<Interval>> f =
        std::move(nodes[static_cast<std::size_t>(k)].kappa);
    const auto su = f->split_u(Interval(0.5));
    const int first = static_cast<int>(nodes.size());
    nodes[static_cast<std::size_t>(k)].first_child = first;
    nodes[static_cast<std::size_t>(k)].state = Internal;
    nodes.resize(nodes.size() + 4);
    for (int hs = 0; hs < 2; ++hs) {
      auto sv = (hs == 0 ? su.first : su.second).split_v(Interval(0.5));
      for (int ht = 0; ht < 2; ++ht) {
        Node& c = nodes[static_cast<std::size_t>(first + hs + 2 * ht)];
        Bernstein2<Interval>& g = ht == 0 ? sv.first : sv.second;
        c.state = state_of(g);
        c.certificate = nodes[static_cast<std::size_t>(k)].certificate;
        if (c.state == Pending) c.kappa = std::make_unique<Bernstein2<Interval>>(std::move(g));
      }
    }
  }
};

namespace {
/// True when some coefficient is certainly positive and another certainly negative.
bool mixed_for_certain(const Bernstein2<Interval>& f) {
  bool pos = false, neg = false;
  for (const Interval& c : f.coefficients()) {
    pos = pos || certainly_positive(c);
    neg = neg || certainly_negative(c);
  }
  return pos && neg;
}
/// True when no coefficient has a certain sign.
bool all_straddle(const Bernstein2<Interval>& f) {
  for (const Interval& c : f.coefficients())
    if (certainly_positive(c) || certainly_negative(c)) return false;
  return true;
}
}  // namespace

/// Where a query landed: a decided tree cell, a zero patch, or nowhere (pointwise).
struct PointClassifier::Located {
  enum Kind { Pointwise, Positive, Negative, Zero } kind = Pointwise;
  PatchTree* tree = nullptr;
  int node = -1;
  std::size_t patch = 0;
  std::uint8_t* answer = nullptr;  ///< the grid cell's answer byte, when the whole cell is decided
  Certificate certificate = Certificate::Interval;
  signed char label = -1;  ///< Positive: SurfaceLabel once known
};

namespace {
/// Enclosure [lo, hi] of the exact (x - x0) / (x1 - x0) from its double evaluation: three
/// correctly rounded operations give a relative error below 3.0001 * 2^-53, plus an
/// underflow term below 2^-1074 (subtractions whose result is subnormal are exact).
std::pair<double, double> local_parameter(double x, double x0, double x1) {
  const double s = (x - x0) / (x1 - x0);
  const double m = 4.0 * std::numeric_limits<double>::epsilon() / 2 * std::fabs(s) + 1e-300;
  return {std::max(0.0, s - m), std::min(1.0, s + m)};
}
}  // namespace

void PointClassifier::build_tree(std::unique_ptr<PatchTree>& tree, int a, int b, std::size_t k) {
  std::unique_ptr<PatchCurvature> curvature = std::make_unique<PatchCurvature>(surface_, a, b);
  const PatchCurvature& pc = *curvature;
  tree = std::make_unique<PatchTree>();
  tree->u0 = pc.u0();
  tree->u1 = pc.u1();
  tree->v0 = pc.v0();
  tree->v1 = pc.v1();
  tree->shape = pc.shape();
  shapes_[k] = tree->shape;
  ++cache_stats_.trees;
  if (tree->shape != PatchShape::Generic) {
    tree->zero = true;
    ++cache_stats_.patch_exact_proofs;
    ++cache_stats_.zero_patch_proofs;
    for (const Bernstein2<Interval>& c : pc.enclosure().n) {
      const CoefficientSign cs = c.coefficient_sign();
      if (cs == CoefficientSign::Positive || cs == CoefficientSign::Negative)
        tree->normal_nonzero = true;
    }
  } else {
    tree->nodes.resize(1);
    const Bernstein2<Interval>& f = pc.enclosure().kappa;
    tree->nodes[0].state = PatchTree::state_of(f);
    tree->grid_level = std::min(options_.tree_depth, 6);
    tree->grid.assign(std::size_t{1} << (2 * tree->grid_level), -1);
    tree->answers.assign(tree->grid.size(), 0);
    // Kept for the exact coefficients (computed at most once).
    tree->curvature = std::move(curvature);
    if (tree->nodes[0].state == PatchTree::Pending) {
      tree->nodes[0].kappa = std::make_unique<Bernstein2<Interval>>(f);
      // Every coefficient interval straddles 0 or agrees with the others (the exact
      // coefficients may all have one sign), or a point here already needed exact
      // arithmetic (the intervals are too wide for this patch): the exact coefficients.
      if (!mixed_for_certain(f) || exact_seen_[k]) {
        const CoefficientSign es = exact_kappa(*tree).coefficient_sign();
        if (es == CoefficientSign::Positive || es == CoefficientSign::Negative) {
          tree->nodes[0].state =
              es == CoefficientSign::Positive ? PatchTree::Positive : PatchTree::Negative;
          tree->nodes[0].certificate = Certificate::Exact;
          tree->nodes[0].kappa.reset();
        } else {
          make_tight(*tree);
        }
      }
    }
  }
}

PointClassifier::Located PointClassifier::locate(double u, double v) {
  if (options_.tree_after < 0) return {};
  const int a = span_to_patch_u_[static_cast<std::size_t>(surface_->knots_u().find_span(u))];
  const int b = span_to_patch_v_[static_cast<std::size_t>(surface_->knots_v().find_span(v))];
  const std::size_t k = static_cast<std::size_t>(a * spans_v_ + b);
  std::unique_ptr<PatchTree>& tree = trees_[k];
  if (!tree) {
    if (queries_[k]++ < options_.tree_after) return {Located::Pointwise, nullptr, -1, k};
    build_tree(tree, a, b, k);
  }
  PatchTree& t = *tree;
  if (t.zero) return {Located::Zero, &t, -1, k};
  auto [slo, shi] = local_parameter(u, t.u0, t.u1);
  auto [tlo, thi] = local_parameter(v, t.v0, t.v1);
  // Descend in [0,1]^2: cell boxes are dyadic, so their mid lines are exact doubles and
  // the comparisons with the enclosure are exact. A 2^G x 2^G grid of node indices at
  // depth G (or of the decided node above) skips the upper levels; a query takes it when
  // its enclosure lies in one grid cell (products with 2^G are exact).
  const int g = t.grid_level;
  const double cells = std::ldexp(1.0, g);
  const int last = (1 << g) - 1;
  const int ilo = std::min(last, static_cast<int>(slo * cells)),
            ihi = std::min(last, static_cast<int>(shi * cells));
  const int jlo = std::min(last, static_cast<int>(tlo * cells)),
            jhi = std::min(last, static_cast<int>(thi * cells));
  int* slot = nullptr;
  std::uint8_t* answer = nullptr;
  double s0 = 0, s1 = 1, t0 = 0, t1 = 1;
  int node = 0, depth = 0;
  // A decided node at depth <= g covers the whole grid cell: its answer goes in the byte.
  const auto decided = [&](int nd, int dep) {
    const PatchTree::Node& n = t.nodes[static_cast<std::size_t>(nd)];
    const bool pos = n.state == PatchTree::Positive;
    Located r{pos ? Located::Positive : Located::Negative, &t, nd, k};
    r.certificate = n.certificate;
    r.label = n.label;
    if (answer && dep <= g) {
      *answer = static_cast<std::uint8_t>(
          PatchTree::kAnswerKnown | (pos ? PatchTree::kAnswerPositive : 0) |
          (n.certificate == Certificate::Exact ? PatchTree::kAnswerExact : 0) |
          ((n.label + 1) << 3));
      r.answer = answer;
    }
    return r;
  };
  if (ilo == ihi && jlo == jhi) {
    const std::size_t cell = static_cast<std::size_t>(ilo * (last + 1) + jlo);
    answer = &t.answers[cell];
    if (*answer) {
      const std::uint8_t a = *answer;
      Located r{(a & PatchTree::kAnswerPositive) ? Located::Positive : Located::Negative, &t, -1,
                k};
      r.answer = answer;
      r.certificate = (a & PatchTree::kAnswerExact) ? Certificate::Exact : Certificate::Interval;
      r.label = static_cast<signed char>((a >> 3) - 1);
      return r;
    }
    slot = &t.grid[cell];
    if (*slot >= 0) {
      node = *slot;
      depth = g;
      s0 = ilo / cells;
      s1 = (ilo + 1) / cells;
      t0 = jlo / cells;
      t1 = (jlo + 1) / cells;
      slot = nullptr;
    }
  }
  if ((ilo != ihi || jlo != jhi) && ihi - ilo <= 1 && jhi - jlo <= 1) {
    // On a grid line within rounding (cell centres of dyadic grids land there): the point
    // lies in the closed grid cells its enclosure meets; if they are all decided with one
    // sign, that is its sign. No byte is updated (the answer is not one cell's).
    std::uint8_t all = 0xff, any = 0;
    bool known = true;
    for (int i = ilo; i <= ihi && known; ++i)
      for (int j = jlo; j <= jhi; ++j) {
        const std::uint8_t a = t.answers[static_cast<std::size_t>(i * (last + 1) + j)];
        if (!a) {
          known = false;
          break;
        }
        all &= a;
        any |= a;
      }
    if (known && (all & PatchTree::kAnswerPositive) == (any & PatchTree::kAnswerPositive)) {
      Located r{(all & PatchTree::kAnswerPositive) ? Located::Positive : Located::Negative, &t, -1,
                k};
      r.certificate = (any & PatchTree::kAnswerExact) ? Certificate::Exact : Certificate::Interval;
      r.label = (all >> 3) == (any >> 3) ? static_cast<signed char>((all >> 3) - 1) : -1;
      return r;
    }
  }
  for (;; ++depth) {
    PatchTree::Node* n = &t.nodes[static_cast<std::size_t>(node)];
    if (slot &&
        (depth == g || n->state == PatchTree::Positive || n->state == PatchTree::Negative)) {
      *slot = node;
      slot = nullptr;
    }
    if (n->state == PatchTree::Positive || n->state == PatchTree::Negative)
      return decided(node, depth);
    if (n->state == PatchTree::Pending) {
      const int st = settle(t, node, depth, s0, s1, t0, t1);
      n = &t.nodes[static_cast<std::size_t>(node)];
      if (st != PatchTree::Internal) {
        if (slot && depth <= g && st != PatchTree::Unresolved) *slot = node;
        if (st == PatchTree::Unresolved) return {Located::Pointwise, &t, -1, k};
        return decided(node, depth);
      }
    }
    if (n->state == PatchTree::Unresolved) return {Located::Pointwise, &t, -1, k};
    const double sm = 0.5 * (s0 + s1), tm = 0.5 * (t0 + t1);
    // On a mid line within rounding, the point lies in the closure of the children the
    // enclosure meets: answer only if they all agree (the box is still this node's).
    if (!(shi <= sm || slo >= sm) || !(thi <= tm || tlo >= tm))
      return straddling(t, k, node, depth, {s0, s1, t0, t1}, {slo, shi, tlo, thi});
    int child = 0;
    if (shi <= sm) {
      s1 = sm;
    } else {
      s0 = sm;
      child += 1;
    }
    if (thi <= tm) {
      t1 = tm;
    } else {
      t0 = tm;
      child += 2;
    }
    node = n->first_child + child;
  }
}

const Bernstein2<Exact>& PointClassifier::exact_kappa(PatchTree& t) {
  // One exact computation per patch (cached in its PatchCurvature), counted once.
  if (!t.exact_counted) ++cache_stats_.patch_exact_proofs;
  t.exact_counted = true;
  return t.curvature->exact().kappa;
}

void PointClassifier::make_tight(PatchTree& t) {
  if (t.tight_kappa) return;
  const Bernstein2<Exact>& e = exact_kappa(t);
  std::vector<Interval> c;
  c.reserve(e.coefficients().size());
  for (const Exact& x : e.coefficients()) {
    const std::pair<double, double> i = CGAL::to_interval(x);  // contains x
    c.emplace_back(i.first, i.second);
  }
  t.tight_kappa = std::make_unique<Bernstein2<Interval>>(e.degree_u(), e.degree_v(), std::move(c));
}

std::optional<Sign> PointClassifier::tight_sign(const Located& loc, double u, double v) {
  if (!loc.tree || !loc.tree->tight_kappa) return std::nullopt;
  const PatchTree& t = *loc.tree;
  const auto [slo, shi] = local_parameter(u, t.u0, t.u1);
  const auto [tlo, thi] = local_parameter(v, t.v0, t.v1);
  Interval x;
  {
    [[maybe_unused]] RoundingGuard<Interval> guard;
    // Encloses kappa over the box that contains the point's exact local parameters.
    x = t.tight_kappa->evaluate(Interval(slo, shi), Interval(tlo, thi));
  }
  if (certainly_positive(x)) return Sign::Positive;
  if (certainly_negative(x)) return Sign::Negative;
  return std::nullopt;
}

int PointClassifier::settle(PatchTree& t, int node, int depth, double s0, double s1, double t0,
                            double t1) {
  PatchTree::Node* n = &t.nodes[static_cast<std::size_t>(node)];
  if (n->state != PatchTree::Pending) return n->state;
  // The intervals do not decide the cell. Unless they show coefficients of both signs
  // (a zero curve runs through), the exact coefficients may: kappa of one sign but below
  // the intervals' rounding (nearly flat or nearly developable faces). Tried at the last
  // level, and from depth 2 on where no coefficient has a certain sign (so that one test
  // covers many points of such a face), on patches whose exact coefficients are known.
  const bool last = depth >= options_.tree_depth;
  if (depth >= 2 && t.tight_kappa &&
      (last ? !mixed_for_certain(*n->kappa) : all_straddle(*n->kappa))) {
    PatchTree::State st;
    {
      [[maybe_unused]] RoundingGuard<Interval> guard;
      // The cell's box is dyadic (exact doubles): the restriction encloses the exact one.
      st = PatchTree::state_of(
          t.tight_kappa->restrict(Interval(s0), Interval(s1), Interval(t0), Interval(t1)));
    }
    if (st != PatchTree::Pending) {
      n->state = st;
      n->certificate = Certificate::Exact;
      n->kappa.reset();
      return n->state;
    }
  }
  // Otherwise split the cell, down to the last level, where it is left to the pointwise
  // stages (next to K = 0).
  if (last) {
    n->state = PatchTree::Unresolved;
    n->kappa.reset();
    return n->state;
  }
  t.expand(node);
  cache_stats_.tree_nodes += 4;
  return PatchTree::Internal;
}

PointClassifier::Located PointClassifier::straddling(PatchTree& t, std::size_t k, int node,
                                                     int depth, std::array<double, 4> box,
                                                     std::array<double, 4> enc) {
  // Every child whose closed box meets the enclosure: all must be decided, with one sign.
  Located out{Located::Pointwise, &t, -1, k};
  bool first = true;
  const double sm = 0.5 * (box[0] + box[1]), tm = 0.5 * (box[2] + box[3]);
  for (int c = 0; c < 4; ++c) {
    const bool hs = c & 1, ht = c & 2;
    if (hs ? enc[1] < sm : enc[0] > sm) continue;
    if (ht ? enc[3] < tm : enc[2] > tm) continue;
    const std::array<double, 4> cb = {hs ? sm : box[0], hs ? box[1] : sm, ht ? tm : box[2],
                                      ht ? box[3] : tm};
    const int child = t.nodes[static_cast<std::size_t>(node)].first_child + c;
    const int st = settle(t, child, depth + 1, cb[0], cb[1], cb[2], cb[3]);
    Located r{Located::Pointwise, &t, -1, k};
    if (st == PatchTree::Internal) {
      r = straddling(t, k, child, depth + 1, cb, enc);
    } else if (st == PatchTree::Positive || st == PatchTree::Negative) {
      const PatchTree::Node& n = t.nodes[static_cast<std::size_t>(child)];
      r.kind = st == PatchTree::Positive ? Located::Positive : Located::Negative;
      r.certificate = n.certificate;
      r.label = n.label;
    }
    if (r.kind == Located::Pointwise) return {Located::Pointwise, &t, -1, k};
    if (first) {
      out = r;
      first = false;
    } else {
      if (r.kind != out.kind) return {Located::Pointwise, &t, -1, k};
      if (r.certificate == Certificate::Exact) out.certificate = Certificate::Exact;
      if (r.label != out.label) out.label = -1;
    }
  }
  return out;
}

void PointClassifier::count_pointwise(Certificate c) {
  stats_.count(c);
  ++cache_stats_.pointwise;
  if (c == Certificate::Exact) ++cache_stats_.pointwise_exact;
}

bool PointClassifier::prepare_exact(const Located& loc) {
  if (options_.tree_after < 0) return false;
  // Exact arithmetic at one point costs about as much as the patch's exact coefficients,
  // which may decide this point and its neighbours: build the patch's tree now (or
  // rebuild it from the exact coefficients) and locate the point again. Developable
  // patches are then answered by their one exact proof.
  exact_seen_[loc.patch] = true;
  if (!loc.tree) {
    queries_[loc.patch] = std::max(queries_[loc.patch], options_.tree_after);
    return true;
  }
  if (loc.tree->zero || loc.tree->tight_kappa) return false;
  make_tight(*loc.tree);
  return true;
}

CertifiedSign PointClassifier::kappa_sign(double u, double v) {
  surface_->check_parameter(u, v);
  for (bool retried = false;; retried = true) {
    const Located loc = locate(u, v);
    switch (loc.kind) {
      case Located::Positive:
      case Located::Negative:
        ++cache_stats_.tree_cells;
        stats_.count(loc.certificate);
        return {loc.kind == Located::Positive ? Sign::Positive : Sign::Negative, loc.certificate};
      case Located::Zero:
        ++cache_stats_.zero_patches;
        stats_.count(Certificate::Exact);
        return {Sign::Zero, Certificate::Exact};
      case Located::Pointwise:
        break;
    }
    // (Once retried, the filtered stages already failed at this point.)
    bool kappa_open = false;
    std::optional<Staged> st =
        retried ? std::nullopt : filtered_stages(*surface_, u, v, &kappa_open);
    if (!st) {
      // (A tree helps with kappa only: L' or n are needed only by labels.)
      if (!retried && kappa_open && prepare_exact(loc)) continue;
      if (const std::optional<Sign> ts = tight_sign(loc, u, v)) {
        stats_.count(Certificate::Exact);
        ++cache_stats_.pointwise;
        ++cache_stats_.pointwise_tight;
        return {*ts, Certificate::Exact};
      }
      st = exact_stage(*surface_, u, v);
    }
    count_pointwise(st->c);
    return {st->d.kappa, st->c};
  }
}

PointLabel PointClassifier::classify(double u, double v) {
  return answer(u, v, true);
}

CertifiedLabel PointClassifier::label(double u, double v) {
  const PointLabel l = answer(u, v, false);
  return {l.label, l.certificate};
}

PointLabel PointClassifier::answer(double u, double v, bool with_k) {
  surface_->check_parameter(u, v);
  Located loc = locate(u, v);
  std::optional<Staged> filtered;
  bool filter_failed = false;  // the filtered stages ran and left a sign open
  if (loc.kind == Located::Pointwise) {
    bool kappa_open = false;
    filtered = filtered_stages(*surface_, u, v, &kappa_open);
    filter_failed = !filtered;
    if (filter_failed && kappa_open && prepare_exact(loc)) loc = locate(u, v);
  }
  const auto informational = [&] {
    return with_k ? informational_k(point_numerators<double>(*surface_, u, v))
                  : std::numeric_limits<double>::quiet_NaN();
  };
  if (loc.kind == Located::Negative) {
    ++cache_stats_.tree_cells;
    stats_.count(loc.certificate);
    return {SurfaceLabel::Saddle, loc.certificate, informational()};
  }
  if (loc.kind == Located::Positive && loc.label >= 0) {
    ++cache_stats_.tree_cells;
    stats_.count(loc.certificate);
    return {static_cast<SurfaceLabel>(loc.label), loc.certificate, informational()};
  }
  if (loc.kind == Located::Zero && loc.tree->normal_nonzero) {
    ++cache_stats_.zero_patches;
    stats_.count(Certificate::Exact);
    return {loc.tree->shape == PatchShape::Flat ? SurfaceLabel::Flat : SurfaceLabel::Developable,
            Certificate::Exact, informational()};
  }
  // Tree answers without a label, zero patches whose normal may vanish, and points the
  // tree leaves open: pointwise.
  if (!filtered && !filter_failed) filtered = filtered_stages(*surface_, u, v);
  if (!filtered && loc.kind == Located::Pointwise) {
    // K < 0 needs no L' sign: the patch's exact coefficients may prove it.
    if (tight_sign(loc, u, v) == Sign::Negative) {
      stats_.count(Certificate::Exact);
      ++cache_stats_.pointwise;
      ++cache_stats_.pointwise_tight;
      return {SurfaceLabel::Saddle, Certificate::Exact, informational()};
    }
  }
  const Staged st = filtered ? *filtered : exact_stage(*surface_, u, v);
  count_pointwise(st.c);
  const Decision& d = st.d;
  if (d.degenerate)
    return {SurfaceLabel::Degenerate, st.c, std::numeric_limits<double>::quiet_NaN()};
  switch (d.kappa) {
    case Sign::Negative:
      return {SurfaceLabel::Saddle, st.c, st.K};
    case Sign::Positive: {
      const bool bends_away = (d.L == Sign::Negative) != flip_;  // flipping n negates L'
      const SurfaceLabel label = bends_away ? SurfaceLabel::Convex : SurfaceLabel::Concave;
      // L' != 0 wherever K > 0, so L' has one sign on a connected cell where K > 0: the
      // cell's label is this point's.
      if (loc.kind == Located::Positive) {
        if (loc.node >= 0)
          loc.tree->nodes[static_cast<std::size_t>(loc.node)].label =
              static_cast<signed char>(label);
        if (loc.answer)
          *loc.answer =
              static_cast<std::uint8_t>((*loc.answer & 7) | ((static_cast<int>(label) + 1) << 3));
      }
      return {label, st.c, st.K};
    }
    case Sign::Zero:
      break;
  }
  const int a = span_to_patch_u_[static_cast<std::size_t>(surface_->knots_u().find_span(u))];
  const int b = span_to_patch_v_[static_cast<std::size_t>(surface_->knots_v().find_span(v))];
  switch (patch_shape(a, b)) {
    case PatchShape::Generic:
      return {SurfaceLabel::Parabolic, st.c, st.K};
    case PatchShape::Developable:
      return {SurfaceLabel::Developable, Certificate::Exact, st.K};
    case PatchShape::Flat:
      return {SurfaceLabel::Flat, Certificate::Exact, st.K};
  }
  return {SurfaceLabel::Parabolic, st.c, st.K};
}

PointLabel classify_point(const NurbsSurface& surface, double u, double v, bool flip_normal) {
  return PointClassifier(surface, flip_normal).classify(u, v);
}

}  // namespace regionmill
