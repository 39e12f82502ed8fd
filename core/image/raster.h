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

// floor and ceil without a libm call (x86-64's baseline has no rounding instruction).
inline int fast_floor(double x) {
  const int i = static_cast<int>(x);
  return i - (x < i);
}
inline int fast_ceil(double x) {
  const int i = static_cast<int>(x);
  return i + (x > i);
}

template <class Span>
void rasterize_spans(RasterPoint a, RasterPoint b, RasterPoint c, int width, int height, Span&& span, int row_begin = 0,
                     int row_end = std::numeric_limits<int>::max()) {
  const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (!(std::fabs(area) > 0.0)) return;
  const double inv = 1.0 / area;
  // Corners by height: top, middle, bottom. A row's span lies between the long edge (top to
  // bottom) and one of the two short edges.
  RasterPoint v[3] = {a, b, c};
  if (v[1].y < v[0].y) std::swap(v[0], v[1]);
  if (v[2].y < v[1].y) std::swap(v[1], v[2]);
  if (v[1].y < v[0].y) std::swap(v[0], v[1]);
  if (!(v[0].y <= v[2].y)) return;  // NaN coordinates
  const int y0 = std::max(std::max(0, row_begin), fast_ceil(v[0].y - 0.5));
  const int y1 = std::min(std::min(height, row_end) - 1, fast_floor(v[2].y - 0.5));
  auto slope = [](const RasterPoint& p, const RasterPoint& q) { return q.y != p.y ? (q.x - p.x) / (q.y - p.y) : 0.0; };
  const double s_long = slope(v[0], v[2]), s_top = slope(v[0], v[1]), s_bottom = slope(v[1], v[2]);
  const double d0 = (b.y - c.y) * inv, d1 = (c.y - a.y) * inv;  // steps of l0, l1 per pixel
  for (int row = y0; row <= y1; ++row) {
    const double py = row + 0.5;
    const double x_long = v[0].x + (py - v[0].y) * s_long;
    double x_short;
    if (py < v[1].y) {
      x_short = v[0].y == v[1].y ? std::min(v[0].x, v[1].x) : v[0].x + (py - v[0].y) * s_top;
    } else {
      x_short = v[1].y == v[2].y ? std::max(v[1].x, v[2].x) : v[1].x + (py - v[1].y) * s_bottom;
    }
    double lo = std::min(x_long, x_short), hi = std::max(x_long, x_short);
    if (v[0].y == v[1].y && py <= v[1].y) {  // flat top row
      lo = std::min({lo, v[0].x, v[1].x});
      hi = std::max({hi, v[0].x, v[1].x});
    }
    if (v[1].y == v[2].y && py >= v[1].y) {  // flat bottom row
      lo = std::min({lo, v[1].x, v[2].x});
      hi = std::max({hi, v[1].x, v[2].x});
    }
    // Centres within a hair of the span's ends are candidates too; the barycentric test decides.
    const double slack = 1e-7 * (1.0 + std::fabs(lo) + std::fabs(hi));
    const int x0 = std::max(0, fast_ceil(lo - 0.5 - slack));
    const int x1 = std::min(width - 1, fast_floor(hi - 0.5 + slack));
    if (x0 > x1) continue;
    const double px0 = x0 + 0.5;
    // From differences to the corners, which keeps them accurate far from the origin.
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
