#include "core/predicates.h"

#include <CGAL/Mpzf.h>

namespace amesh::predicates {

namespace {

using Exact = CGAL::Mpzf;

int sign_of(const Exact& v) {
  const auto s = CGAL::sign(v);
  return s == CGAL::POSITIVE ? 1 : (s == CGAL::NEGATIVE ? -1 : 0);
}

}  // namespace

namespace detail {

int det3_exact(const double* u0, const double* u1, const double* v0, const double* v1, const double* o,
               const double* x) {
  const Exact ux = Exact(u1[0]) - Exact(u0[0]), uy = Exact(u1[1]) - Exact(u0[1]), uz = Exact(u1[2]) - Exact(u0[2]);
  const Exact vx = Exact(v1[0]) - Exact(v0[0]), vy = Exact(v1[1]) - Exact(v0[1]), vz = Exact(v1[2]) - Exact(v0[2]);
  const Exact wx = Exact(x[0]) - Exact(o[0]), wy = Exact(x[1]) - Exact(o[1]), wz = Exact(x[2]) - Exact(o[2]);
  const Exact det = ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx);
  return sign_of(det);
}

int det2_exact(const double* u0, const double* u1, const double* o, const double* x) {
  const Exact ux = Exact(u1[0]) - Exact(u0[0]), uy = Exact(u1[1]) - Exact(u0[1]);
  const Exact wx = Exact(x[0]) - Exact(o[0]), wy = Exact(x[1]) - Exact(o[1]);
  return sign_of(ux * wy - uy * wx);
}

}  // namespace detail

bool cross_is_zero(const double* u0, const double* u1, const double* v0, const double* v1) {
  // Each component of the cross product is a 2x2 determinant of the two differences.
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    const double a0[2] = {u0[i], u0[j]}, a1[2] = {u1[i], u1[j]}, b0[2] = {v0[i], v0[j]}, b1[2] = {v1[i], v1[j]};
    // det[u, v] = det[a1 - a0, (b1 - b0)] = det2 with o = b0, x = b1.
    if (det2_sign(a0, a1, b0, b1) != 0) return false;
  }
  return true;
}

}  // namespace amesh::predicates
