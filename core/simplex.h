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
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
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
  double measure = 0.0;                             // signed where p = d
  std::array<double, edge_count(P)> edge_sq{};      // squared edge lengths, vertex_pairs order
  std::array<double, edge_count(P)> angle_cos{};    // cos of the interior angle between faces i, j
  double inradius = 0.0;
  double circumradius = 0.0;                        // +inf for degenerate simplices
};

template <int P, int D>
inline Analysis<P> analyse(const Vertices<P, D>& v) {
  static_assert(P >= 2 && P <= D);
  Analysis<P> a;
  a.measure = signed_measure<P, D>(v);
  a.edge_sq = squared_edge_lengths<P, D>(v);

  std::array<Vec<D>, P> e{};
  for (int i = 0; i < P; ++i) e[i] = sub<D>(v[i + 1], v[0]);
  Matrix<P> g{};
  for (int i = 0; i < P; ++i)
    for (int j = i; j < P; ++j)
      g[i][j] = g[j][i] = dot<D>(e[i], e[j]);
  const Matrix<P> adj = adjugate_symmetric<P>(g);
  // det G = (p! measure)^2, computed from the measure for accuracy when p = d.
  const double pm = a.measure * factorial(P);
  const double det_g = pm * pm;

  // Extended adjugate M (k x k): M_ij = adj_{i-1,j-1} for i,j >= 1; rows sum to zero.
  Matrix<P + 1> m{};
  double total = 0.0;
  for (int i = 1; i <= P; ++i) {
    double row = 0.0;
    for (int j = 1; j <= P; ++j) {
      const double x = adj[i - 1][j - 1];
      m[i][j] = x;
      row += x;
    }
    m[i][0] = m[0][i] = -row;
    total += row;
  }
  m[0][0] = total;

  std::array<double, P + 1> norm{};
  double norm_sum = 0.0;
  for (int i = 0; i <= P; ++i) {
    norm[i] = std::sqrt(std::max(0.0, m[i][i]));
    norm_sum += norm[i];
  }
  constexpr auto pairs = vertex_pairs<P>();
  for (std::size_t n = 0; n < pairs.size(); ++n) {
    const auto i = pairs[n][0];
    const auto j = pairs[n][1];
    const double nn = norm[i] * norm[j];
    a.angle_cos[n] = nn > 0.0 ? std::clamp(-m[i][j] / nn, -1.0, 1.0) : 1.0;
  }
  a.inradius = norm_sum > 0.0 ? std::sqrt(det_g) / norm_sum : 0.0;

  double bab = 0.0;
  std::array<double, P> b{};
  for (int i = 0; i < P; ++i) b[i] = g[i][i];
  for (int i = 0; i < P; ++i)
    for (int j = 0; j < P; ++j) bab += b[i] * adj[i][j] * b[j];
  a.circumradius = det_g > 0.0 ? std::sqrt(std::max(0.0, bab) / (4.0 * det_g)) : HUGE_VAL;
  return a;
}

// Radius ratio p * r_in / r_circ: 1 for the regular simplex, 0 for a degenerate one.
template <int P>
inline double radius_ratio(const Analysis<P>& a) {
  if (!(a.circumradius < HUGE_VAL) || a.circumradius <= 0.0) return 0.0;
  return P * a.inradius / a.circumradius;
}

}  // namespace amesh::simplex
