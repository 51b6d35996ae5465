#include <regionmill/toolpath/tool_side.h>

#include <algorithm>
#include <array>
#include <cmath>

#include <regionmill/gouge/gouge_classifier.h>
#include <regionmill/kernel/error.h>
#include <regionmill/kernel/parallel_for.h>
#include <regionmill/mesh/tessellation.h>

namespace regionmill {

const char* to_string(Orientation o) {
  switch (o) {
    case Orientation::Auto:
      return "auto";
    case Orientation::AsIs:
      return "as-is";
    case Orientation::Flip:
      return "flip";
  }
  return "auto";
}

const char* to_string(ToolSideBasis b) {
  switch (b) {
    case ToolSideBasis::AsGiven:
      return "as-given";
    case ToolSideBasis::Flipped:
      return "flipped";
    case ToolSideBasis::Enclosed:
      return "enclosed";
    case ToolSideBasis::BRep:
      return "b-rep";
    case ToolSideBasis::Reachable:
      return "reachable";
    case ToolSideBasis::Undetermined:
      return "undetermined";
  }
  return "undetermined";
}

namespace {

struct Soup {
  std::vector<std::array<Vec3, 3>> tri;
  std::vector<int> surface;  ///< per triangle
};

// The model's triangles, each facing the side its surface's normal points to.
Soup triangle_soup(const Model& model, double chordal_relative) {
  TessellationOptions to;
  to.chordal_relative = chordal_relative;
  to.classify = false;
  Soup s;
  for (const SoupTriangle& t : tessellate_soup(model, to)) {
    // Triangles of no area (a collapsed edge) meet no ray that matters.
    if ((t.p[1] - t.p[0]).cross(t.p[2] - t.p[0]).squaredNorm() == 0) continue;
    s.tri.push_back(t.p);
    s.surface.push_back(t.surface);
  }
  return s;
}

// Inside (+1) or outside (-1) the volume the soup bounds, or not known (0): the parity
// of the triangles met along five rays, at least four of which must agree (a ray may
// slip through a gap between faces or pass through an edge, where it meets two; around
// an open sheet the rays disagree). Parity, not the winding number: it needs no
// consistent orientation of the faces, which is what is being found.
int side_of(const GougeClassifier& tree, const Vec3& p) {
  static const Vec3 dirs[5] = {
      Vec3(0.5377, 0.3188, 0.7806).normalized(), Vec3(-0.6942, 0.5801, -0.4262).normalized(),
      Vec3(0.1219, -0.9513, 0.2831).normalized(), Vec3(-0.3315, -0.2736, 0.9029).normalized(),
      Vec3(0.8894, -0.1407, -0.4348).normalized()};
  int odd = 0;
  for (const Vec3& d : dirs) odd += static_cast<int>(tree.ray_triangle_hits(p, d) % 2);
  return odd >= 4 ? 1 : (odd <= 1 ? -1 : 0);
}

struct Sample {
  int surface;
  Vec3 centre, normal;
  double offset;
};

// Up to `per_surface` triangles of each surface, spread over its triangles in mesh order
// (which follows the surface's grid), with area.
std::vector<Sample> samples(const Soup& s, std::size_t surfaces, int per_surface) {
  std::vector<std::vector<std::size_t>> of(surfaces);
  for (std::size_t k = 0; k < s.tri.size(); ++k)
    if (s.surface[k] >= 0 && static_cast<std::size_t>(s.surface[k]) < surfaces)
      of[static_cast<std::size_t>(s.surface[k])].push_back(k);
  std::vector<Sample> out;
  for (std::size_t si = 0; si < surfaces; ++si) {
    const std::vector<std::size_t>& t = of[si];
    const std::size_t n = std::min<std::size_t>(t.size(), static_cast<std::size_t>(per_surface));
    for (std::size_t i = 0; i < n; ++i) {
      const std::array<Vec3, 3>& x = s.tri[t[(2 * i + 1) * t.size() / (2 * n)]];
      const Vec3 cr = (x[1] - x[0]).cross(x[2] - x[0]);
      const double edge =
          std::max({(x[1] - x[0]).norm(), (x[2] - x[1]).norm(), (x[0] - x[2]).norm()});
      if (!(cr.norm() > 1e-12 * edge * edge)) continue;
      out.push_back({static_cast<int>(si), (x[0] + x[1] + x[2]) / 3, cr.normalized(), 1e-3 * edge});
    }
  }
  return out;
}

}  // namespace

std::vector<ToolSide> find_tool_sides(const Model& model, Orientation orientation,
                                      const ToolSideOptions& o) {
  if (model.surfaces.empty()) throw ArgumentError("find_tool_sides: empty model");
  if (!(o.chordal_relative > 0 && o.chordal_relative <= 0.1) || o.samples < 1 ||
      !(o.agreement > 0.5 && o.agreement <= 1))
    throw ArgumentError("find_tool_sides: an option is out of range");
  std::vector<ToolSide> sides(model.surfaces.size());
  if (orientation != Orientation::Auto) {
    for (ToolSide& s : sides) {
      s.flip = orientation == Orientation::Flip;
      s.basis = s.flip ? ToolSideBasis::Flipped : ToolSideBasis::AsGiven;
    }
    return sides;
  }
  const Soup soup = triangle_soup(model, o.chordal_relative);
  const std::vector<Sample> pts = samples(soup, model.surfaces.size(), o.samples);
  const GougeClassifier tree({}, soup.tri);
  struct Vote {
    bool out = false, in = false, front = false, back = false;
  };
  std::vector<Vote> votes(pts.size());
  parallel_for(pts.size(), 0, [&](unsigned, std::size_t k) {
    const Sample& p = pts[k];
    const Vec3 front = p.centre + p.offset * p.normal, back = p.centre - p.offset * p.normal;
    const int f = side_of(tree, front), b = side_of(tree, back);
    Vote& v = votes[k];
    v.out = f < 0 && b > 0;
    v.in = f > 0 && b < 0;
    v.front = !tree.ray_meets_triangle(front, p.normal);
    v.back = !tree.ray_meets_triangle(back, -p.normal);
  });
  for (std::size_t k = 0; k < pts.size(); ++k) {
    ToolSide& s = sides[static_cast<std::size_t>(pts[k].surface)];
    ++s.samples;
    s.enclosed_out += votes[k].out;
    s.enclosed_in += votes[k].in;
    s.reachable_front += votes[k].front;
    s.reachable_back += votes[k].back;
  }
  for (ToolSide& s : sides) {
    const double need = o.agreement * s.samples;
    if (s.samples > 0 && s.enclosed_out >= need) {
      s.flip = false, s.basis = ToolSideBasis::Enclosed;
    } else if (s.samples > 0 && s.enclosed_in >= need) {
      s.flip = true, s.basis = ToolSideBasis::Enclosed;
    } else if (model.oriented) {
      s.flip = false, s.basis = ToolSideBasis::BRep;
    } else if (s.reachable_front != s.reachable_back) {
      s.flip = s.reachable_back > s.reachable_front, s.basis = ToolSideBasis::Reachable;
    } else {
      s.flip = false, s.basis = ToolSideBasis::Undetermined;
    }
  }
  return sides;
}

Model with_tool_sides(Model model, const std::vector<ToolSide>& sides) {
  if (sides.size() != model.surfaces.size())
    throw ArgumentError("with_tool_sides: one side per surface");
  for (std::size_t k = 0; k < sides.size(); ++k)
    if (sides[k].flip) model.surfaces[k].flip_normal = !model.surfaces[k].flip_normal;
  return model;
}

}  // namespace regionmill
