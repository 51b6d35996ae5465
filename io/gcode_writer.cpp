#include <regionmill/io/gcode_writer.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <regionmill/kernel/error.h>

namespace regionmill {

const char* to_string(Kinematics k) {
  return k == Kinematics::AcTable ? "ac-table" : "xyz";
}

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180 / kPi;

Mat3 rot_x(double deg) {
  return Eigen::AngleAxisd(deg / kDeg, Vec3::UnitX()).toRotationMatrix();
}
Mat3 rot_z(double deg) {
  return Eigen::AngleAxisd(deg / kDeg, Vec3::UnitZ()).toRotationMatrix();
}

Vec3 c_point(const AcTableKinematics& k) {
  return {k.c_axis.x(), k.c_axis.y(), 0};
}
Vec3 a_point(const AcTableKinematics& k) {
  return {0, k.a_axis.x(), k.a_axis.y()};
}

/// Fixed-point text (G-code has no exponents) without trailing zeros; never "-0".
/// (std::to_chars: the same correctly rounded digits as printf's %.*f, without its
/// locale and format parsing; a few megabytes of G-code are mostly these numbers.)
std::string fixed(double x, int decimals) {
  char b[400];  // |x| up to 1.8e308 with 15 decimals
  const std::to_chars_result r =
      std::to_chars(b, b + sizeof b, x, std::chars_format::fixed, decimals);
  const char* end = r.ptr;
  if (std::memchr(b, '.', static_cast<std::size_t>(end - b))) {
    while (end[-1] == '0') --end;
    if (end[-1] == '.') --end;
  }
  if (end - b == 2 && b[0] == '-' && b[1] == '0') return "0";
  return std::string(b, static_cast<std::size_t>(end - b));
}

Vec3 slerp(const Vec3& u, const Vec3& w, double t) {
  const double phi = std::atan2(u.cross(w).norm(), u.dot(w));
  if (phi == 0) return u;
  Vec3 p = w - w.dot(u) * u;
  if (p.norm() < 1e-9) p = Vec3::UnitZ() - u.z() * u;  // (anti)parallel: turn through +z
  if (p.norm() < 1e-9) p = Vec3::UnitX() - u.x() * u;
  p.normalize();
  return (std::cos(phi * t) * u + std::sin(phi * t) * p).normalized();
}

/// The part-frame point at t on the way around centre c from `from` to `to`: radius
/// and direction from c, and the tool axis, interpolated.
ClPoint around(const ClPoint& from, const ClPoint& to, const Vec3& c, double t) {
  const double r0 = (from.tip - c).norm(), r1 = (to.tip - c).norm();
  const Vec3 d0 = (from.tip - c) / r0, d1 = (to.tip - c) / r1;
  return {c + (r0 + (r1 - r0) * t) * slerp(d0, d1, t), slerp(from.axis, to.axis, t)};
}

/// Whether the tip stays outside the sphere (c, r) while X Y Z A C run linearly from
/// p to q (sampled at 16 interior points).
bool joint_path_outside(const AcTableKinematics& k, const MachinePose& p, const MachinePose& q,
                        const Vec3& c, double r) {
  for (int j = 1; j < 16; ++j) {
    const double t = j / 16.0;
    const MachinePose m{p.x + (q.x - p.x) * t, p.y + (q.y - p.y) * t, p.z + (q.z - p.z) * t,
                        p.a + (q.a - p.a) * t, p.c + (q.c - p.c) * t};
    if ((ac_table_part_point(k, m).tip - c).norm() < r) return false;
  }
  return true;
}

}  // namespace

void check_gcode_options(const GcodeOptions& o) {
  if (o.kinematics != Kinematics::Xyz && o.kinematics != Kinematics::AcTable)
    throw ArgumentError("gcode: kinematics must be xyz or ac-table");
  if (o.decimals < 1 || o.decimals > 15) throw ArgumentError("gcode: decimals must lie in 1..15");
  if (!std::isfinite(o.spindle_rpm) || o.spindle_rpm < 0)
    throw ArgumentError("gcode: spindle_rpm must be finite and >= 0");
  const AcTableKinematics& k = o.ac;
  if (!k.c_axis.allFinite() || !k.a_axis.allFinite())
    throw ArgumentError("gcode: the A and C axis positions must be finite");
  if (!(k.a_min < k.a_max) || k.a_min < -360 || k.a_max > 360)
    throw ArgumentError("gcode: A travel needs -360 <= a_min < a_max <= 360");
  if (!(k.singular_angle >= 0 && k.singular_angle < 0.1))
    throw ArgumentError("gcode: singular_angle must lie in [0, 0.1) radians");
}

