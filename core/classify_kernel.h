// Per-cell classification kernel shared by classify_cells and evaluate_cells (internal header).
#pragma once

#include <algorithm>
#include <cmath>

#include "core/classify.h"
#include "core/fast_math.h"
#include "core/simplex.h"

namespace amesh::detail {

// 1 - x/y with x/y := 0 when y is 0 (DOMAIN.md: ratios with a zero denominator are 0).
inline double one_minus_ratio(double x, double y) { return 1.0 - (y > 0.0 ? x / y : 0.0); }

struct CellShapeClass {
  CellClass cell_class = CellClass::Round;
  float degree = 0.0f;
  bool degenerate = false;
};

[[gnu::always_inline]] inline CellShapeClass classify_tetrahedron(const simplex::Analysis<3>& a) {
  CellShapeClass out;
  out.degenerate = a.measure == 0.0;
  const double rho = simplex::radius_ratio<3>(a);
  if (rho >= 0.5) {
    out.cell_class = CellClass::Round;
    out.degree = static_cast<float>(100.0 * std::min(rho, 1.0));
    return out;
  }
  std::array<double, 6> l{};
  for (int i = 0; i < 6; ++i) l[i] = std::sqrt(a.edge_sq[i]);
  // Edges in vertex_pairs order: 01 02 03 12 13 23. Face opposite vertex i uses the edges
  // that do not touch i.
  static constexpr int face_edges[4][3] = {{3, 4, 5}, {1, 2, 5}, {0, 2, 4}, {0, 1, 3}};
  bool dagger_face = false;
  for (const auto& f : face_edges) {
    const ClassAndDegree t = classify_triangle(l[f[0]], l[f[1]], l[f[2]]);
    if (t.cell_class == CellClass::Dagger && t.degree >= 50.0f) {
      dagger_face = true;
      break;
    }
  }
  auto pick = [&out](std::initializer_list<std::pair<CellClass, double>> candidates) {
    double best = -1.0;
    for (const auto& [cls, degree] : candidates) {
      if (degree > best) {
        best = degree;
        out.cell_class = cls;
      }
    }
    out.degree = static_cast<float>(100.0 * std::clamp(best, 0.0, 1.0));
  };
  if (dagger_face) {
    std::sort(l.begin(), l.end());
    pick({{CellClass::Wedge, one_minus_ratio(l[0], l[1])},
          {CellClass::Slat, one_minus_ratio(l[1], l[2])},
          {CellClass::Needle, one_minus_ratio(l[2], l[3])}});
  } else {
    std::array<double, 6> d{};
    acos_many(a.angle_cos.data(), d.data(), 6);
    std::sort(d.begin(), d.end());
    pick({{CellClass::Spindle, one_minus_ratio(d[0], d[1])},
          {CellClass::Spade, one_minus_ratio(d[1], d[2])},
          {CellClass::Cap, one_minus_ratio(d[2], d[3])},
          {CellClass::Sliver, one_minus_ratio(d[3], d[4])}});
  }
  return out;
}

template <int P, int D>
inline CellShapeClass classify_simplex(const simplex::Vertices<P, D>& v, const simplex::Analysis<P>& a) {
  if constexpr (P == 3) {
    (void)v;
    return classify_tetrahedron(a);
  } else {
    const ClassAndDegree t =
        classify_triangle(std::sqrt(a.edge_sq[0]), std::sqrt(a.edge_sq[1]), std::sqrt(a.edge_sq[2]));
    return CellShapeClass{t.cell_class, t.degree, a.measure == 0.0};
  }
}

}  // namespace amesh::detail
