#include <regionmill/toolpath/toolpath_linking.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include <regionmill/kernel/error.h>
#include <regionmill/kernel/number_text.h>

namespace regionmill {

const char* to_string(MoveKind k) {
  switch (k) {
    case MoveKind::ToolChange:
      return "tool-change";
    case MoveKind::Rapid:
      return "rapid";
    case MoveKind::Plunge:
      return "plunge";
    case MoveKind::Cut:
      return "cut";
    case MoveKind::Retract:
      return "retract";
  }
  return "rapid";
}

namespace {

constexpr double kPi = 3.14159265358979323846;

bool finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

/// A unit vector perpendicular to u, in the plane of u and w when they are not
/// (anti)parallel, else in the plane of u and +z (or +x when u is along z): the
/// rotation from u towards w turns through it.
Vec3 turn_direction(const Vec3& u, const Vec3& w) {
  Vec3 p = w - w.dot(u) * u;
  if (p.norm() > 1e-9) return p.normalized();
  p = Vec3::UnitZ() - u.z() * u;
  if (p.norm() < 1e-9) p = Vec3::UnitX() - u.x() * u;
  return p.normalized();
}

double angle_between(const Vec3& u, const Vec3& w) {
  return std::atan2(u.cross(w).norm(), u.dot(w));
}

/// u rotated towards w by the fraction t of the angle between them (unit vectors).
Vec3 slerp(const Vec3& u, const Vec3& w, double t) {
  const double phi = angle_between(u, w);
  if (phi == 0) return u;
  const Vec3 p = turn_direction(u, w);
  return (std::cos(phi * t) * u + std::sin(phi * t) * p).normalized();
}

/// The point where the ray from p along unit a leaves the sphere (c, r) for good; p
/// itself when the ray never enters it (it starts outside and points away).
Vec3 leave_sphere(const Vec3& p, const Vec3& a, const Vec3& c, double r) {
  const Vec3 d = p - c;
  const double b = d.dot(a), disc = b * b - d.squaredNorm() + r * r;
  if (disc < 0) return p;
  const double s = -b + std::sqrt(disc);
  return s > 0 ? Vec3(p + s * a) : p;
}

class Linker {
 public:
  Linker(const Toolpath& tp, const LinkOptions& o) : tp_(tp), o_(o) {
    centre_ = tp.safe_centre;
    // Rapid points on radius r_ keep each chord of at most rapid_step at distance
    // >= safe_radius from the centre; the factor covers the rounding of the samples.
    r_ = tp.safe_radius / std::cos(o.rapid_step / 2) * (1 + 1e-12);
    top_ = centre_ + r_ * Vec3::UnitZ();
  }

  std::vector<Move> run() {
    const std::size_t n = tp_.passes.size();
    std::size_t i = 0;
    while (i < n) {
      const ToolKind kind = tp_.passes[i].tool;
      start_group(kind);
      for (; i < n && tp_.passes[i].tool == kind; ++i) link_pass(static_cast<int>(i));
      if (o_.park_on_top) rapid_to(top_, Vec3::UnitZ());
    }
    return std::move(moves_);
  }

 private:
  void start_group(ToolKind kind) {
    const Tool& t = kind == ToolKind::Flat ? tp_.flat : tp_.ball;
    tool_ = t.number;
    kind_ = kind;
    feed_ = kind == ToolKind::Flat ? o_.feed_flat : o_.feed_ball;
    change_index_ = moves_.size();
    push(MoveKind::ToolChange, top_, Vec3::UnitZ(), 0);
    // After a change the machine is wherever the changer left it: go to the top
    // directly, then follow the sphere from there.
    if (o_.park_on_top) {
      push(MoveKind::Rapid, top_, Vec3::UnitZ(), 0);
      at_ = top_;
      at_axis_ = Vec3::UnitZ();
      placed_ = true;
    }
  }

  void link_pass(int index) {
    const Pass& p = tp_.passes[static_cast<std::size_t>(index)];
    const ClPoint& first = p.cl.front();
    const Vec3 entry = leave_sphere(first.tip, first.axis, centre_, r_);
    rapid_to(entry, first.axis);
    const double plunge = feed_ * o_.plunge_ratio;
    for (std::size_t k = 0; k < p.cl.size(); ++k) {
      Move& m = push(k == 0 ? MoveKind::Plunge : MoveKind::Cut, p.cl[k].tip, p.cl[k].axis,
                     k == 0 ? plunge : feed_);
      m.pass = index;
      m.point = static_cast<int>(k);
    }
    const ClPoint& last = p.cl.back();
    push(MoveKind::Retract, leave_sphere(last.tip, last.axis, centre_, r_), last.axis, 0);
    at_ = moves_.back().tip;
    at_axis_ = last.axis;
    placed_ = true;
  }

