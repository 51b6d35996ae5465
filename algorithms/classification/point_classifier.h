#pragma once
// Certified classification of parameter points of one surface.
//
// Every label is decided rigorously: first a double evaluation with a static
// forward error bound, then interval arithmetic, then exact rationals (the
// control points, weights, knots and (u, v) are doubles, hence exact
// rationals, so every sign is decidable). A label is never guessed.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <regionmill/classification/curvature_numerators.h>
#include <regionmill/classification/surface_label.h>
#include <regionmill/kernel/certified_sign.h>
#include <regionmill/kernel/nurbs_surface.h>

namespace regionmill {

struct PointLabel {
  SurfaceLabel label;
  /// The stage that decided the sign of K (and of L' for K > 0); labels that
  /// depend on an exact zero test of the whole patch say Exact.
  Certificate certificate;
  /// Gaussian curvature in double, for information (NaN where n = 0).
  double K;
};

/// A label and the stage that decided it, without K (PointClassifier::label).
struct CertifiedLabel {
  SurfaceLabel label;
  Certificate certificate;
};

struct PointClassifierOptions {
  /// Queries in one Bezier patch after which the patch gets a certified sign tree
  /// (0: at the first query; negative: never, every point goes through the three
  /// pointwise stages). The tree costs the patch's interval curvature numerators
  /// (milliseconds for high-degree rational patches), so it pays off for dense queries.
  int tree_after = 32;
  /// Depth of the sign tree (cells of 2^-depth of the patch). Points in cells still
  /// undecided at this depth (near K = 0) go through the pointwise stages.
  int tree_depth = 8;
};

/// Counters of how the queries were answered.
struct PointClassifierStats {
  std::uint64_t tree_cells =
      0;  ///< by a tree cell whose interval Bernstein coefficients have one sign
  std::uint64_t zero_patches =
      0;                        ///< on a patch where kappa == 0 identically (proved exactly once)
  std::uint64_t pointwise = 0;  ///< through the pointwise stages (counted by stage in stats())
  std::uint64_t pointwise_exact = 0;  ///< ... of which exact arithmetic decided
  /// ... of which (kappa_sign) the patch's exact coefficients, in intervals, evaluated at
  /// the point decided (certificate Exact; no exact arithmetic at the point)
  std::uint64_t pointwise_tight = 0;
  std::uint64_t trees = 0, tree_nodes = 0;
  /// Patches whose exact kappa coefficients were computed (once each): to prove
  /// kappa == 0 identically, or one sign too small for the intervals, or for a tree
  /// deciding cells and points in intervals after a point needed exact arithmetic.
  std::uint64_t patch_exact_proofs = 0;
  /// ... of which proved kappa == 0 identically (developable or flat patches: a zero needs
  /// exact arithmetic, once per patch)
  std::uint64_t zero_patch_proofs = 0;
};

/// Stateful classifier: caches the exact shape (generic/developable/flat) of the
/// patches it has needed and counts which stage decided. Where a patch is queried
/// densely it also builds a certified sign tree of the patch's curvature numerator
/// (kappa, in Bernstein form): a cell whose interval coefficients all have one sign
/// has that sign everywhere in the closed cell (convex hull property), so every
/// point located in it with certainty (its local parameter enclosed with the rounding
/// error) is answered by a lookup. Not thread-safe; use one per thread.
class PointClassifier {
 public:
  /// @param flip_normal use -n: swaps convex and concave.
  explicit PointClassifier(const NurbsSurface& surface, bool flip_normal = false,
                           const PointClassifierOptions& options = {});
  explicit PointClassifier(std::shared_ptr<const NurbsSurface> surface, bool flip_normal = false,
                           const PointClassifierOptions& options = {});
  ~PointClassifier();
  PointClassifier(PointClassifier&&) noexcept;
  PointClassifier& operator=(PointClassifier&&) noexcept;

  /// @throws NurbsError (Parameter) when (u, v) is outside the domain or not finite.
  /// Points on an interior knot line take the patch that KnotVector::find_span picks
  /// (the one on the greater side).
  PointLabel classify(double u, double v);
  /// The same label and certificate as classify() without the informational K: a query
  /// that a sign-tree cell or a zero patch answers evaluates nothing (classify() still
  /// evaluates K in double for its PointLabel::K).
  /// @throws NurbsError (Parameter) when (u, v) is outside the domain or not finite.
  CertifiedLabel label(double u, double v);
  /// Certified sign of K alone.
  /// @throws NurbsError (Parameter)
  CertifiedSign kappa_sign(double u, double v);
  /// Shape of patch (a, b), decided exactly and cached.
  PatchShape patch_shape(int a, int b);

  /// The certificate of every answer, by stage (tree cells count as interval, zero
  /// patches as exact: the certificates those answers carry).
  const SignStats& stats() const { return stats_; }
  const PointClassifierStats& cache_stats() const { return cache_stats_; }
  const NurbsSurface& surface() const { return *surface_; }

 private:
  struct PatchTree;
  struct Located;
  Located locate(double u, double v);
  /// Patch (a, b)'s tree (index k) built on its first use: its shape, its root's state,
  /// exact coefficients where the intervals cannot decide.
  void build_tree(std::unique_ptr<PatchTree>& tree, int a, int b, std::size_t k);
  /// Decides or expands a pending node (returns its PatchTree::State).
  int settle(PatchTree& t, int node, int depth, double s0, double s1, double t0, double t1);
  /// Computes PatchTree::tight_kappa (one exact computation for the patch).
  void make_tight(PatchTree& t);
  /// The patch's exact kappa coefficients (computed once, counted in patch_exact_proofs).
  const Bernstein2<Exact>& exact_kappa(PatchTree& t);
  /// Before exact arithmetic at a point the tree did not answer: builds the patch's tree
  /// or gives it the exact coefficients; true when locating the point again may help.
  bool prepare_exact(const Located& loc);
  /// kappa's sign at (u, v) from the patch's exact coefficients, if known and deciding.
  std::optional<Sign> tight_sign(const Located& loc, double u, double v);
  /// The answer for an enclosure that meets several children of an expanded node.
  Located straddling(PatchTree& t, std::size_t patch, int node, int depth,
                     std::array<double, 4> box, std::array<double, 4> enclosure);
  void count_pointwise(Certificate c);
  PointLabel answer(double u, double v, bool with_k);
  std::shared_ptr<const NurbsSurface> surface_;
  bool flip_;
  PointClassifierOptions options_;
  std::vector<int> span_to_patch_u_, span_to_patch_v_;
  std::vector<std::optional<PatchShape>> shapes_;
  std::vector<std::unique_ptr<PatchTree>> trees_;
  std::vector<int> queries_;
  std::vector<bool> exact_seen_;  ///< per patch: some pointwise query needed exact arithmetic
  int spans_v_;
  SignStats stats_;
  PointClassifierStats cache_stats_;
};

/// One-off classification (builds a classifier).
/// @throws NurbsError (Parameter)
PointLabel classify_point(const NurbsSurface& surface, double u, double v,
                          bool flip_normal = false);

}  // namespace regionmill
