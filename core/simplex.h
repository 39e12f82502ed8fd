// Geometry of one simplex, written once for a p-simplex (k = p+1 vertices) in R^d.
//
// Everything is derived from the edge vectors e_i = v_i - v_0 (i = 1..p) and their Gram matrix
// G = E^T E. The adjugate of G, extended by one row/column so that rows sum to zero (index 0
// stands for vertex 0), is proportional to the Gram matrix of the barycentric gradients:
// grad(l_i) . grad(l_j) = M_ij / det G. From M follow, with no per-dimension code:
//   - the interior (dihedral) angle between the faces opposite i and j: cos = -M_ij / sqrt(M_ii M_jj)
//     (p = 2: the angle at the third vertex; p = 3: the dihedral angle at the opposite edge),
//   - the inradius r = sqrt(det G) / sum_i sqrt(M_ii),
//   - the circumradius R^2 = b^T adj(G) b / (4 det G) with b_i = |e_i|^2.
// The adjugate stays meaningful for degenerate simplices (a flat triangle gets 0/0/180 degrees).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace amesh::simplex {

template <int D>
using Vec = std::array<double, D>;

template <int D>
inline double dot(const Vec<D>& a, const Vec<D>& b) {
  double s = 0.0;
  for (int i = 0; i < D; ++i) s += a[i] * b[i];
  return s;
}

template <int D>
inline Vec<D> sub(const Vec<D>& a, const Vec<D>& b) {
  Vec<D> r{};
  for (int i = 0; i < D; ++i) r[i] = a[i] - b[i];
  return r;
}

constexpr int factorial(int n) { return n <= 1 ? 1 : n * factorial(n - 1); }
constexpr int edge_count(int p) { return p * (p + 1) / 2; }

// Pairs (i, j), i < j, of the k = p+1 vertices in lexicographic order: the edges of the simplex,
// and also the pairs of faces (face i is opposite vertex i) that meet in an interior angle.
template <int P>
constexpr std::array<std::array<int, 2>, edge_count(P)> vertex_pairs() {
  std::array<std::array<int, 2>, edge_count(P)> pairs{};
  int n = 0;
  for (int i = 0; i <= P; ++i)
    for (int j = i + 1; j <= P; ++j) pairs[n++] = {i, j};
  return pairs;
}

template <int N>
using Matrix = std::array<std::array<double, N>, N>;

template <int N>
inline double determinant(const Matrix<N>& m) {
  if constexpr (N == 1) {
    return m[0][0];
  } else if constexpr (N == 2) {
    return m[0][0] * m[1][1] - m[0][1] * m[1][0];
  } else {
    static_assert(N == 3);
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  }
}

// Adjugate of a symmetric matrix.
template <int N>
inline Matrix<N> adjugate_symmetric(const Matrix<N>& m) {
  Matrix<N> a{};
  if constexpr (N == 1) {
    a[0][0] = 1.0;
  } else if constexpr (N == 2) {
    a[0][0] = m[1][1];
    a[1][1] = m[0][0];
    a[0][1] = a[1][0] = -m[0][1];
  } else {
    static_assert(N == 3);
    a[0][0] = m[1][1] * m[2][2] - m[1][2] * m[1][2];
    a[1][1] = m[0][0] * m[2][2] - m[0][2] * m[0][2];
    a[2][2] = m[0][0] * m[1][1] - m[0][1] * m[0][1];
    a[0][1] = a[1][0] = m[0][2] * m[1][2] - m[0][1] * m[2][2];
    a[0][2] = a[2][0] = m[0][1] * m[1][2] - m[0][2] * m[1][1];
    a[1][2] = a[2][1] = m[0][1] * m[0][2] - m[0][0] * m[1][2];
  }
  return a;
}

// The vertices of one simplex.
template <int P, int D>
using Vertices = std::array<Vec<D>, P + 1>;