MachinePose ac_table_pose(const AcTableKinematics& k, const ClPoint& cl,
                          const MachinePose& previous) {
  const Vec3 t = cl.axis.normalized();
  const double rho = std::hypot(t.x(), t.y()), tilt = std::atan2(rho, t.z());
  std::array<std::array<double, 2>, 2> cand;
  int count = 0;
  if (tilt < k.singular_angle) {
    cand[count++] = {0.0, previous.c};
  } else {
    const double phi = std::atan2(t.y(), t.x()) * kDeg;
    cand[count++] = {tilt * kDeg, 90 - phi};
    cand[count++] = {-tilt * kDeg, -90 - phi};
  }
  double best_cost = std::numeric_limits<double>::infinity();
  MachinePose m;
  for (int i = 0; i < count; ++i) {
    const double a = cand[i][0];
    double c = cand[i][1];
    c += 360 * std::round((previous.c - c) / 360);
    if (a < k.a_min - 1e-9 || a > k.a_max + 1e-9) continue;
    const double cost = std::abs(a - previous.a) + std::abs(c - previous.c);
    if (cost < best_cost) {
      best_cost = cost;
      m.a = a;
      m.c = c;
    }
  }
  if (!(best_cost < std::numeric_limits<double>::infinity()))
    throw ArgumentError("ac-table: tool axis tilted " + std::to_string(tilt * kDeg) +
                        " deg from +z is outside the A travel [" + std::to_string(k.a_min) + ", " +
                        std::to_string(k.a_max) + "]");
  const Vec3 cp = c_point(k), ap = a_point(k);
  const Vec3 p = rot_x(m.a) * (rot_z(m.c) * (cl.tip - cp) + cp - ap) + ap;
  m.x = p.x();
  m.y = p.y();
  m.z = p.z();
  return m;
}

ClPoint ac_table_part_point(const AcTableKinematics& k, const MachinePose& m) {
  const Vec3 cp = c_point(k), ap = a_point(k);
  const Mat3 back = rot_z(-m.c) * rot_x(-m.a);
  ClPoint cl;
  cl.tip = rot_z(-m.c) * (rot_x(-m.a) * (Vec3(m.x, m.y, m.z) - ap) + ap - cp) + cp;
  cl.axis = back * Vec3::UnitZ();
  return cl;
}

