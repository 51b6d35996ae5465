#include <regionmill/classification/sign_map.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <stdexcept>

#include <regionmill/kernel/bernstein_roots.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/integer_bernstein2.h>

namespace regionmill {

const char* to_string(SignClass c) {
  switch (c) {
    case SignClass::Positive:
      return "positive";
    case SignClass::Negative:
      return "negative";
    case SignClass::Zero:
      return "zero";
    case SignClass::Undecided:
      return "undecided";
  }
  return "undecided";
}

double SignMap::area(SignClass c) const {
  double a = 0;
  for (const SignCell& cell : cells)
    if (cell.sign == c) a += cell.box.area();
  for (const CurveStrip& s : strips) {
    if (c == SignClass::Undecided) a += s.band_area();
    if ((c == SignClass::Positive && s.below == Sign::Positive) ||
        (c == SignClass::Negative && s.below == Sign::Negative))
      a += s.below_area();
    if ((c == SignClass::Positive && s.above == Sign::Positive) ||
        (c == SignClass::Negative && s.above == Sign::Negative))
      a += s.above_area();
  }
  return a;
}

namespace {

enum Edge { kS0 = 0, kS1 = 1, kT0 = 2, kT1 = 3 };

/// f / s, f / (1 - s), f / t or f / (1 - t), for f vanishing on that edge.
template <class T>
Bernstein2<T> divide_edge(const Bernstein2<T>& f, Edge e) {
  if (e == kT0 || e == kT1) {
    const Edge te = e == kT0 ? kS0 : kS1;
    return divide_edge(f.transposed(), te).transposed();
  }
  const int m = f.degree_u(), n = f.degree_v();
  Bernstein2<T> g(m - 1, n);
  const T mm = num<T>(static_cast<double>(m));
  for (int i = 0; i < m; ++i)
    for (int j = 0; j <= n; ++j) {
      // f = s g: f_{i+1,j} = (i+1)/m g_{i,j};  f = (1-s) g: f_{i,j} = (m-i)/m g_{i,j}.
      g(i, j) = e == kS0 ? f(i + 1, j) * mm / num<T>(i + 1.0)
                         : f(i, j) * mm / num<T>(static_cast<double>(m - i));
    }
  return g;
}

template <class T>
Bernstein<T> edge_of(const Bernstein2<T>& f, Edge e) {
  switch (e) {
    case kS0:
      return f.edge_s0();
    case kS1:
      return f.edge_s1();
    case kT0:
      return f.edge_t0();
    case kT1:
      return f.edge_t1();
  }
  return f.edge_s0();
}

bool may_vanish(const Bernstein<Interval>& e) {
  for (const Interval& c : e.coefficients())
    if (c.inf() > 0 || c.sup() < 0) return false;
  return true;
}

int certain_sign(const Interval& x) {
  return x.inf() > 0 ? 1 : (x.sup() < 0 ? -1 : 0);
}

/// Quadtree node; the exact polynomial of a node is the parent's split, then divided
/// by the edges factored at the node (computed only when needed, memoised).
struct Node {
  Box2 box;
  Bernstein2<Interval> f;
  int depth = 0;
  int parent = -1;
  int quadrant = 0;  ///< 0: s low t low, 1: s low t high, 2: s high t low, 3: s high t high
  std::vector<Edge> factors;
  std::shared_ptr<IntegerBernstein2> exact;  ///< a positive multiple of the exact polynomial
  int open_children = 0;  ///< children not yet finished (a split node's exact is kept until 0)
  bool inside = false;    ///< options.region called it, or an ancestor, Inside
  /// Interval work the node's subtree may still spend; a split node hands it out to
  /// its children as they start (half of what is left while others wait, all of it to
  /// the last) and gets back what a finished child did not spend. So a hard spot (a
  /// singular corner) cannot spend the budget of the whole map, its share halving at
  /// every level it descends, while a parabolic curve, whose work halves with the
  /// cells along it, keeps enough at every depth.
  double bank = 0;
  int unstarted = 0;  ///< children not yet started
};

class Builder {
 public:
  Builder(const ExactPolynomial& exact, const SignMapOptions& o) : exact_(exact), o_(o) {}