template <int P, int D>
inline Vertices<P, D> load(const double* points, const int* ids) {
  Vertices<P, D> v;
  for (int i = 0; i <= P; ++i)
    for (int c = 0; c < D; ++c) v[i][c] = points[std::ptrdiff_t{ids[i]} * D + c];
  return v;
}

// Signed p-measure (length, area, volume) when p = d, unsigned otherwise.
template <int P, int D>
inline double signed_measure(const Vertices<P, D>& v) {
  static_assert(P >= 1 && P <= D);
  if constexpr (P == D) {
    Matrix<P> e{};
    for (int i = 0; i < P; ++i)
      for (int c = 0; c < D; ++c) e[i][c] = v[i + 1][c] - v[0][c];
    return determinant<P>(e) / factorial(P);
  } else {
    Matrix<P> g{};
    std::array<Vec<D>, P> e{};
    for (int i = 0; i < P; ++i) e[i] = sub<D>(v[i + 1], v[0]);
    for (int i = 0; i < P; ++i)
      for (int j = 0; j < P; ++j) g[i][j] = dot<D>(e[i], e[j]);
    return std::sqrt(std::max(0.0, determinant<P>(g))) / factorial(P);
  }
}

// Squared edge lengths in vertex_pairs<P>() order.
template <int P, int D>
inline std::array<double, edge_count(P)> squared_edge_lengths(const Vertices<P, D>& v) {
  constexpr auto pairs = vertex_pairs<P>();
  std::array<double, edge_count(P)> l{};
  for (std::size_t n = 0; n < pairs.size(); ++n) {
    const auto d = sub<D>(v[pairs[n][1]], v[pairs[n][0]]);
    l[n] = dot<D>(d, d);
  }
  return l;
}

// Normalisation of the shape quality so that the regular simplex scores 1:
// q = c_p * measure / l_rms^p with c_2 = 4/sqrt(3), c_3 = 6*sqrt(2).
template <int P>
constexpr double shape_normalisation() {
  if constexpr (P == 1) return 1.0;
  if constexpr (P == 2) return 2.3094010767585030580;  // 4 / sqrt(3)
  if constexpr (P == 3) return 8.4852813742385702928;  // 6 * sqrt(2)
}

// Shape quality: normalised measure / l_rms^p (signed where p = d).
template <int P, int D>
inline double shape_quality(const Vertices<P, D>& v) {
  const auto l2 = squared_edge_lengths<P, D>(v);
  double sum = 0.0;
  for (double x : l2) sum += x;
  const double rms2 = sum / static_cast<double>(edge_count(P));
  if (!(rms2 > 0.0)) return 0.0;
  double denom = rms2;
  if constexpr (P == 3) denom = rms2 * std::sqrt(rms2);
  return shape_normalisation<P>() * signed_measure<P, D>(v) / denom;
}

// Everything the quality measures and the classification need, from one pass over a simplex.
template <int P>
struct Analysis {
  double measure = 0.0;                           // signed where p = d
  std::array<double, edge_count(P)> edge_sq{};    // squared edge lengths, vertex_pairs order
  std::array<double, edge_count(P)> angle_cos{};  // cos of the interior angle between faces i, j
  double radius_ratio = 0.0;                      // p r_in / r_circ, unsigned; 0 when degenerate
  double det_g = 0.0;                             // det G = (p! measure)^2
  double bab = 0.0;                               // b^T adj(G) b: R^2 = bab / (4 det G)
  double norm_sum = 0.0;                          // sum_i sqrt(M_ii): r_in = sqrt(det G) / norm_sum
};

