// The exact overlap rules of two simplices (collision.h: simplices_overlap) and the modes'
// names.
#include "core/collision/collision.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/parallel.h"
#include "core/predicates.h"
#include "core/topology.h"

namespace amesh::collision {

using predicates::cross_is_zero;
using predicates::det2_sign;
using predicates::det3_sign;

namespace {

// Separation of two point sets along one candidate axis, given the signs of all their points
// relative to a plane: -1 separated, 0 not separated by this axis, 1 all points on the plane.
struct AxisSigns {
  int min_a = 1, max_a = -1, min_b = 1, max_b = -1;
  void add_a(int s) {
    min_a = std::min(min_a, s);
    max_a = std::max(max_a, s);
  }
  void add_b(int s) {
    min_b = std::min(min_b, s);
    max_b = std::max(max_b, s);
  }
  bool all_zero() const { return min_a == 0 && max_a == 0 && min_b == 0 && max_b == 0; }
  // Interiors apart: weakly on opposite sides.
  bool weakly_apart() const { return (max_a <= 0 && min_b >= 0) || (min_a >= 0 && max_b <= 0); }
  // Closed sets apart: on opposite sides with a gap on one of them.
  bool strictly_apart() const {
    return (max_a <= 0 && min_b >= 0 && !(max_a == 0 && min_b == 0)) ||
           (min_a >= 0 && max_b <= 0 && !(min_a == 0 && max_b == 0));
  }
};

constexpr int kTriangleEdges[3][2] = {{0, 1}, {1, 2}, {2, 0}};
constexpr int kTetEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
constexpr int kTetFaces[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};

// Triangles in the plane (first two coordinates of each point, `stride` doubles apart).
bool triangles_overlap_2d(const double* a, const double* b, int stride, bool contact) {
  for (int side = 0; side < 2; ++side) {
    const double* t = side == 0 ? a : b;
    for (const auto& e : kTriangleEdges) {
      const double* e0 = t + stride * e[0];
      const double* e1 = t + stride * e[1];
      AxisSigns s;
      for (int i = 0; i < 3; ++i) s.add_a(det2_sign(e0, e1, e0, a + stride * i));
      for (int i = 0; i < 3; ++i) s.add_b(det2_sign(e0, e1, e0, b + stride * i));
      if (s.all_zero()) {
        if (!contact) return false;  // all six points on one line: no area in common
        continue;
      }
      if (contact ? s.strictly_apart() : s.weakly_apart()) return false;
    }
  }
  return true;
}

// Two triangles of R^3 in one plane, under contact: the 2D test in the coordinate plane that the
// plane's normal is most nearly perpendicular to (the projection keeps incidences exactly).
bool coplanar_triangles_touch(const double* a, const double* b) {
  const double ux = a[3] - a[0], uy = a[4] - a[1], uz = a[5] - a[2];
  const double vx = a[6] - a[0], vy = a[7] - a[1], vz = a[8] - a[2];
  const double n[3] = {std::fabs(uy * vz - uz * vy), std::fabs(uz * vx - ux * vz), std::fabs(ux * vy - uy * vx)};
  const int drop = n[0] >= n[1] && n[0] >= n[2] ? 0 : (n[1] >= n[2] ? 1 : 2);
  double pa[6], pb[6];
  for (int i = 0; i < 3; ++i) {
    int j = 0;
    for (int k = 0; k < 3; ++k) {
      if (k == drop) continue;
      pa[2 * i + j] = a[3 * i + k];
      pb[2 * i + j] = b[3 * i + k];
      ++j;
    }
  }
  return triangles_overlap_2d(pa, pb, 2, true);
}

}  // namespace

Mode parse_mode(std::string_view name) {
  if (name == "vertex") return Mode::Vertex;
  if (name == "overlap") return Mode::Overlap;
  throw InvalidArgumentError("unknown collision mode '" + std::string(name) + "' (expected vertex or overlap)");
}

std::string_view mode_name(Mode mode) { return mode == Mode::Vertex ? "vertex" : "overlap"; }

bool simplices_overlap(const double* a, int pa, const double* b, int pb, int d, bool contact) {
  if (d == 2) return triangles_overlap_2d(a, b, 3, contact);
  const int na = pa + 1, nb = pb + 1;
  // One candidate axis: the plane through o spanned by (u1 - u0) and (v1 - v0).
  // Returns -1 when it separates, 1 when everything lies in that plane (and the axis is a real
  // one), 0 otherwise.
  auto test = [&](const double* u0, const double* u1, const double* v0, const double* v1, const double* o) {
    AxisSigns s;
    for (int i = 0; i < na; ++i) s.add_a(det3_sign(u0, u1, v0, v1, o, a + 3 * i));
    for (int i = 0; i < nb; ++i) s.add_b(det3_sign(u0, u1, v0, v1, o, b + 3 * i));
    if (s.all_zero()) return cross_is_zero(u0, u1, v0, v1) ? 0 : 1;
    return (contact ? s.strictly_apart() : s.weakly_apart()) ? -1 : 0;
  };
  auto coplanar = [&]() {
    // Everything lies in one plane: no open set of R^3 in common. Under contact, only two
    // triangles can be coplanar and non-degenerate: decide in the plane.
    if (!contact) return false;
    if (pa == 2 && pb == 2) return coplanar_triangles_touch(a, b);
    return true;  // a flat tetrahedron in the plane of the other cell: closed sets meet or not, undecided here
  };
  // Face planes of both cells.
  for (int side = 0; side < 2; ++side) {
    const double* t = side == 0 ? a : b;
    const int p = side == 0 ? pa : pb;
    const int faces = p == 3 ? 4 : 1;
    for (int f = 0; f < faces; ++f) {
      const int* ids = p == 3 ? kTetFaces[f] : kTetFaces[3];
      const double* f0 = t + 3 * ids[0];
      const int r = test(f0, t + 3 * ids[1], f0, t + 3 * ids[2], f0);
      if (r < 0) return false;
      if (r > 0) return coplanar();
    }
  }
  // Planes through an edge of A parallel to an edge of B.
  const int ea = pa == 3 ? 6 : 3, eb = pb == 3 ? 6 : 3;
  for (int i = 0; i < ea; ++i) {
    const int* e = pa == 3 ? kTetEdges[i] : kTriangleEdges[i];
    const double* a0 = a + 3 * e[0];
    const double* a1 = a + 3 * e[1];
    for (int j = 0; j < eb; ++j) {
      const int* f = pb == 3 ? kTetEdges[j] : kTriangleEdges[j];
      const int r = test(a0, a1, b + 3 * f[0], b + 3 * f[1], a0);
      if (r < 0) return false;
      if (r > 0) return coplanar();
    }
  }
  return true;
}

}  // namespace amesh::collision