  SignMap run(const Bernstein2<Interval>& f) {
    [[maybe_unused]] RoundingGuard<Interval> guard;
    nodes_.push_back(Node{Box2{}, f, 0, -1, 0, {}, nullptr});
    nodes_.front().bank = o_.work_budget;
    std::vector<int> stack{0};
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      take_share(k);
      if (o_.region && !nodes_[static_cast<std::size_t>(k)].inside) {
        const BoxSide side = o_.region(nodes_[static_cast<std::size_t>(k)].box);
        if (side == BoxSide::Outside) {
          ++map_.stats.cells_outside;
          finish(k);
          continue;
        }
        nodes_[static_cast<std::size_t>(k)].inside = side == BoxSide::Inside;
      }
      Node& nk = nodes_[static_cast<std::size_t>(k)];
      const double m = nk.f.degree_u() + 1.0, d = nk.f.degree_v() + 1.0;
      const double cost = m * d * (m + d);
      const bool affordable = nk.bank >= cost;
      if (affordable) nk.bank -= cost;
      if (map_.stats.nodes >= o_.max_nodes || !affordable) {
        // Out of budget: the cells left are undecided (counted), not guessed.
        ++map_.stats.nodes_skipped;
        emit(nodes_[static_cast<std::size_t>(k)].box, SignClass::Undecided, Certificate::Interval);
        finish(k);
        continue;
      }
      const std::size_t before = stack.size();
      process(k, stack);
      if (stack.size() == before)
        finish(k);  // a leaf: decided, traced or undecided
      else
        nodes_[static_cast<std::size_t>(k)].f =
            Bernstein2<Interval>();  // the children hold their own
    }
    return std::move(map_);
  }

 private:
  /// Frees a finished leaf's coefficients, and the exact coefficients of ancestors all
  /// of whose children are finished (nothing below them can ask for them any more).
  /// What a finished node did not spend goes back to its parent's bank.
  void finish(int k) {
    while (k >= 0) {
      Node& n = nodes_[static_cast<std::size_t>(k)];
      if (n.open_children > 0) return;
      n.f = Bernstein2<Interval>();
      n.exact.reset();
      const int p = n.parent;
      if (p >= 0) {
        Node& parent = nodes_[static_cast<std::size_t>(p)];
        --parent.open_children;
        parent.bank += n.bank;
        n.bank = 0;
      }
      k = p;
    }
  }

  /// A starting node's share of its parent's bank: half of what is left while other
  /// children wait to start, all of it for the last.
  void take_share(int k) {
    Node& n = nodes_[static_cast<std::size_t>(k)];
    if (n.parent < 0) return;
    Node& parent = nodes_[static_cast<std::size_t>(n.parent)];
    const double share = parent.unstarted > 1 ? parent.bank / 2 : parent.bank;
    parent.bank -= share;
    --parent.unstarted;
    n.bank = share;
  }

  /// Exact work, in coefficient operations, still needed for exact_of(k): the de
  /// Casteljau splits of the ancestors whose exact coefficients are not at hand.
  /// The patch's own exact coefficients (the root) are the caller's and not counted.
  /// (Estimated with node k's degrees for every level: an ancestor's degree is at most
  /// that plus the edges factored since, which the estimate does not need to resolve.)
  double exact_cost(int k) const {
    const Node& nk = nodes_[static_cast<std::size_t>(k)];
    const double m = nk.f.degree_u() + 1.0, d = nk.f.degree_v() + 1.0;
    double cost = 0;
    for (int j = k; j >= 0; j = nodes_[static_cast<std::size_t>(j)].parent) {
      const Node& n = nodes_[static_cast<std::size_t>(j)];
      if (n.exact || n.parent < 0) break;
      cost += m * d * (m + d);
    }
    return cost;
  }

