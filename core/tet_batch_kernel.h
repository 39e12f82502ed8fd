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

struct TetBatchResult {
  double shape[kTetBatch];
  double min_cos[kTetBatch];   // cosine of the smallest dihedral angle (the largest cosine)
  double max_cos[kTetBatch];   // cosine of the largest dihedral angle
  double radius_ratio[kTetBatch];
};

// Evaluates cells first .. first+kTetBatch-1 (all must exist). On x86-64 a second copy is
// compiled for AVX2 (4 doubles per operation) and picked at load time where the CPU has it.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("avx2", "default")))
#endif
inline void evaluate_tet_batch(const double* points, const Index* cells, std::size_t first, TetBatchResult& r) {
  constexpr int W = kTetBatch;
  double x[4][3][W];
  for (int l = 0; l < W; ++l) {
    const Index* v = cells + (first + static_cast<std::size_t>(l)) * 4;
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 3; ++c) x[i][c][l] = points[static_cast<std::ptrdiff_t>(v[i]) * 3 + c];
  }
  double e[3][3][W];  // edge vectors from vertex 0
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 3; ++c)
      for (int l = 0; l < W; ++l) e[i][c][l] = x[i + 1][c][l] - x[0][c][l];
  double g[3][3][W];  // Gram matrix (symmetric; upper part used)
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j)
      for (int l = 0; l < W; ++l) g[i][j][l] = e[i][0][l] * e[j][0][l] + e[i][1][l] * e[j][1][l] + e[i][2][l] * e[j][2][l];
  double det[W];
  for (int l = 0; l < W; ++l) {
    det[l] = e[0][0][l] * (e[1][1][l] * e[2][2][l] - e[1][2][l] * e[2][1][l]) -
             e[0][1][l] * (e[1][0][l] * e[2][2][l] - e[1][2][l] * e[2][0][l]) +
             e[0][2][l] * (e[1][0][l] * e[2][1][l] - e[1][1][l] * e[2][0][l]);
  }
  // Squared edge lengths: 01 02 03 are diag(G); 12 13 23 directly from the differences.
  double edge_sum[W];
  for (int l = 0; l < W; ++l) {
    double s = g[0][0][l] + g[1][1][l] + g[2][2][l];
    const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    for (const auto& p : pairs) {
      const double dx = e[p[1]][0][l] - e[p[0]][0][l];
      const double dy = e[p[1]][1][l] - e[p[0]][1][l];
      const double dz = e[p[1]][2][l] - e[p[0]][2][l];
      s += dx * dx + dy * dy + dz * dz;
    }
    edge_sum[l] = s;
  }
  for (int l = 0; l < W; ++l) {
    const double rms2 = edge_sum[l] / 6.0;
    const double volume = det[l] / 6.0;
    // Branch-free (divisions by a safe denominator, masked) so that the loops vectorise.
    const double safe = std::max(rms2, 1e-300);
    r.shape[l] = (rms2 > 0.0 ? 1.0 : 0.0) * (8.4852813742385702928 * volume / (safe * std::sqrt(safe)));
  }
  // Extended adjugate M of G (4 x 4, rows sum to zero) -> interior angle cosines and radii.
  double m[4][4][W];
  for (int l = 0; l < W; ++l) {
    const double a00 = g[1][1][l] * g[2][2][l] - g[1][2][l] * g[1][2][l];
    const double a11 = g[0][0][l] * g[2][2][l] - g[0][2][l] * g[0][2][l];
    const double a22 = g[0][0][l] * g[1][1][l] - g[0][1][l] * g[0][1][l];
    const double a01 = g[0][2][l] * g[1][2][l] - g[0][1][l] * g[2][2][l];
    const double a02 = g[0][1][l] * g[1][2][l] - g[0][2][l] * g[1][1][l];
    const double a12 = g[0][1][l] * g[0][2][l] - g[0][0][l] * g[1][2][l];
    m[1][1][l] = a00;
    m[2][2][l] = a11;
    m[3][3][l] = a22;
    m[1][2][l] = a01;
    m[1][3][l] = a02;
    m[2][3][l] = a12;
    const double row1 = a00 + a01 + a02;
    const double row2 = a01 + a11 + a12;
    const double row3 = a02 + a12 + a22;
    m[0][1][l] = -row1;
    m[0][2][l] = -row2;
    m[0][3][l] = -row3;
    m[0][0][l] = row1 + row2 + row3;
    // b^T adj(G) b with b = diag(G).
    const double b0 = g[0][0][l], b1 = g[1][1][l], b2 = g[2][2][l];
    const double bab = b0 * (a00 * b0 + a01 * b1 + a02 * b2) + b1 * (a01 * b0 + a11 * b1 + a12 * b2) +
                       b2 * (a02 * b0 + a12 * b1 + a22 * b2);
    m[1][0][l] = bab;  // parked here: the lower triangle is not needed otherwise
  }
  double inverse_norm[4][W];
  double norm_sum[W];
  for (int l = 0; l < W; ++l) norm_sum[l] = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int l = 0; l < W; ++l) {
      const double n = std::sqrt(std::max(0.0, m[i][i][l]));
      norm_sum[l] += n;
      inverse_norm[i][l] = (n > 0.0 ? 1.0 : 0.0) * (1.0 / std::max(n, 1e-300));
    }
  for (int l = 0; l < W; ++l) {
    r.min_cos[l] = -1.0;  // running maximum of the cosines
    r.max_cos[l] = 1.0;   // running minimum
  }
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      for (int l = 0; l < W; ++l) {
        // Written as selects (no std::clamp/min references) so that the loop vectorises.
        const double s = inverse_norm[i][l] * inverse_norm[j][l];
        double c = s > 0.0 ? -m[i][j][l] * s : 1.0;
        c = c < -1.0 ? -1.0 : c;
        c = c > 1.0 ? 1.0 : c;
        r.max_cos[l] = c < r.max_cos[l] ? c : r.max_cos[l];
        r.min_cos[l] = c > r.min_cos[l] ? c : r.min_cos[l];
      }
  for (int l = 0; l < W; ++l) {
    const double det_g = det[l] * det[l];
    const double denominator = norm_sum[l] * std::sqrt(std::max(0.0, m[1][0][l]));
    const double ok = (det_g > 0.0) & (denominator > 0.0) ? 1.0 : 0.0;
    r.radius_ratio[l] = ok * std::min(1.0, 6.0 * det_g / std::max(denominator, 1e-300));
  }
}

}  // namespace amesh::detail
