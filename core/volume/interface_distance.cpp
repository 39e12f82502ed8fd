#include "core/volume/interface_distance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>

#include "core/errors.h"
#include "core/parallel.h"
#include "core/topology.h"

namespace amesh::volume {
namespace {

// Distance from p to the axis-aligned square of the voxel face between voxel `a` and its
// neighbour along `axis` (+1), in physical units.
double to_face(const Volume& v, const std::array<double, 3>& p, const std::array<std::int64_t, 3>& a, int axis) {
  double d2 = 0;
  for (int d = 0; d < 3; ++d) {
    const auto du = static_cast<std::size_t>(d);
    const double centre = v.origin[du] + static_cast<double>(a[du]) * v.spacing[du];
    if (d == axis) {
      const double plane = centre + 0.5 * v.spacing[du];
      d2 += (p[du] - plane) * (p[du] - plane);
    } else {
      const double lo = centre - 0.5 * v.spacing[du], hi = centre + 0.5 * v.spacing[du];
      const double gap = p[du] < lo ? lo - p[du] : p[du] > hi ? p[du] - hi : 0.0;
      d2 += gap * gap;
    }
  }
  return std::sqrt(d2);
}

}  // namespace

InterfaceDistance interface_distance(const Volume& labels, const Mesh& mesh, int radius) {
  if (!is_integer(labels.type)) throw InvalidArgumentError("interface_distance needs an integer image");
  if (mesh.dimension != 3 || mesh.cell_dimension != 3)
    throw InvalidMeshError("interface_distance needs tetrahedra in 3D");
  radius = std::clamp(radius, 1, 16);
  const double unit = std::cbrt(labels.voxel_volume());
  const double shortest = std::min({labels.spacing[0], labels.spacing[1], labels.spacing[2]});
  const std::vector<Index> neighbours = cell_neighbours(mesh);
  // The faces between two regions, or between a region and the outside: (cell, face).
  std::vector<std::pair<std::size_t, int>> faces;
  auto region_of = [&](std::size_t c) -> std::int64_t { return mesh.has_regions() ? mesh.regions[c] : 1; };
  for (std::size_t c = 0; c < mesh.cell_count(); ++c)
    for (int f = 0; f < 4; ++f) {
      const Index other = neighbours[4 * c + static_cast<std::size_t>(f)];
      if (other < 0 ||
          (region_of(static_cast<std::size_t>(other)) != region_of(c) && static_cast<std::size_t>(other) > c))
        faces.emplace_back(c, f);
    }
  InterfaceDistance out;
  out.faces = faces.size();
  const bool bytes = labels.type == VoxelType::U8;
  std::mutex merge;
  parallel_for_chunks(
      faces.size(),
      [&](std::size_t begin, std::size_t end) {
        double worst = 0, sum = 0;
        std::size_t samples = 0, far = 0;
        std::array<double, 3> worst_at{};
        for (std::size_t q = begin; q < end; ++q) {
          const auto [c, f] = faces[q];
          const Index other = neighbours[4 * c + static_cast<std::size_t>(f)];
          const std::int64_t a = region_of(c), b = other < 0 ? 0 : region_of(static_cast<std::size_t>(other));
          std::array<std::array<double, 3>, 3> corner{};
          for (int k = 0, m = 0; k < 4; ++k) {
            if (k == f) continue;
            for (std::size_t d = 0; d < 3; ++d)
              corner[static_cast<std::size_t>(m)][d] =
                  mesh.points[3 * static_cast<std::size_t>(mesh.cells[4 * c + static_cast<std::size_t>(k)]) + d];
            ++m;
          }
          // Samples: the corners, the edge midpoints and the centroid.
          std::array<std::array<double, 3>, 7> points{};
          for (std::size_t d = 0; d < 3; ++d) {
            points[0][d] = corner[0][d];
            points[1][d] = corner[1][d];
            points[2][d] = corner[2][d];
            points[3][d] = 0.5 * (corner[0][d] + corner[1][d]);
            points[4][d] = 0.5 * (corner[1][d] + corner[2][d]);
            points[5][d] = 0.5 * (corner[2][d] + corner[0][d]);
            points[6][d] = (corner[0][d] + corner[1][d] + corner[2][d]) / 3.0;
          }
          for (const auto& p : points) {
            std::array<std::int64_t, 3> at{};
            for (std::size_t d = 0; d < 3; ++d)
              at[d] = static_cast<std::int64_t>(std::floor((p[d] - labels.origin[d]) / labels.spacing[d]));
            double best = HUGE_VAL;
            // Boxes of growing radius r about the voxel below p (p lies between its centre and
            // the next voxel's along each axis): a face whose lower voxel lies outside box r is at
            // least r - 1/2 voxels away, so a face found nearer than that ends the search (the
            // result is the full box's, found sooner).
            for (int r = 1; r <= radius && !(best <= (r - 1.5) * shortest); ++r)
              for (std::int64_t k = at[2] - r; k <= at[2] + r; ++k)
                for (std::int64_t j = at[1] - r; j <= at[1] + r; ++j)
                  for (std::int64_t i = at[0] - r; i <= at[0] + r; ++i) {
                    const std::array<std::int64_t, 3> here{i, j, k};
                    auto label_at = [&](const std::array<std::int64_t, 3>& x) -> std::int64_t {
                      for (std::size_t d = 0; d < 3; ++d)
                        if (x[d] < 0 || x[d] >= labels.dims[d]) return 0;  // outside the image: background
                      const std::size_t at_index = labels.index(x[0], x[1], x[2]);
                      return bytes ? static_cast<std::int64_t>(labels.bytes[at_index])
                                   : static_cast<std::int64_t>(labels.at(at_index));
                    };
                    const std::int64_t l = label_at(here);
                    if (l != a && l != b) continue;
                    for (int axis = 0; axis < 3; ++axis) {
                      std::array<std::int64_t, 3> next = here;
                      ++next[static_cast<std::size_t>(axis)];
                      const std::int64_t m = label_at(next);
                      if ((l == a && m == b) || (l == b && m == a))
                        best = std::min(best, to_face(labels, p, here, axis));
                    }
                  }
            const double d = std::min(best, radius * unit) / unit;
            if (best > radius * unit) ++far;
            sum += d;
            ++samples;
            if (d > worst) {
              worst = d;
              worst_at = p;
            }
          }
        }
        std::lock_guard<std::mutex> lock(merge);
        out.samples += samples;
        out.mean += sum;
        out.beyond_radius += far;
        if (worst > out.max) {
          out.max = worst;
          out.max_at = worst_at;
        }
      },
      64);
  if (out.samples) out.mean /= static_cast<double>(out.samples);
  out.radius = radius;
  return out;
}

}  // namespace amesh::volume
