// The hot loop of evaluate_cells for tetrahedra, written over a batch of W cells in
// structure-of-arrays form so that the compiler turns every step into packed SIMD operations
// (SSE2 on any x86-64; the same code as simplex::analyse, lane by lane). Internal header.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/mesh.h"

namespace amesh::detail {

constexpr int kTetBatch = 8;

// Where evaluate_tet_batch writes: kTetBatch consecutive values each.
struct TetBatchOutput {
  double* shape;
  double* min_cos;  // cosine of the smallest dihedral angle (the largest cosine)
  double* max_cos;  // cosine of the largest dihedral angle
  double* radius_ratio;
};

// Copies the vertex coordinates of cells first .. first+kTetBatch-1 into structure-of-arrays
// form xs[vertex][axis][lane] (scalar loads: the gather).
[[gnu::always_inline]] inline void gather_tet_batch(const double* points, const Index* cells, std::size_t first,
                                                    double (&xs)[4][3][kTetBatch]) {
  const Index* ids = cells + first * 4;
  for (int l = 0; l < kTetBatch; ++l)
    for (int v = 0; v < 4; ++v) {
      const double* p = points + std::ptrdiff_t{ids[4 * l + v]} * 3;
      xs[v][0][l] = p[0];
      xs[v][1][l] = p[1];
      xs[v][2][l] = p[2];
    }
}

// What both kernels need of lane l: the edge vectors from vertex 0, the determinant (6 V) and the
// sum of the six squared edge lengths.
struct TetLane {
  double e0x, e0y, e0z, e1x, e1y, e1z, e2x, e2y, e2z;
  double det;
  double edge_sum;
};

[[gnu::always_inline]] inline TetLane tet_lane(const double (&xs)[4][3][kTetBatch], int l) {
  TetLane t;
  const double x0 = xs[0][0][l], y0 = xs[0][1][l], z0 = xs[0][2][l];
  t.e0x = xs[1][0][l] - x0, t.e0y = xs[1][1][l] - y0, t.e0z = xs[1][2][l] - z0;
  t.e1x = xs[2][0][l] - x0, t.e1y = xs[2][1][l] - y0, t.e1z = xs[2][2][l] - z0;
  t.e2x = xs[3][0][l] - x0, t.e2y = xs[3][1][l] - y0, t.e2z = xs[3][2][l] - z0;
  t.det = t.e0x * (t.e1y * t.e2z - t.e1z * t.e2y) - t.e0y * (t.e1x * t.e2z - t.e1z * t.e2x) +
          t.e0z * (t.e1x * t.e2y - t.e1y * t.e2x);
  // Squared edge lengths: 01 02 03 from the edge vectors, 12 13 23 from their differences.
  const double d12x = t.e1x - t.e0x, d12y = t.e1y - t.e0y, d12z = t.e1z - t.e0z;
  const double d13x = t.e2x - t.e0x, d13y = t.e2y - t.e0y, d13z = t.e2z - t.e0z;
  const double d23x = t.e2x - t.e1x, d23y = t.e2y - t.e1y, d23z = t.e2z - t.e1z;
  t.edge_sum = (t.e0x * t.e0x + t.e0y * t.e0y + t.e0z * t.e0z) + (t.e1x * t.e1x + t.e1y * t.e1y + t.e1z * t.e1z) +
               (t.e2x * t.e2x + t.e2y * t.e2y + t.e2z * t.e2z) + (d12x * d12x + d12y * d12y + d12z * d12z) +
               (d13x * d13x + d13y * d13y + d13z * d13z) + (d23x * d23x + d23y * d23y + d23z * d23z);
  return t;
}

// 6 sqrt(2) V / l_rms^3 from a lane, branch-free (a safe denominator, masked) so that it vectorises.
[[gnu::always_inline]] inline double tet_lane_shape(const TetLane& t) {
  const double rms2 = t.edge_sum / 6.0;
  const double safe = std::max(rms2, 1e-300);
  return (rms2 > 0.0 ? 1.0 : 0.0) * (8.4852813742385702928 * (t.det / 6.0) / (safe * std::sqrt(safe)));
}

// Evaluates cells first .. first+kTetBatch-1 (all must exist). On x86-64 a second copy is
// compiled for AVX2 (4 doubles per operation) and picked at load time where the CPU has it.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("avx2", "default")))
#endif
inline void
evaluate_tet_batch(const double* points, const Index* cells, std::size_t first, const TetBatchOutput& r) {
  // The computation is one straight-line body per lane over the gathered arrays, which the
  // compiler vectorises as a whole (packed sqrt/div, selects instead of branches).
  double xs[4][3][kTetBatch];
  gather_tet_batch(points, cells, first, xs);
  for (int l = 0; l < kTetBatch; ++l) {
    const TetLane t = tet_lane(xs, l);
    const double e0x = t.e0x, e0y = t.e0y, e0z = t.e0z, e1x = t.e1x, e1y = t.e1y, e1z = t.e1z;
    const double e2x = t.e2x, e2y = t.e2y, e2z = t.e2z, det = t.det;
    // Gram matrix.
    const double g00 = e0x * e0x + e0y * e0y + e0z * e0z;
    const double g11 = e1x * e1x + e1y * e1y + e1z * e1z;
    const double g22 = e2x * e2x + e2y * e2y + e2z * e2z;
    const double g01 = e0x * e1x + e0y * e1y + e0z * e1z;
    const double g02 = e0x * e2x + e0y * e2y + e0z * e2z;
    const double g12 = e1x * e2x + e1y * e2y + e1z * e2z;
    r.shape[l] = tet_lane_shape(t);
    // Adjugate of G and its extension M (rows sum to zero): interior angle cosines and radii.
    const double a00 = g11 * g22 - g12 * g12;
    const double a11 = g00 * g22 - g02 * g02;
    const double a22 = g00 * g11 - g01 * g01;
    const double a01 = g02 * g12 - g01 * g22;
    const double a02 = g01 * g12 - g02 * g11;
    const double a12 = g01 * g02 - g00 * g12;
    const double row1 = a00 + a01 + a02;
    const double row2 = a01 + a11 + a12;
    const double row3 = a02 + a12 + a22;
    const double m00 = row1 + row2 + row3;
    const double bab = g00 * (a00 * g00 + a01 * g11 + a02 * g22) + g11 * (a01 * g00 + a11 * g11 + a12 * g22) +
                       g22 * (a02 * g00 + a12 * g11 + a22 * g22);
    const double n0 = std::sqrt(std::max(0.0, m00));
    const double n1 = std::sqrt(std::max(0.0, a00));
    const double n2 = std::sqrt(std::max(0.0, a11));
    const double n3 = std::sqrt(std::max(0.0, a22));
    const double i0 = (n0 > 0.0 ? 1.0 : 0.0) * (1.0 / std::max(n0, 1e-300));
    const double i1 = (n1 > 0.0 ? 1.0 : 0.0) * (1.0 / std::max(n1, 1e-300));
    const double i2 = (n2 > 0.0 ? 1.0 : 0.0) * (1.0 / std::max(n2, 1e-300));
    const double i3 = (n3 > 0.0 ? 1.0 : 0.0) * (1.0 / std::max(n3, 1e-300));
    // cos(i, j) = -M_ij / (|M_ii| |M_jj|)^(1/2), 1 where a face has no normal (degenerate).
    auto cosine = [](double mij, double ii, double ij) {
      const double s = ii * ij;
      double c = s > 0.0 ? -mij * s : 1.0;
      c = c < -1.0 ? -1.0 : c;
      return c > 1.0 ? 1.0 : c;
    };
    const double c01 = cosine(-row1, i0, i1);
    const double c02 = cosine(-row2, i0, i2);
    const double c03 = cosine(-row3, i0, i3);
    const double c12 = cosine(a01, i1, i2);
    const double c13 = cosine(a02, i1, i3);
    const double c23 = cosine(a12, i2, i3);
    double hi = c01 > c02 ? c01 : c02;
    hi = c03 > hi ? c03 : hi;
    hi = c12 > hi ? c12 : hi;
    hi = c13 > hi ? c13 : hi;
    hi = c23 > hi ? c23 : hi;
    double lo = c01 < c02 ? c01 : c02;
    lo = c03 < lo ? c03 : lo;
    lo = c12 < lo ? c12 : lo;
    lo = c13 < lo ? c13 : lo;
    lo = c23 < lo ? c23 : lo;
    r.min_cos[l] = hi;  // the smallest angle has the largest cosine
    r.max_cos[l] = lo;
    // rho = 3 r_in / R = 6 det G / (norm_sum sqrt(bab)).
    const double det_g = det * det;
    const double denominator = (n0 + n1 + n2 + n3) * std::sqrt(std::max(0.0, bab));
    const double ok = (det_g > 0.0) & (denominator > 0.0) ? 1.0 : 0.0;
    r.radius_ratio[l] = ok * std::min(1.0, 6.0 * det_g / std::max(denominator, 1e-300));
  }
}

// Shape quality only (6 sqrt(2) V / l_rms^3) of cells first .. first+kTetBatch-1, same arithmetic
// as simplex::shape_quality.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("avx2", "default")))
#endif
inline void
shape_tet_batch(const double* points, const Index* cells, std::size_t first, double* shape) {
  double xs[4][3][kTetBatch];
  gather_tet_batch(points, cells, first, xs);
  for (int l = 0; l < kTetBatch; ++l) shape[l] = tet_lane_shape(tet_lane(xs, l));
}

}  // namespace amesh::detail