  /// Rapid from the current point (outside the sphere) to `to` (outside the sphere)
  /// along the great circle through both, in steps of at most rapid_step in position
  /// angle and in axis angle; a direct rapid when nothing is placed yet.
  void rapid_to(const Vec3& to, const Vec3& axis) {
    if (!placed_) {
      push(MoveKind::Rapid, to, axis, 0);
    } else {
      const Vec3 u = (at_ - centre_).normalized(), w = (to - centre_).normalized();
      const double steps =
          std::max(angle_between(u, w), angle_between(at_axis_, axis)) / o_.rapid_step;
      const int count = static_cast<int>(std::ceil(steps - 1e-12));
      for (int k = 1; k < count; ++k) {
        const double t = static_cast<double>(k) / count;
        push(MoveKind::Rapid, centre_ + r_ * slerp(u, w, t), slerp(at_axis_, axis, t), 0);
      }
      if (count > 0 || (to - at_).norm() > 0) push(MoveKind::Rapid, to, axis, 0);
    }
    at_ = to;
    at_axis_ = axis;
    placed_ = true;
  }

  Move& push(MoveKind kind, const Vec3& tip, const Vec3& axis, double feed) {
    Move m;
    m.kind = kind;
    m.tip = tip;
    m.axis = axis;
    m.tool = tool_;
    m.tool_kind = kind_;
    m.feed = feed;
    moves_.push_back(m);
    // The tool change carries the position of the move that follows it.
    if (kind != MoveKind::ToolChange && change_index_ + 2 == moves_.size()) {
      moves_[change_index_].tip = tip;
      moves_[change_index_].axis = axis;
    }
    return moves_.back();
  }

  const Toolpath& tp_;
  const LinkOptions& o_;
  Vec3 centre_, top_;
  double r_ = 0;
  std::vector<Move> moves_;
  std::size_t change_index_ = 0;
  int tool_ = 0;
  ToolKind kind_ = ToolKind::Ball;
  double feed_ = 0;
  Vec3 at_ = Vec3::Zero(), at_axis_ = Vec3::UnitZ();
  bool placed_ = false;
};

void check_options(const Toolpath& tp, const LinkOptions& o) {
  auto positive = [](double x) { return std::isfinite(x) && x > 0; };
  if (!positive(o.feed_flat) || !positive(o.feed_ball))
    throw ArgumentError("link_toolpath: feeds must be positive and finite (they are " +
                        format_double(o.feed_flat) + " and " + format_double(o.feed_ball) + ")");
  if (!(o.plunge_ratio > 0 && o.plunge_ratio <= 1))
    throw ArgumentError("link_toolpath: plunge_ratio must lie in (0, 1] (it is " +
                        format_double(o.plunge_ratio) + ")");
  if (!(o.rapid_step > 0 && o.rapid_step <= kPi / 2))
    throw ArgumentError("link_toolpath: rapid_step must lie in (0, pi/2] (it is " +
                        format_double(o.rapid_step) + ")");
  if (!positive(tp.safe_radius) || !finite(tp.safe_centre))
    throw ArgumentError(
        "link_toolpath: the safety sphere needs a finite centre and a radius > 0 "
        "(it is " +
        format_double(tp.safe_radius) + ")");
  bool flat = false, ball = false;
  for (std::size_t i = 0; i < tp.passes.size(); ++i) {
    const Pass& p = tp.passes[i];
    (p.tool == ToolKind::Flat ? flat : ball) = true;
    if (p.cl.empty())
      throw ArgumentError("link_toolpath: pass " + std::to_string(i) + " has no CL points");
    for (std::size_t k = 0; k < p.cl.size(); ++k)
      if (!finite(p.cl[k].tip) || !finite(p.cl[k].axis) || std::abs(p.cl[k].axis.norm() - 1) > 1e-9)
        throw ArgumentError("link_toolpath: pass " + std::to_string(i) + ", CL point " +
                            std::to_string(k) +
                            ": tip and axis must be finite and the axis a unit vector (its "
                            "length is " +
                            format_double(p.cl[k].axis.norm()) + ")");
  }
  if (flat && ball && tp.flat.number == tp.ball.number)
    throw ArgumentError("link_toolpath: the flat and the ball end have the same tool number " +
                        std::to_string(tp.flat.number));
}

}  // namespace

std::vector<Move> link_toolpath(const Toolpath& toolpath, const LinkOptions& options) {
  check_options(toolpath, options);
  return Linker(toolpath, options).run();
}

}  // namespace regionmill
