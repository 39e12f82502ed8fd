#include "core/volume/voxel_raster.h"

#include "core/errors.h"
#include "core/topology.h"

namespace amesh::volume::detail {

std::vector<RasterCell> raster_cells(const Volume& grid, const Mesh& mesh) {
  const auto& o = grid.origin;
  const auto& h = grid.spacing;
  std::vector<RasterCell> cells(mesh.cell_count());
  parallel_for_chunks(mesh.cell_count(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c) {
      std::array<std::array<double, 3>, 4> p;
      for (std::size_t k = 0; k < 4; ++k)
        for (std::size_t d = 0; d < 3; ++d)
          p[k][d] = mesh.points[3 * static_cast<std::size_t>(mesh.cells[4 * c + k]) + d];
      double m[3][3];
      for (std::size_t d = 0; d < 3; ++d)
        for (std::size_t k = 0; k < 3; ++k) m[d][k] = p[k + 1][d] - p[0][d];
      const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                         m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                         m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
      RasterCell& cell = cells[c];
      cell.p0 = p[0];
      if (!(std::abs(det) > 0)) continue;
      cell.inv[0][0] = (m[1][1] * m[2][2] - m[1][2] * m[2][1]) / det;
      cell.inv[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det;
      cell.inv[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det;
      cell.inv[1][0] = (m[1][2] * m[2][0] - m[1][0] * m[2][2]) / det;
      cell.inv[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det;
      cell.inv[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det;
      cell.inv[2][0] = (m[1][0] * m[2][1] - m[1][1] * m[2][0]) / det;
      cell.inv[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det;
      cell.inv[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det;
      std::array<std::int64_t, 3> lo{}, hi{};
      bool off = false;
      for (std::size_t d = 0; d < 3; ++d) {
        double a = p[0][d], b = p[0][d];
        for (std::size_t k = 1; k < 4; ++k) {
          a = std::min(a, p[k][d]);
          b = std::max(b, p[k][d]);
        }
        // Clamped in floating point first: a cell far off the grid (or a NaN) stays empty.
        const double top = static_cast<double>(grid.dims[d] - 1);
        const double first = std::ceil((a - o[d]) / h[d]), last = std::floor((b - o[d]) / h[d]);
        if (!(first <= top && last >= 0)) {
          off = true;
          break;
        }
        lo[d] = static_cast<std::int64_t>(std::max(0.0, first));
        hi[d] = static_cast<std::int64_t>(std::min(top, last));
      }
      if (off) continue;
      cell.lo = lo;
      cell.hi = hi;
    }
  });
  return cells;
}

Mesh keep_labelled_cells(Mesh mesh, const Volume& codes, std::size_t& dropped) {
  const std::size_t cells = mesh.cell_count();
  std::vector<std::uint32_t> region(cells);
  parallel_for_chunks(cells, [&](std::size_t b, std::size_t e) {
    for (std::size_t c = b; c < e; ++c) {
      std::array<std::int64_t, 3> at{};
      for (std::size_t a = 0; a < 3; ++a) {
        double s = 0;
        for (std::size_t k = 0; k < 4; ++k) s += mesh.points[3 * static_cast<std::size_t>(mesh.cells[4 * c + k]) + a];
        const double x = std::round((s / 4 - codes.origin[a]) / codes.spacing[a]);
        at[a] = static_cast<std::int64_t>(std::clamp(x, 0.0, static_cast<double>(codes.dims[a] - 1)));
      }
      const std::size_t v = codes.index(at[0], at[1], at[2]);
      region[c] = codes.type == VoxelType::U8 ? codes.bytes[v] : code_value(codes.at(v));
    }
  });
  Mesh kept;
  kept.dimension = 3;
  kept.cell_dimension = 3;
  kept.points = std::move(mesh.points);
  dropped = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    if (!region[c]) {
      ++dropped;
      continue;
    }
    kept.cells.insert(kept.cells.end(), mesh.cells.begin() + static_cast<std::ptrdiff_t>(4 * c),
                      mesh.cells.begin() + static_cast<std::ptrdiff_t>(4 * c + 4));
    kept.regions.push_back(static_cast<Index>(region[c]));
  }
  if (kept.cells.empty())
    throw InvalidArgumentError(codes.source + ": every tetrahedron's centroid lies outside the meshed voxels");
  return dropped ? compact_vertices(kept) : kept;
}

}  // namespace amesh::volume::detail
