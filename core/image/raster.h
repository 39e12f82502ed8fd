// Scan conversion of triangles over a pixel grid: which pixel centres a triangle covers, with the
// barycentric coordinates of each centre. Used for the fidelity measure, the triangles' mean colours
// and `amesh render`.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace amesh::image {

// A 2D point in raster space: pixel (x, row) has its centre at (x + 0.5, row + 0.5).
struct RasterPoint {
  double x = 0.0;
  double y = 0.0;
};

// Calls visit(x, row, l0, l1, l2) for every pixel centre of the width x height grid that lies in
// the closed triangle (a, b, c); l are the barycentric coordinates of the centre. Degenerate
// triangles cover nothing.
template <class Visit>
void rasterize_triangle(RasterPoint a, RasterPoint b, RasterPoint c, int width, int height, Visit&& visit) {
  const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (!(std::fabs(area) > 0.0)) return;
  const double inv = 1.0 / area;
  const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({a.y, b.y, c.y}) - 0.5)));
  const int y1 = std::min(height - 1, static_cast<int>(std::floor(std::max({a.y, b.y, c.y}) - 0.5)));
  const RasterPoint v[3] = {a, b, c};
  // Relative tolerance so that centres on a shared edge count for both triangles despite rounding.
  constexpr double eps = -1e-9;
  for (int row = y0; row <= y1; ++row) {
    const double py = row + 0.5;
    // The row's span: where the line y = py crosses the triangle's edges (so that long thin
    // triangles cost their area, not their bounding box).
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int e = 0; e < 3; ++e) {
      const RasterPoint& p = v[e];
      const RasterPoint& q = v[(e + 1) % 3];
      if ((p.y - py) * (q.y - py) > 0) continue;
      if (p.y == q.y) {
        lo = std::min({lo, p.x, q.x});
        hi = std::max({hi, p.x, q.x});
      } else {
        const double x = p.x + (q.x - p.x) * (py - p.y) / (q.y - p.y);
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
    if (!(lo <= hi)) continue;
    // One pixel of slack on each side; the barycentric test decides.
    const int x0 = std::max(0, static_cast<int>(std::ceil(lo - 0.5)) - 1);
    const int x1 = std::min(width - 1, static_cast<int>(std::floor(hi - 0.5)) + 1);
    // Barycentric coordinates are linear along the row: step them.
    const double px0 = x0 + 0.5;
    double l0 = ((b.x - px0) * (c.y - py) - (b.y - py) * (c.x - px0)) * inv;
    double l1 = ((c.x - px0) * (a.y - py) - (c.y - py) * (a.x - px0)) * inv;
    const double d0 = (b.y - c.y) * inv, d1 = (c.y - a.y) * inv;
    for (int x = x0; x <= x1; ++x, l0 += d0, l1 += d1) {
      const double l2 = 1.0 - l0 - l1;
      if (l0 >= eps && l1 >= eps && l2 >= eps) visit(x, row, l0, l1, l2);
    }
  }
}

}  // namespace amesh::image
