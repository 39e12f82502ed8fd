// Internal to core/volume: which voxel centres lie in which tetrahedron. One rasteriser for every
// measure that probes a mesh at the voxel centres (label_fidelity's Dice, the thesis method's PSNR).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/mesh.h"
#include "core/parallel.h"
#include "core/volume/volume.h"

namespace amesh::volume::detail {

// A region code read as a double (an integer image's voxel), as an unsigned code: through a
// 64-bit integer, so a negative value (a signed image given directly) is a defined, if odd, code.
inline std::uint32_t code_value(double x) {
  return static_cast<std::uint32_t>(static_cast<std::int64_t>(std::isfinite(x) ? std::clamp(x, -9e18, 9e18) : 0.0));
}

// A tetrahedron's barycentric map (x -> the coordinates of vertices 1..3 of x - p0) and its
// bounding box in voxel indices (empty, lo > hi, for a degenerate cell or one off the grid).
struct RasterCell {
  std::array<double, 3> p0{};
  double inv[3][3]{};
  std::array<std::int64_t, 3> lo{0, 0, 0}, hi{-1, -1, -1};
};

// The cells of `mesh` (tetrahedra in 3D) against the voxel grid of `grid` (its dims, spacing, origin).
std::vector<RasterCell> raster_cells(const Volume& grid, const Mesh& mesh);

// Calls visit(cell, voxel, l1, l2, l3) for every voxel centre inside every cell (barycentric
// coordinates l1..l3 of vertices 1..3, l0 = 1 - l1 - l2 - l3; a small tolerance keeps centres on a
// face in both cells), cells in order. Slabs of z run in parallel: visit may write the voxel's own
// slot without a lock, but nothing shared.
template <class Visit>
void scan_cells(const Volume& grid, const std::vector<RasterCell>& cells, Visit&& visit) {
  const auto& o = grid.origin;
  const auto& h = grid.spacing;
  parallel_for_chunks(
      static_cast<std::size_t>(grid.dims[2]),
      [&](std::size_t k0, std::size_t k1) {
        constexpr double kTolerance = -1e-12;
        for (std::size_t c = 0; c < cells.size(); ++c) {
          const RasterCell& cell = cells[c];
          const std::int64_t klo = std::max<std::int64_t>(cell.lo[2], static_cast<std::int64_t>(k0));
          const std::int64_t khi = std::min<std::int64_t>(cell.hi[2], static_cast<std::int64_t>(k1) - 1);
          if (klo > khi || cell.lo[0] > cell.hi[0] || cell.lo[1] > cell.hi[1]) continue;
          for (std::int64_t k = klo; k <= khi; ++k)
            for (std::int64_t j = cell.lo[1]; j <= cell.hi[1]; ++j) {
              const double y = o[1] + static_cast<double>(j) * h[1] - cell.p0[1];
              const double z = o[2] + static_cast<double>(k) * h[2] - cell.p0[2];
              // Along the row every barycentric coordinate is affine in x: the cell's interval of
              // the row, widened by a voxel for rounding; each candidate is then tested as is.
              double xlo = -HUGE_VAL, xhi = HUGE_VAL;
              double c0 = 1, b0 = 0;
              bool empty = false;
              auto bound = [&](double at0, double b) {
                if (b > 0)
                  xlo = std::max(xlo, (kTolerance - at0) / b);
                else if (b < 0)
                  xhi = std::min(xhi, (kTolerance - at0) / b);
                else if (at0 < kTolerance)
                  empty = true;
              };
              for (int m = 0; m < 3; ++m) {
                const double at0 = cell.inv[m][1] * y + cell.inv[m][2] * z;
                bound(at0, cell.inv[m][0]);
                c0 -= at0;
                b0 -= cell.inv[m][0];
              }
              bound(c0, b0);
              if (empty || !(xlo <= xhi)) continue;
              const double ilo = std::floor((xlo + cell.p0[0] - o[0]) / h[0]) - 1;
              const double ihi = std::ceil((xhi + cell.p0[0] - o[0]) / h[0]) + 1;
              // Clamped in floating point before the conversion (a nearly flat cell's bounds may
              // be infinite).
              const double lo = static_cast<double>(cell.lo[0]), hi = static_cast<double>(cell.hi[0]);
              const auto first = static_cast<std::int64_t>(ilo > lo ? std::min(ilo, hi + 1) : lo);
              const auto last = static_cast<std::int64_t>(ihi < hi ? std::max(ihi, lo - 1) : hi);
              for (std::int64_t i = first; i <= last; ++i) {
                const double x = o[0] + static_cast<double>(i) * h[0] - cell.p0[0];
                const double l1 = cell.inv[0][0] * x + cell.inv[0][1] * y + cell.inv[0][2] * z;
                const double l2 = cell.inv[1][0] * x + cell.inv[1][1] * y + cell.inv[1][2] * z;
                const double l3 = cell.inv[2][0] * x + cell.inv[2][1] * y + cell.inv[2][2] * z;
                if (l1 < kTolerance || l2 < kTolerance || l3 < kTolerance || 1 - l1 - l2 - l3 < kTolerance) continue;
                visit(c, grid.index(i, j, k), l1, l2, l3);
              }
            }
        }
      },
      4);
}

// The tetrahedra of `mesh` in the image's labels: each cell's region the code of the voxel nearest
// its centroid (`codes`: an integer image, 0 outside); cells of code 0 are dropped (counted in
// `dropped`) and vertices no cell uses with them. Throws InvalidArgumentError when no cell is left.
Mesh keep_labelled_cells(Mesh mesh, const Volume& codes, std::size_t& dropped);

}  // namespace amesh::volume::detail
