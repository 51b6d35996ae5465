#pragma once
// Synthetic toolpaths for the linking and writer tests (the planner is not needed):
// passes on the upper half of the sphere |p| = 10, with 5-axis (normal) or 3-axis
// (+z) tool axes, in zig-zag order, grouped by tool.
#include <cmath>

#include <regionmill/toolpath/toolpath.h>

namespace regionmill::test {

/// Sphere point at longitude u*2pi, polar angle v*pi/2, and its outer normal.
inline Vec3 sphere_point(double u, double v, double radius = 10) {
  const double phi = u * 2 * M_PI, theta = v * M_PI / 2;
  return radius *
         Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
}

/// One pass along u at v = iso from t0 to t1 (count points).
inline Pass sphere_pass(ToolKind tool, double iso, double t0, double t1, int count, bool five_axis,
                        double rho) {
  Pass p;
  p.tool = tool;
  p.reason = tool == ToolKind::Flat ? PassReason::Convex : PassReason::Saddle;
  p.direction = Direction::U;
  p.iso = iso;
  p.t0 = t0;
  p.t1 = t1;
  for (int i = 0; i < count; ++i) {
    const double u = t0 + (t1 - t0) * i / (count - 1);
    const Vec3 s = sphere_point(u, iso), n = s.normalized();
    p.uv.emplace_back(u, iso);
    p.cc.push_back(s);
    ClPoint cl;
    if (tool == ToolKind::Flat) {
      cl.tip = s;
      cl.axis = five_axis ? n : Vec3::UnitZ();
    } else {
      cl.axis = five_axis ? n : Vec3::UnitZ();
      cl.tip = s + rho * n - rho * cl.axis;  // ball centre at S + rho n
    }
    p.cl.push_back(cl);
  }
  return p;
}

/// A pass straight over the pole in the plane y = offset, x from -5 to 5: the tool
/// axis (the normal) passes through (or near) the vertical.
inline Pass pole_pass(ToolKind tool, double offset, int count) {
  Pass p;
  p.tool = tool;
  p.reason = PassReason::Convex;
  p.direction = Direction::V;
  for (int i = 0; i < count; ++i) {
    const double x = -5 + 10.0 * i / (count - 1);
    const Vec3 s(x, offset, std::sqrt(100 - x * x - offset * offset));
    p.uv.emplace_back(0.5, 0.5);
    p.cc.push_back(s);
    p.cl.push_back({s, s.normalized()});
  }
  return p;
}

/// Flat passes (zig-zag) near the pole, then ball passes lower down; tool axes along
/// the normal (5-axis) or +z. Geometry fixtures, not a plan: nobody checks gouging here.
inline Toolpath sphere_toolpath(bool five_axis, bool with_pole = true) {
  Toolpath tp;
  tp.units = "mm";
  tp.flat = {ToolKind::Flat, 1.5, 1};
  tp.ball = {ToolKind::Ball, 0.5, 2};
  const int n = 25;
  for (int k = 0; k < 3; ++k) {
    const double iso = 0.15 + 0.1 * k;
    const bool fwd = k % 2 == 0;
    tp.passes.push_back(
        sphere_pass(ToolKind::Flat, iso, fwd ? 0.0 : 0.6, fwd ? 0.6 : 0.0, n, five_axis, 0));
  }
  if (with_pole && five_axis) {
    tp.passes.push_back(pole_pass(ToolKind::Flat, 0.0, 21));
    tp.passes.push_back(pole_pass(ToolKind::Flat, 1e-3, 21));
  }
  for (int k = 0; k < 4; ++k) {
    const double iso = 0.6 + 0.08 * k;
    const bool fwd = k % 2 == 0;
    tp.passes.push_back(
        sphere_pass(ToolKind::Ball, iso, fwd ? 0.1 : 0.9, fwd ? 0.9 : 0.1, n, five_axis, 0.5));
  }
  tp.safe_centre = Vec3::Zero();
  tp.safe_radius = 10 + 2 * 1.5 + 2;
  return tp;
}

}  // namespace regionmill::test