  /// Whether the exact coefficients of node k fit in the budget; charges them if so.
  /// Past the budget a question the intervals cannot answer is left open (the cell
  /// is then split further or stays undecided), never guessed.
  bool afford_exact(int k) {
    const double cost = exact_cost(k);
    if (o_.exact_budget <= 0 || exact_spent_ + cost > o_.exact_budget) {
      ++map_.stats.exact_skipped;
      return false;
    }
    exact_spent_ += cost;
    return true;
  }

  /// A positive multiple of node k's exact polynomial, in integers (only signs are asked).
  const IntegerBernstein2& exact_of(int k) {
    Node& n = nodes_[static_cast<std::size_t>(k)];
    if (!n.exact) {
      IntegerBernstein2 e =
          n.parent < 0 ? IntegerBernstein2(exact_()) : exact_of(n.parent).quadrant(n.quadrant);
      for (Edge ed : n.factors) e = e.divide_edge(box_edge(ed));
      // nodes_ may have grown (deque: references stay valid).
      nodes_[static_cast<std::size_t>(k)].exact = std::make_shared<IntegerBernstein2>(std::move(e));
    }
    return *nodes_[static_cast<std::size_t>(k)].exact;
  }

  static BoxEdge box_edge(Edge e) {
    return e == kS0 ? BoxEdge::S0 : e == kS1 ? BoxEdge::S1 : e == kT0 ? BoxEdge::T0 : BoxEdge::T1;
  }

  void emit(const Box2& b, SignClass s, Certificate c) {
    map_.cells.push_back({b, s, c});
    if (s == SignClass::Undecided)
      ++map_.stats.cells_undecided;
    else if (c == Certificate::Exact)
      ++map_.stats.cells_exact;
    else
      ++map_.stats.cells_interval;
  }

  static SignClass from(CoefficientSign s) {
    return s == CoefficientSign::Positive   ? SignClass::Positive
           : s == CoefficientSign::Negative ? SignClass::Negative
                                            : SignClass::Zero;
  }

  /// Factors out the edges on which the node's polynomial provably vanishes.
  void factor_edges(int k) {
    for (int pass = 0; pass < 64; ++pass) {
      Node& n = nodes_[static_cast<std::size_t>(k)];
      bool changed = false;
      for (Edge e : {kS0, kS1, kT0, kT1}) {
        Node& nn = nodes_[static_cast<std::size_t>(k)];
        const int deg = (e == kS0 || e == kS1) ? nn.f.degree_u() : nn.f.degree_v();
        if (deg == 0 || !may_vanish(edge_of(nn.f, e))) continue;
        if (!afford_exact(k)) continue;
        ++map_.stats.exact_edge_proofs;
        const IntegerBernstein2& ex = exact_of(k);
        if (ex.edge_sign(box_edge(e)) != CoefficientSign::Zero) continue;
        Node& m = nodes_[static_cast<std::size_t>(k)];
        const Box2& b = m.box;
        switch (e) {
          case kS0:
            map_.zero_edges.push_back({b.s0, b.t0, b.s0, b.t1});
            break;
          case kS1:
            map_.zero_edges.push_back({b.s1, b.t0, b.s1, b.t1});
            break;
          case kT0:
            map_.zero_edges.push_back({b.s0, b.t0, b.s1, b.t0});
            break;
          case kT1:
            map_.zero_edges.push_back({b.s0, b.t1, b.s1, b.t1});
            break;
        }
        m.f = divide_edge(m.f, e);
        m.factors.push_back(e);
        m.exact = std::make_shared<IntegerBernstein2>(ex.divide_edge(box_edge(e)));
        changed = true;
      }
      (void)n;
      if (!changed) return;
    }
  }

