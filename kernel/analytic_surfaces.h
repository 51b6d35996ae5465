#pragma once
// Exact NURBS representations of analytic surfaces, used as test and example
// inputs. All control points and weights are dyadic rationals (exact doubles),
// so the exact-arithmetic stage sees precisely the analytic surface.
//
// Circles use the rational quadratic quarter arc with weights (1, 1, 2):
// ((1 - t^2), 2t) / (1 + t^2) for t in [0, 1], which is exact with rational
// weights (the usual cos 45 deg weight is irrational).
#include <regionmill/kernel/nurbs_surface.h>

namespace regionmill::analytic {

/// Octant x, y, z >= 0 of the sphere of radius r centred at the origin; degree (2,2),
/// u around z from the x axis to the y axis, v from the equator (v = 0) to the pole
/// (v = 1, a collapsed edge). The normal S_u x S_v points outward.
NurbsSurface sphere_octant(double r = 1.0);

/// Full torus ((R + r cos a) cos b, (R + r cos a) sin b, r sin a) as a rational biquadratic NURBS
/// of 4 x 4 patches: u around z, v around the tube, starting at the outer equator;
/// normal outward. The parabolic circles z = +-r lie on v knot lines.
NurbsSurface torus(double R = 2.0, double r = 1.0);

/// Cylinder x^2 + y^2 = r^2, 0 <= z <= h, degree (2, 1), full circle in u; normal outward.
NurbsSurface cylinder(double r = 1.0, double h = 2.0);

/// z = x^2 - y^2 on [-1, 1]^2 as one biquadratic Bezier patch (u = x, v = y).
NurbsSurface saddle();

/// Monkey saddle z = x^3 - 3 x y^2 on [-3, 3]^2, one bicubic Bezier patch with
/// integer control points; the flat point is the origin, (u, v) = (1/2, 1/2).
NurbsSurface monkey_saddle();

/// Extrusion P_ij = (a_i, b_j, c_i): a generalised cylinder, K == 0 exactly.
/// @throws NurbsError when a and c differ in size or the degrees do not fit the counts
NurbsSurface extrusion(const std::vector<double>& a, const std::vector<double>& b,
                       const std::vector<double>& c);

/// Plane patch z = 0 on [0, 3]^2 as a bicubic Bezier patch.
NurbsSurface plane();

}  // namespace regionmill::analytic