template <int P, int D>
[[gnu::always_inline]] inline Analysis<P> analyse(const Vertices<P, D>& v) {
  static_assert(P >= 2 && P <= D);
  Analysis<P> a;
  std::array<Vec<D>, P> e{};
  for (int i = 0; i < P; ++i) e[i] = sub<D>(v[i + 1], v[0]);
  Matrix<P> g{};
  for (int i = 0; i < P; ++i)
    for (int j = i; j < P; ++j) g[i][j] = g[j][i] = dot<D>(e[i], e[j]);
  if constexpr (P == D) {
    Matrix<P> em{};
    for (int i = 0; i < P; ++i) em[i] = e[i];
    a.measure = determinant<P>(em) / factorial(P);
  } else {
    a.measure = std::sqrt(std::max(0.0, determinant<P>(g))) / factorial(P);
  }
  // Edges: (0, j) is e_{j-1}; (i, j) with i >= 1 is e_{j-1} - e_{i-1}, computed directly (not
  // from G) so that short edges keep their relative precision.
  constexpr auto pairs = vertex_pairs<P>();
  for (std::size_t n = 0; n < pairs.size(); ++n) {
    const int i = pairs[n][0];
    const int j = pairs[n][1];
    if (i == 0) {
      a.edge_sq[n] = g[j - 1][j - 1];
    } else {
      const auto d = sub<D>(e[j - 1], e[i - 1]);
      a.edge_sq[n] = dot<D>(d, d);
    }
  }
  const Matrix<P> adj = adjugate_symmetric<P>(g);
  const double pm = a.measure * factorial(P);
  a.det_g = pm * pm;

  // Extended adjugate M (k x k): M_ij = adj_{i-1,j-1} for i,j >= 1; rows sum to zero.
  Matrix<P + 1> m{};
  double total = 0.0;
  for (int i = 1; i <= P; ++i) {
    double row = 0.0;
    for (int j = 1; j <= P; ++j) {
      m[i][j] = adj[i - 1][j - 1];
      row += m[i][j];
    }
    m[i][0] = m[0][i] = -row;
    total += row;
  }
  m[0][0] = total;

  std::array<double, P + 1> inverse_norm{};
  for (int i = 0; i <= P; ++i) {
    const double n = std::sqrt(std::max(0.0, m[i][i]));
    a.norm_sum += n;
    inverse_norm[i] = n > 0.0 ? 1.0 / n : 0.0;
  }
  for (std::size_t n = 0; n < pairs.size(); ++n) {
    const int i = pairs[n][0];
    const int j = pairs[n][1];
    const double s = inverse_norm[i] * inverse_norm[j];
    a.angle_cos[n] = s > 0.0 ? std::clamp(-m[i][j] * s, -1.0, 1.0) : 1.0;
  }
  for (int i = 0; i < P; ++i) {
    double row = 0.0;
    for (int j = 0; j < P; ++j) row += adj[i][j] * g[j][j];
    a.bab += g[i][i] * row;
  }
  // rho = p r_in / R = 2 p det G / (norm_sum sqrt(bab)).
  const double denominator = a.norm_sum * std::sqrt(std::max(0.0, a.bab));
  a.radius_ratio = a.det_g > 0.0 && denominator > 0.0 ? std::min(1.0, 2.0 * P * a.det_g / denominator) : 0.0;
  return a;
}

// Circumradius (+inf for a degenerate simplex).
template <int P>
inline double circumradius(const Analysis<P>& a) {
  return a.det_g > 0.0 ? std::sqrt(std::max(0.0, a.bab) / (4.0 * a.det_g)) : HUGE_VAL;
}

// Inradius.
template <int P>
inline double inradius(const Analysis<P>& a) {
  return a.norm_sum > 0.0 ? std::sqrt(a.det_g) / a.norm_sum : 0.0;
}

// Radius ratio p * r_in / r_circ: 1 for the regular simplex, 0 for a degenerate one.
template <int P>
inline double radius_ratio(const Analysis<P>& a) {
  return a.radius_ratio;
}

// Shape quality from an analysis (the same value as shape_quality).
template <int P>
inline double shape_quality(const Analysis<P>& a) {
  double sum = 0.0;
  for (double x : a.edge_sq) sum += x;
  const double rms2 = sum / static_cast<double>(edge_count(P));
  if (!(rms2 > 0.0)) return 0.0;
  const double denom = P == 3 ? rms2 * std::sqrt(rms2) : rms2;
  return shape_normalisation<P>() * a.measure / denom;
}

}  // namespace amesh::simplex