// One program written in its block order (header, per move its blocks, footer), each
// block next to the reason it is emitted: longer than a phase, read as a listing.
GcodeProgram generate_gcode(const Toolpath& tp, const std::vector<Move>& moves,
                            const GcodeOptions& o) {
  check_gcode_options(o);
  const bool five = o.kinematics == Kinematics::AcTable, inverse = five && o.inverse_time;
  std::string units;
  if (tp.units == "mm")
    units = "G21";
  else if (tp.units == "inch" || tp.units == "in")
    units = "G20";
  else
    throw ArgumentError("gcode: units must be mm or inch, not '" + tp.units + "'");
  if (!five)
    for (std::size_t i = 0; i < moves.size(); ++i)
      if ((moves[i].axis - Vec3::UnitZ()).norm() > 1e-9)
        throw ArgumentError("gcode: kinematics xyz needs every tool axis along +z; move " +
                            std::to_string(i) + " (" + to_string(moves[i].kind) + ") is tilted");

  GcodeProgram out;
  std::ostringstream s;
  const auto num = [&](double x) { return fixed(x, o.decimals); };
  if (o.comments) {
    s << "(regionmill toolpath: " << tp.passes.size() << " passes, " << moves.size()
      << " moves, units " << tp.units << ")\n";
    if (five) {
      // No parentheses inside a comment: rs274ngc rejects nested comments.
      s << "(kinematics ac-table: spindle along +Z, part on a C table about Z carried by an A "
           "cradle about X)\n"
        << "(machine m = Ra[A] [Rc[C] [p - c] + c - a] + a, c = [" << num(o.ac.c_axis.x()) << ", "
        << num(o.ac.c_axis.y()) << ", 0], a = [0, " << num(o.ac.a_axis.x()) << ", "
        << num(o.ac.a_axis.y()) << "], A travel " << num(o.ac.a_min) << " .. " << num(o.ac.a_max)
        << " deg)\n";
    } else {
      s << "(kinematics xyz: 3-axis, tool along +Z)\n";
    }
  }
  s << units << " G90 " << (inverse ? "G93" : "G94") << " G17 G40 G49 G80\n";

  const char letters[5] = {'X', 'Y', 'Z', 'A', 'C'};
  const int axes = five ? 5 : 3;
  std::array<std::string, 5> last;  // text of each axis word in force; empty: unknown
  std::string last_f;
  int mode = -1;  // 0: G0, 1: G1, -1: unknown
  int pass = -1;
  MachinePose prev;
  if (five) {
    // C is free while the axis is vertical: start with the C of the first tilted axis,
    // so that the program does not open with a half turn of the table.
    for (const Move& m : moves)
      if (m.kind != MoveKind::ToolChange &&
          std::atan2(std::hypot(m.axis.x(), m.axis.y()), m.axis.z()) >= o.ac.singular_angle) {
        prev.c = ac_table_pose(o.ac, ClPoint{m.tip, m.axis}, prev).c;
        break;
      }
  }
  Vec3 prev_tip = Vec3::Zero(), prev_axis = Vec3::UnitZ();
  bool placed = false;
  // Writes the line of one motion (if any word changes) and records it.
  const auto emit = [&](const Move& m, std::size_t i, const ClPoint& cl, const MachinePose& pose,
                        bool inserted) {
    const bool rapid = m.kind == MoveKind::Rapid || m.kind == MoveKind::Retract;
    const double values[5] = {pose.x, pose.y, pose.z, pose.a, pose.c};
    std::string line;
    for (int a = 0; a < axes; ++a) {
      const std::string w = num(values[a]);
      if (w != last[static_cast<std::size_t>(a)]) {
        line += std::string(line.empty() ? "" : " ") + letters[a] + w;
        last[static_cast<std::size_t>(a)] = w;
      }
    }
    GcodeMotion motion;
    motion.rapid = rapid;
    motion.pose = pose;
    motion.move = i;
    motion.cl = cl;
    motion.inserted = inserted;
    if (!line.empty()) {
      std::string head = (rapid ? 0 : 1) != mode ? (rapid ? "G0 " : "G1 ") : "";
      mode = rapid ? 0 : 1;
      if (!rapid) {
        double f = m.feed;
        if (inverse) {
          // Minutes for this move at the feed along the tip's path over the part; a
          // move that only turns the tool is timed by its radius's arc.
          const Tool& t = m.tool_kind == ToolKind::Flat ? tp.flat : tp.ball;
          const double along = (cl.tip - prev_tip).norm();
          const double turn =
              t.radius * std::atan2(prev_axis.cross(cl.axis).norm(), prev_axis.dot(cl.axis));
          f = m.feed / std::max({along, turn, 1e-9});
        }
        motion.f = f;
        const std::string w = num(f);
        if (inverse || w != last_f) line += " F" + w;
        last_f = w;
      }
      s << head << line << "\n";
      out.motions.push_back(motion);
    }
    prev_tip = cl.tip;
    prev_axis = cl.axis;
  };
  for (std::size_t i = 0; i < moves.size(); ++i) {
    const Move& m = moves[i];
    if (m.kind == MoveKind::ToolChange) {
      const Tool& t = m.tool_kind == ToolKind::Flat ? tp.flat : tp.ball;
      if (o.comments)
        s << "(tool " << m.tool << ": " << to_string(m.tool_kind) << " end, radius "
          << num(t.radius) << ")\n";
      if (o.spindle_rpm > 0 && placed) s << "M5\n";
      s << "T" << m.tool << " M6\n";
      if (o.tool_length_compensation) s << "G43 H" << m.tool << "\n";
      if (o.spindle_rpm > 0) s << "S" << num(o.spindle_rpm) << " M3\n";
      // The changer may have moved the machine: the next position is written in full.
      last = {};
      last_f.clear();
      continue;
    }
    if (m.pass >= 0 && m.pass != pass) {
      pass = m.pass;
      if (o.comments && static_cast<std::size_t>(pass) < tp.passes.size()) {
        const Pass& p = tp.passes[static_cast<std::size_t>(pass)];
        s << "(pass " << pass << ": surface " << p.surface << ", " << to_string(p.tool) << ", "
          << to_string(p.reason) << ", along " << to_char(p.direction) << " at "
          << to_char(opposite(p.direction)) << " = " << num(p.iso) << ")\n";
      }
    }
    const ClPoint target{m.tip, m.axis};
    if (five && m.kind == MoveKind::Rapid && i > 0 &&
        (moves[i - 1].kind == MoveKind::Rapid || moves[i - 1].kind == MoveKind::Retract)) {
      // Both ends lie outside the safety sphere; make the joint-space path between
      // them stay outside too, by splitting it into 2, 4, ... 64 pieces.
      const ClPoint from{moves[i - 1].tip, moves[i - 1].axis};
      std::vector<std::pair<ClPoint, MachinePose>> chain;
      for (int pieces = 1; pieces <= 64; pieces *= 2) {
        chain.clear();
        MachinePose at = prev;
        bool outside = true;
        for (int j = 1; j <= pieces; ++j) {
          const ClPoint cl =
              j == pieces ? target
                          : around(from, target, tp.safe_centre, static_cast<double>(j) / pieces);
          const MachinePose next = ac_table_pose(o.ac, cl, at);
          outside = outside && joint_path_outside(o.ac, at, next, tp.safe_centre, tp.safe_radius);
          chain.emplace_back(cl, next);
          at = next;
        }
        if (outside) break;
      }
      for (std::size_t j = 0; j + 1 < chain.size(); ++j) {
        emit(m, i, chain[j].first, chain[j].second, true);
        prev = chain[j].second;
      }
    }
    MachinePose pose;
    if (five) {
      pose = ac_table_pose(o.ac, target, prev);
    } else {
      pose.x = m.tip.x();
      pose.y = m.tip.y();
      pose.z = m.tip.z();
    }
    emit(m, i, target, pose, false);
    prev = pose;
    placed = true;
  }
  if (o.spindle_rpm > 0 && placed) s << "M5\n";
  if (inverse) s << "G94\n";
  s << "M2\n";
  out.text = s.str();
  return out;
}

std::string write_gcode(const Toolpath& toolpath, const std::vector<Move>& moves,
                        const GcodeOptions& options) {
  return generate_gcode(toolpath, moves, options).text;
}

}  // namespace regionmill