  void process(int k, std::vector<int>& stack) {
    ++map_.stats.nodes;
    map_.stats.max_depth =
        std::max(map_.stats.max_depth, nodes_[static_cast<std::size_t>(k)].depth);
    CoefficientSign cs = nodes_[static_cast<std::size_t>(k)].f.coefficient_sign();
    if (cs == CoefficientSign::Positive || cs == CoefficientSign::Negative) {
      emit(nodes_[static_cast<std::size_t>(k)].box, from(cs), Certificate::Interval);
      return;
    }
    factor_edges(k);
    Node* n = &nodes_[static_cast<std::size_t>(k)];
    cs = n->f.coefficient_sign();
    if (cs == CoefficientSign::Positive || cs == CoefficientSign::Negative) {
      emit(n->box, from(cs), Certificate::Interval);
      return;
    }
    if (one_sided(n->f) && exact_attempts_ < kExactAttempts && afford_exact(k)) {
      ++exact_attempts_;
      const IntegerBernstein2& ex = exact_of(k);
      const CoefficientSign es = ex.coefficient_sign();
      n = &nodes_[static_cast<std::size_t>(k)];
      if (es != CoefficientSign::Mixed) {
        emit(n->box, from(es), Certificate::Exact);
        return;
      }
      // Not decided: the cell's own exact coefficients, rounded, are an enclosure whose
      // widths are relative to this cell's values, not to the patch's largest ones (the
      // inherited intervals cannot resolve a polynomial much smaller here than
      // elsewhere: nearly developable faces). The descendants split that.
      n->f = ex.enclosure();
    }
    if (monotone(k)) return;
    n = &nodes_[static_cast<std::size_t>(k)];
    const double size = std::max(n->box.s1 - n->box.s0, n->box.t1 - n->box.t0);
    if (size <= o_.tolerance) {
      emit(n->box, SignClass::Undecided, Certificate::Interval);
      return;
    }
    split(k, stack);
  }

  /// No coefficient certainly of the opposite sign to another: exact may decide.
  static bool one_sided(const Bernstein2<Interval>& f) {
    bool pos = false, neg = false;
    for (const Interval& c : f.coefficients()) {
      pos = pos || c.inf() > 0;
      neg = neg || c.sup() < 0;
    }
    return !(pos && neg);
  }

  void split(int k, std::vector<int>& stack) {
    const Node& n = nodes_[static_cast<std::size_t>(k)];
    const Box2 b = n.box;
    const double sm = 0.5 * (b.s0 + b.s1), tm = 0.5 * (b.t0 + b.t1);
    const auto su = n.f.split_u(Interval(0.5));
    const int depth = n.depth + 1;
    for (int q = 0; q < 4; ++q) {
      const Bernstein2<Interval>& half = (q >> 1) ? su.second : su.first;
      auto sv = half.split_v(Interval(0.5));
      Box2 cb{(q >> 1) ? sm : b.s0, (q >> 1) ? b.s1 : sm, (q & 1) ? tm : b.t0, (q & 1) ? b.t1 : tm};
      nodes_.push_back(Node{cb,
                            (q & 1) ? std::move(sv.second) : std::move(sv.first),
                            depth,
                            k,
                            q,
                            {},
                            nullptr,
                            0,
                            n.inside});
      stack.push_back(static_cast<int>(nodes_.size()) - 1);
    }
    nodes_[static_cast<std::size_t>(k)].open_children = 4;
    nodes_[static_cast<std::size_t>(k)].unstarted = 4;
  }

  /// Zero-set tracing in a cell where f_t (or f_s) has one sign. Returns false when
  /// the cell must be split instead.
  bool monotone(int k) {
    const Node& n = nodes_[static_cast<std::size_t>(k)];
    auto definite = [](const Bernstein2<Interval>& g) {
      const CoefficientSign c = g.coefficient_sign();
      return c == CoefficientSign::Positive || c == CoefficientSign::Negative;
    };
    const Bernstein2<Interval> ft = n.f.derivative_v(), fs = n.f.derivative_u();
    const bool by_t = definite(ft), by_s = definite(fs);
    const Box2 tb{n.box.t0, n.box.t1, n.box.s0, n.box.s1};
    if (by_t && by_s) {
      // Either way the zero set is a graph: take the way its slope bound is smaller
      // (max |f_x| / min |f_y| in cell units), whose bands are thinner.
      const double slope_t =
                       max_abs(fs) / min_abs(ft) * (n.box.t1 - n.box.t0) / (n.box.s1 - n.box.s0),
                   slope_s =
                       max_abs(ft) / min_abs(fs) * (n.box.s1 - n.box.s0) / (n.box.t1 - n.box.t0);
      return slope_t <= slope_s ? trace(n.f, n.box, false) : trace(n.f.transposed(), tb, true);
    }
    if (by_t) return trace(n.f, n.box, false);
    if (by_s) return trace(n.f.transposed(), tb, true);
    return false;
  }

