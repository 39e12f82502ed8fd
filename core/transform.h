// A rigid (or general affine) placement of a mesh in space without touching its points: the
// studio's per-layer transforms and the collision preview's moving mesh use it. Row-major 3x4
// matrix [R | t]; a point p maps to R p + t. 2D meshes use the x-y part (z = 0).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace amesh {

struct Transform {
  std::array<double, 12> m{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};

  static Transform identity() { return {}; }
  static Transform translation(double dx, double dy, double dz) {
    Transform t;
    t.m[3] = dx;
    t.m[7] = dy;
    t.m[11] = dz;
    return t;
  }
  // Rotation by `degrees` about the axis (ax, ay, az) through `pivot` (right-handed).
  static Transform rotation(double degrees, std::array<double, 3> axis, std::array<double, 3> pivot = {0, 0, 0}) {
    const double len = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    if (!(len > 0)) return {};
    const double x = axis[0] / len, y = axis[1] / len, z = axis[2] / len;
    const double a = degrees * 3.14159265358979323846 / 180.0, c = std::cos(a), s = std::sin(a), k = 1 - c;
    Transform t;
    t.m = {c + x * x * k,     x * y * k - z * s, x * z * k + y * s, 0,  //
           y * x * k + z * s, c + y * y * k,     y * z * k - x * s, 0,  //
           z * x * k - y * s, z * y * k + x * s, c + z * z * k,     0};
    // Keep the pivot fixed: t = pivot - R pivot.
    for (int r = 0; r < 3; ++r)
      t.m[static_cast<std::size_t>(4 * r + 3)] =
          pivot[static_cast<std::size_t>(r)] -
          (t.m[static_cast<std::size_t>(4 * r)] * pivot[0] + t.m[static_cast<std::size_t>(4 * r + 1)] * pivot[1] +
           t.m[static_cast<std::size_t>(4 * r + 2)] * pivot[2]);
    return t;
  }

  // (this after first): p -> this(first(p)).
  Transform operator*(const Transform& first) const {
    Transform out;
    for (std::size_t r = 0; r < 3; ++r) {
      for (std::size_t c = 0; c < 4; ++c) {
        double v = c == 3 ? m[4 * r + 3] : 0.0;
        for (std::size_t k = 0; k < 3; ++k) v += m[4 * r + k] * first.m[4 * k + c];
        out.m[4 * r + c] = v;
      }
    }
    return out;
  }

  std::array<double, 3> apply(const std::array<double, 3>& p) const {
    return {m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3], m[4] * p[0] + m[5] * p[1] + m[6] * p[2] + m[7],
            m[8] * p[0] + m[9] * p[1] + m[10] * p[2] + m[11]};
  }

  // The axis-aligned box {xmin, xmax, ymin, ymax, zmin, zmax} around the transformed corners of `b`.
  std::array<double, 6> apply_to_box(const std::array<double, 6>& b) const {
    std::array<double, 6> out{1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
    for (int corner = 0; corner < 8; ++corner) {
      const auto p = apply({b[(corner & 1) ? 1 : 0], b[(corner & 2) ? 3 : 2], b[(corner & 4) ? 5 : 4]});
      for (std::size_t a = 0; a < 3; ++a) {
        out[2 * a] = std::min(out[2 * a], p[a]);
        out[2 * a + 1] = std::max(out[2 * a + 1], p[a]);
      }
    }
    return out;
  }

  // The inverse map (the identity when the matrix is singular, which placements never are).
  Transform inverse() const {
    const double a = m[0], b = m[1], c = m[2], d = m[4], e = m[5], f = m[6], g = m[8], h = m[9], i = m[10];
    const double A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
    const double det = a * A + b * B + c * C;
    if (!(std::fabs(det) > 0)) return {};
    const double r = 1.0 / det;
    Transform t;
    t.m = {A * r, -(b * i - c * h) * r, (b * f - c * e) * r,  0,  //
           B * r, (a * i - c * g) * r,  -(a * f - c * d) * r, 0,  //
           C * r, -(a * h - b * g) * r, (a * e - b * d) * r,  0};
    for (std::size_t row = 0; row < 3; ++row)
      t.m[4 * row + 3] = -(t.m[4 * row] * m[3] + t.m[4 * row + 1] * m[7] + t.m[4 * row + 2] * m[11]);
    return t;
  }

  bool is_identity() const { return *this == Transform{}; }
  bool operator==(const Transform& o) const { return m == o.m; }
};

}  // namespace amesh
