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

// Calls span(row, x0, x1, l0, l1, d0, d1) for every row of the width x height grid whose pixel
// centres the triangle (a, b, c) may cover, rows in [row_begin, row_end) only: centres x0..x1 are
// candidates, l0/l1 are the barycentric coordinates of a and b at centre x0 and d0/d1 their steps
// per pixel (l2 = 1 - l0 - l1). A centre is inside when all three are >= kRasterEps. Degenerate
// triangles give no spans.
constexpr double kRasterEps = -1e-9;  // centres on a shared edge count for both triangles

template <class Span>
void rasterize_spans(RasterPoint a, RasterPoint b, RasterPoint c, int width, int height, Span&& span, int row_begin = 0,
                     int row_end = std::numeric_limits<int>::max()) {
  const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (!(std::fabs(area) > 0.0)) return;
  const double inv = 1.0 / area;
  const int y0 = std::max(std::max(0, row_begin), static_cast<int>(std::ceil(std::min({a.y, b.y, c.y}) - 0.5)));
  const int y1 = std::min(std::min(height, row_end) - 1, static_cast<int>(std::floor(std::max({a.y, b.y, c.y}) - 0.5)));
  const RasterPoint v[3] = {a, b, c};
  double slope[3];  // dx/dy of each edge (unused for horizontal edges)
  for (int e = 0; e < 3; ++e) {
    const RasterPoint& p = v[e];
    const RasterPoint& q = v[(e + 1) % 3];
    slope[e] = p.y != q.y ? (q.x - p.x) / (q.y - p.y) : 0.0;
  }
  const double d0 = (b.y - c.y) * inv, d1 = (c.y - a.y) * inv;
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
        const double x = p.x + (py - p.y) * slope[e];
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
    if (!(lo <= hi)) continue;
    // Centres within a hair of the span's ends are candidates too; the barycentric test decides.
    const double slack = 1e-7 * (1.0 + std::fabs(lo) + std::fabs(hi));
    const int x0 = std::max(0, static_cast<int>(std::ceil(lo - 0.5 - slack)));
    const int x1 = std::min(width - 1, static_cast<int>(std::floor(hi - 0.5 + slack)));
    if (x0 > x1) continue;
    const double px0 = x0 + 0.5;
    const double l0 = ((b.x - px0) * (c.y - py) - (b.y - py) * (c.x - px0)) * inv;
    const double l1 = ((c.x - px0) * (a.y - py) - (c.y - py) * (a.x - px0)) * inv;
    span(row, x0, x1, l0, l1, d0, d1);
  }
}

// Calls visit(x, row, l0, l1, l2) for every pixel centre of the grid that lies in the closed
// triangle (a, b, c), with the barycentric coordinates of the centre.
template <class Visit>
void rasterize_triangle(RasterPoint a, RasterPoint b, RasterPoint c, int width, int height, Visit&& visit, int row_begin = 0,
                        int row_end = std::numeric_limits<int>::max()) {
  rasterize_spans(
      a, b, c, width, height,
      [&](int row, int x0, int x1, double l0, double l1, double d0, double d1) {
        for (int x = x0; x <= x1; ++x, l0 += d0, l1 += d1) {
          const double l2 = 1.0 - l0 - l1;
          if (l0 >= kRasterEps && l1 >= kRasterEps && l2 >= kRasterEps) visit(x, row, l0, l1, l2);
        }
      },
      row_begin, row_end);
}

}  // namespace amesh::image
