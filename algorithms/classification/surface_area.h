#pragma once
// 3-D surface area of parameter-space pieces: Gauss-Legendre quadrature of |S_u x S_v|.
#include <array>

#include <regionmill/kernel/nurbs_surface.h>

namespace regionmill {

/// Area of the image of the quadrilateral q0 q1 q2 q3 (in (u, v), counter-clockwise or
/// clockwise, convex) under the bilinear map from [0,1]^2, with an n x n Gauss rule
/// (n in 1..8) on each of `split` x `split` sub-quads. The quadrature nodes are clamped
/// into the surface's domain (trim loops may overhang it by their rounding).
/// @throws ArgumentError unless n is in 1..8, split >= 1 and the corners are finite
double quad_area(const NurbsSurface& s, const std::array<Vec2, 4>& q, int n = 4, int split = 1);

/// Area of the image of the box [u0, u1] x [v0, v1]; boxes wider than 1/8 of the domain
/// in a direction are split so that the rule resolves the variation of |n|.
double box_area(const NurbsSurface& s, double u0, double u1, double v0, double v1);

}  // namespace regionmill