  static double max_abs(const Bernstein2<Interval>& g) {
    double m = 0;
    for (const Interval& c : g.coefficients())
      m = std::max(m, std::max(std::fabs(c.inf()), std::fabs(c.sup())));
    return m;
  }
  // Called where coefficient_sign() found every coefficient of one certain sign.
  static double min_abs(const Bernstein2<Interval>& g) {
    double m = INFINITY;
    for (const Interval& c : g.coefficients()) m = std::min(m, c.inf() > 0 ? c.inf() : -c.sup());
    return m;
  }

  /// f monotone in its second variable y on the cell; `box` is (x-range, y-range) in
  /// patch units (already transposed when `transposed`).
  bool trace(const Bernstein2<Interval>& f, const Box2& box, bool transposed) {
    const double dx = box.s1 - box.s0, dy = box.t1 - box.t0;
    const Bernstein<Interval> bottom = f.edge_t0(), top = f.edge_t1();
    RootOptions ro;
    ro.stop_when_incomplete = true;  // only complete isolations are used
    const RootIsolation rb = isolate_roots(bottom, ro);
    if (!rb.complete) return false;
    const RootIsolation rt = isolate_roots(top, ro);
    if (!rt.complete) return false;
    // Breakpoints: where the zero set meets the bottom or the top edge.
    struct Break {
      double x, err;  ///< position and bracket half-width
      int edge;       ///< -1: cell side, 0: bottom, 1: top
    };
    std::vector<Break> br{{0.0, 0.0, -1}};
    for (const RootBracket& r : rb.roots) br.push_back({r.mid(), 0.5 * (r.hi - r.lo), 0});
    for (const RootBracket& r : rt.roots) br.push_back({r.mid(), 0.5 * (r.hi - r.lo), 1});
    br.push_back({1.0, 0.0, -1});
    // Equal positions: keep the break on an edge (its y is known) over a cell side.
    std::sort(br.begin(), br.end(), [](const Break& a, const Break& b) {
      return a.x < b.x || (a.x == b.x && a.edge > b.edge);
    });
    br.erase(std::unique(br.begin(), br.end(),
                         [](const Break& a, const Break& b) { return a.x == b.x; }),
             br.end());
    // Derivative bounds: |g'| <= S = max|f_x| / min|f_y|, |g''| <= C.
    const Bernstein2<Interval> fx = f.derivative_u(), fy = f.derivative_v();
    const double A = max_abs(fx), B = min_abs(fy);
    if (!(B > 0)) return false;
    const double Axx = max_abs(fx.derivative_u()), Axy = max_abs(fx.derivative_v()),
                 Ayy = max_abs(fy.derivative_v());
    const double S = A / B, C = (Axx + 2 * Axy * S + Ayy * S * S) / B;
    // Target band half-thickness in cell units of y, and the sample spacing for it.
    const double delta_target = 0.5 * o_.tolerance / dy;
    std::vector<CurveStrip> out;
    std::vector<SignCell> cells;
    for (std::size_t p = 0; p + 1 < br.size(); ++p) {
      const double xa = br[p].x, xb = br[p + 1].x;
      if (!(xb > xa)) continue;
      const double xm = 0.5 * (xa + xb);
      const int sb = certain_sign(bottom.evaluate(Interval(xm))),
                st = certain_sign(top.evaluate(Interval(xm)));
      if (sb == 0 || st == 0) return false;
      if (sb == st) {
        const Box2 cb = to_patch(box, xa, xb, 0, 1, transposed);
        cells.push_back(
            {cb, sb > 0 ? SignClass::Positive : SignClass::Negative, Certificate::Interval});
        continue;
      }
      const double len = xb - xa;
      // In double first: a huge curvature bound C would overflow the int (and a NaN
      // compare false), giving one sample and a band wider than the cell.
      const double need = C > 0 ? std::ceil(len / std::sqrt(8.0 * delta_target / C)) : 1.0;
      if (!(need <= o_.max_samples_per_cell)) return false;
      const int segs = std::max(static_cast<int>(need), 1);
      // Samples of the graph: y = 0 / 1 where the curve meets the bottom / top edge.
      std::vector<double> xs(static_cast<std::size_t>(segs + 1)), ys(xs.size()), es(xs.size());
      for (int i = 0; i <= segs; ++i) {
        const double x = i == 0 ? xa : (i == segs ? xb : xa + len * i / segs);
        xs[i] = x;
        const Break* b = i == 0 ? &br[p] : (i == segs ? &br[p + 1] : nullptr);
        if (b && b->edge >= 0) {
          ys[i] = b->edge == 0 ? 0.0 : 1.0;
          es[i] = S * b->err;  // the x bracket moves the point along a curve of slope <= S
          continue;
        }
        const Bernstein<Interval> col = f.at_u(Interval(x));
        const int s0 = certain_sign(col[0]), s1 = certain_sign(col[col.degree()]);
        if (s0 == 0 || s1 == 0 || s0 == s1) return false;
        const RootBracket r = solve_root(col, RootBracket{0.0, 1.0, s0}, 1e-13);
        ys[i] = r.mid();
        es[i] = 0.5 * (r.hi - r.lo);
      }
      const Sign below = sb > 0 ? Sign::Positive : Sign::Negative;
      const Sign above = -below;
      for (int i = 0; i < segs; ++i) {
        const double h = xs[i + 1] - xs[i];
        // Interpolation error of a C^2 graph plus the end-point errors, with a
        // relative margin for the rounding of this bound itself.
        const double d = (C * h * h / 8.0 + std::max(es[i], es[i + 1])) * (1 + 1e-9) + 4e-16;
        CurveStrip c;
        c.transposed = transposed;
        c.a0 = box.s0 + xs[i] * dx;
        c.a1 = box.s0 + xs[i + 1] * dx;
        c.g0 = box.t0 + ys[i] * dy;
        c.g1 = box.t0 + ys[i + 1] * dy;
        c.delta = d * dy;
        c.lo = box.t0;
        c.hi = box.t1;
        c.below = below;
        c.above = above;
        out.push_back(c);
      }
    }
    ++map_.stats.monotone_cells;
    map_.stats.strips += static_cast<long>(out.size());
    for (const SignCell& c : cells) emit(c.box, c.sign, c.certificate);
    map_.strips.insert(map_.strips.end(), out.begin(), out.end());
    return true;
  }

  static Box2 to_patch(const Box2& box, double xa, double xb, double ya, double yb,
                       bool transposed) {
    const double dx = box.s1 - box.s0, dy = box.t1 - box.t0;
    Box2 b{box.s0 + xa * dx, box.s0 + xb * dx, box.t0 + ya * dy, box.t0 + yb * dy};
    if (transposed) b = Box2{b.t0, b.t1, b.s0, b.s1};
    return b;
  }

  static constexpr int kExactAttempts = 256;
  const ExactPolynomial& exact_;
  SignMapOptions o_;
  std::deque<Node> nodes_;
  SignMap map_;
  int exact_attempts_ = 0;
  double exact_spent_ = 0;
};

}  // namespace

SignMap sign_map(const Bernstein2<Interval>& f, const ExactPolynomial& exact,
                 const SignMapOptions& options) {
  if (!(options.tolerance >= 1e-12 && options.tolerance <= 0.5))
    throw ArgumentError("sign_map: tolerance must be in [1e-12, 0.5]");
  return Builder(exact, options).run(f);
}

}  // namespace regionmill
