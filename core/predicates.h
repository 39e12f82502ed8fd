// Exact sign predicates on plain double coordinates: the one implementation of orientation used by
// geometry (orientation, point in cell), the collision tests and refinement's validity checks.
//
// Each predicate is the sign of a determinant whose columns are differences of input
// coordinates. It is first evaluated in double precision with a forward error bound (the bounds
// of Shewchuk's orient2d/orient3d, widened a little, which only assume one rounding per
// difference and per product); when the value is too close to zero for the bound, or when the
// inputs are so large or small that the bound itself is unreliable, the determinant is evaluated
// again in exact arithmetic (CGAL::Mpzf, in predicates.cpp: the only place in core that needs CGAL).
// The result is the sign of the exact determinant of the given doubles.
#pragma once

#include <cmath>

namespace amesh::predicates {

namespace detail {
int det3_exact(const double* u0, const double* u1, const double* v0, const double* v1, const double* o,
               const double* x);
int det2_exact(const double* u0, const double* u1, const double* o, const double* x);
// Magnitudes below this (and above its inverse) make the double bound unreliable (underflow,
// overflow): those determinants go to the exact path.
constexpr double kTiny = 1e-140;
constexpr double kHuge = 1e140;
}  // namespace detail

// sign det[u1 - u0, v1 - v0, x - o] (3D points). With u0 = v0 = o = a, u1 = b, v1 = c it is
// orient3d(a, b, c, x): positive when x lies on the side of the plane (a, b, c) that the normal
// (b - a) x (c - a) points to.
inline int det3_sign(const double* u0, const double* u1, const double* v0, const double* v1, const double* o,
                     const double* x) {
  const double ux = u1[0] - u0[0], uy = u1[1] - u0[1], uz = u1[2] - u0[2];
  const double vx = v1[0] - v0[0], vy = v1[1] - v0[1], vz = v1[2] - v0[2];
  const double wx = x[0] - o[0], wy = x[1] - o[1], wz = x[2] - o[2];
  const double m1 = vy * wz, m2 = vz * wy, m3 = vx * wz, m4 = vz * wx, m5 = vx * wy, m6 = vy * wx;
  const double det = ux * (m1 - m2) - uy * (m3 - m4) + uz * (m5 - m6);
  const double permanent = std::fabs(ux) * (std::fabs(m1) + std::fabs(m2)) +
                           std::fabs(uy) * (std::fabs(m3) + std::fabs(m4)) +
                           std::fabs(uz) * (std::fabs(m5) + std::fabs(m6));
  const double bound = 1e-15 * permanent;  // Shewchuk: (7 + 56 eps) eps ~ 7.8e-16
  if (permanent > detail::kTiny && permanent < detail::kHuge) {
    if (det > bound) return 1;
    if (det < -bound) return -1;
  }
  return detail::det3_exact(u0, u1, v0, v1, o, x);
}

inline int orient3d(const double* a, const double* b, const double* c, const double* x) {
  return det3_sign(a, b, a, c, a, x);
}

// sign det[u1 - u0, x - o] (2D points, the first two coordinates); orient2d(a, b, x) with
// u0 = o = a, u1 = b: positive when x lies to the left of a -> b.
inline int det2_sign(const double* u0, const double* u1, const double* o, const double* x) {
  const double ux = u1[0] - u0[0], uy = u1[1] - u0[1];
  const double wx = x[0] - o[0], wy = x[1] - o[1];
  const double l = ux * wy, r = uy * wx;
  const double det = l - r;
  const double permanent = std::fabs(l) + std::fabs(r);
  const double bound = 5e-16 * permanent;  // Shewchuk: (3 + 16 eps) eps ~ 3.3e-16
  if (permanent > detail::kTiny && permanent < detail::kHuge) {
    if (det > bound) return 1;
    if (det < -bound) return -1;
  }
  return detail::det2_exact(u0, u1, o, x);
}

inline int orient2d(const double* a, const double* b, const double* x) { return det2_sign(a, b, a, x); }

// Where point p lies in the closed tetrahedron (v0, v1, v2, v3) whose orientation is `sign`
// (orient3d of its vertices, non-zero): 0 outside, 1 on its boundary, 2 strictly inside. Each
// face's test replaces one vertex by p.
inline int point_in_tet(const double* p, const double* v0, const double* v1, const double* v2, const double* v3,
                        int sign) {
  int boundary = 0;
  int s = orient3d(p, v1, v2, v3) * sign;
  if (s < 0) return 0;
  boundary |= s == 0;
  s = orient3d(v0, p, v2, v3) * sign;
  if (s < 0) return 0;
  boundary |= s == 0;
  s = orient3d(v0, v1, p, v3) * sign;
  if (s < 0) return 0;
  boundary |= s == 0;
  s = orient3d(v0, v1, v2, p) * sign;
  if (s < 0) return 0;
  boundary |= s == 0;
  return boundary ? 1 : 2;
}

// The same for a triangle in the plane (the first two coordinates), orientation `sign` non-zero.
inline int point_in_triangle(const double* p, const double* v0, const double* v1, const double* v2, int sign) {
  int boundary = 0;
  int s = orient2d(p, v1, v2) * sign;
  if (s < 0) return 0;
  boundary |= s == 0;
  s = orient2d(v0, p, v2) * sign;
  if (s < 0) return 0;
  boundary |= s == 0;
  s = orient2d(v0, v1, p) * sign;
  if (s < 0) return 0;
  boundary |= s == 0;
  return boundary ? 1 : 2;
}

// Whether (u1 - u0) x (v1 - v0) is exactly the zero vector (parallel or degenerate edges).
bool cross_is_zero(const double* u0, const double* u1, const double* v0, const double* v1);

}  // namespace amesh::predicates
