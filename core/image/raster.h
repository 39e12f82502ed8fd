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

// Calls span(row, x0, x1, l0, l1, d0, d1) for every row of the width x height grid in which the
// closed triangle (a, b, c) covers pixel centres, rows in [row_begin, row_end) only: the centres
// x0..x1 of that row are exactly the covered ones, l0/l1 are the barycentric coordinates of a and b
// at centre x0 and d0/d1 their steps per pixel (l2 = 1 - l0 - l1). Corners are snapped to 1/256 of
// a pixel and the inside test is done in integers, so a centre on an edge shared by two triangles
// counts for both, and none is lost between them. Degenerate triangles, and corners that are not
// finite or lie more than 2^20 pixels out, give no spans.
constexpr int kSubpixelBits = 8;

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
  constexpr double kScale = 1 << kSubpixelBits;
  constexpr double kLimit = 1048576.0;  // 2^20 pixels: keeps every product and sum below 2^62
  constexpr std::int64_t kHalf = std::int64_t{1} << (kSubpixelBits - 1);
  const RasterPoint in[3] = {a, b, c};
  std::int64_t X[3], Y[3];
  for (int k = 0; k < 3; ++k) {
    if (!(std::fabs(in[k].x) <= kLimit && std::fabs(in[k].y) <= kLimit)) return;
    const double sx = in[k].x * kScale, sy = in[k].y * kScale;
    X[k] = static_cast<std::int64_t>(sx + (sx >= 0 ? 0.5 : -0.5));
    Y[k] = static_cast<std::int64_t>(sy + (sy >= 0 ? 0.5 : -0.5));
  }
  std::int64_t area = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
  if (area == 0) return;
  const std::int64_t sign = area > 0 ? 1 : -1;
  area *= sign;
  // Edge k lies opposite corner k: E_k(X, Y) = A_k X + B_k Y + C_k, positive inside, E_k / area the
  // barycentric coordinate of corner k. At the centre of pixel (x, row): E_k = ax_k x + e_k(row).
  std::int64_t ax[3], ay[3], e0[3];
  for (int k = 0; k < 3; ++k) {
    const int p = (k + 1) % 3, q = (k + 2) % 3;
    const std::int64_t A = -(Y[q] - Y[p]) * sign, B = (X[q] - X[p]) * sign;
    ax[k] = A << kSubpixelBits;                       // per pixel along a row
    ay[k] = B << kSubpixelBits;                       // per row
    e0[k] = A * (kHalf - X[p]) + B * (kHalf - Y[p]);  // at the centre of pixel (0, 0)
  }
  // Rows whose centres lie within the triangle's vertical extent.
  // (Arithmetic right shifts: floor division by the subpixel unit, also for negative values.)
  const std::int64_t ymin = std::min({Y[0], Y[1], Y[2]}), ymax = std::max({Y[0], Y[1], Y[2]});
  const std::int64_t first = -((kHalf - ymin) >> kSubpixelBits);  // ceil((ymin - half) / unit)
  const std::int64_t last = (ymax - kHalf) >> kSubpixelBits;
  const int y0 = static_cast<int>(std::max<std::int64_t>({first, 0, row_begin}));
  const int y1 = static_cast<int>(
      std::min<std::int64_t>({last, static_cast<std::int64_t>(height) - 1, static_cast<std::int64_t>(row_end) - 1}));
  if (y0 > y1 || width <= 0) return;
  double inv_ax[3];
  for (int k = 0; k < 3; ++k) inv_ax[k] = ax[k] != 0 ? 1.0 / static_cast<double>(ax[k]) : 0.0;
  const double inv_area = 1.0 / static_cast<double>(area);
  const double d0 = static_cast<double>(ax[0]) * inv_area, d1 = static_cast<double>(ax[1]) * inv_area;
  for (int row = y0; row <= y1; ++row) {
    std::int64_t lo = 0, hi = width - 1;
    std::int64_t e[3];
    bool empty = false;
    for (int k = 0; k < 3; ++k) {
      e[k] = e0[k] + ay[k] * row;
      // E_k(x) = ax x + e >= 0: a lower bound on x when ax > 0, an upper one when ax < 0. The
      // floating-point estimate is within a hair of the exact bound (every value is far below
      // 2^53), so one exact integer test on each side corrects it, without branches. An estimate
      // clamped to the row (-1 or width) may be off by more, but then the bound lies beyond the
      // row and the clamped value decides the same.
      if (ax[k] > 0) {
        std::int64_t x =
            fast_ceil(std::clamp(-static_cast<double>(e[k]) * inv_ax[k], -1.0, static_cast<double>(width)));
        x += ax[k] * x + e[k] < 0;
        x -= ax[k] * (x - 1) + e[k] >= 0;
        lo = std::max(lo, x);
      } else if (ax[k] < 0) {
        std::int64_t x =
            fast_floor(std::clamp(-static_cast<double>(e[k]) * inv_ax[k], -1.0, static_cast<double>(width)));
        x -= ax[k] * x + e[k] < 0;
        x += ax[k] * (x + 1) + e[k] >= 0;
        hi = std::min(hi, x);
      } else if (e[k] < 0) {
        empty = true;
      }
    }
    if (empty || lo > hi) continue;
    const double l0 = static_cast<double>(ax[0] * lo + e[0]) * inv_area;
    const double l1 = static_cast<double>(ax[1] * lo + e[1]) * inv_area;
    span(row, static_cast<int>(lo), static_cast<int>(hi), l0, l1, d0, d1);
  }
}

// Calls visit(x, row, l0, l1, l2) for every pixel centre of the grid that lies in the closed
// triangle (a, b, c), with the barycentric coordinates of the centre.
template <class Visit>
void rasterize_triangle(RasterPoint a, RasterPoint b, RasterPoint c, int width, int height, Visit&& visit,
                        int row_begin = 0, int row_end = std::numeric_limits<int>::max()) {
  rasterize_spans(
      a, b, c, width, height,
      [&](int row, int x0, int x1, double l0, double l1, double d0, double d1) {
        for (int x = x0; x <= x1; ++x, l0 += d0, l1 += d1) visit(x, row, l0, l1, 1.0 - l0 - l1);
      },
      row_begin, row_end);
}

}  // namespace amesh::image
