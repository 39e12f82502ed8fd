#include "core/volume/conforming_method.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <limits>
#include <cmath>
#include <unordered_map>

#include "core/engines/mesher.h"
#include "core/parallel.h"
#include "core/volume/voxel_raster.h"

namespace amesh::volume {
namespace {

using detail::code_value;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

Plc interface_plc(const Volume& codes, std::size_t* squares) {
  if (!is_integer(codes.type) || !codes.consistent())
    throw InvalidArgumentError("the interfaces are taken from an integer image of region codes");
  const std::int64_t nx = codes.dims[0], ny = codes.dims[1], nz = codes.dims[2];
  auto code = [&](std::int64_t i, std::int64_t j, std::int64_t k) -> std::uint32_t {
    if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) return 0;
    const std::size_t v = codes.index(i, j, k);
    return codes.type == VoxelType::U8 ? codes.bytes[v] : code_value(codes.at(v));
  };
  Plc plc;
  plc.dimension = 3;
  // The corners: (i, j, k) in 0..n along each axis, the corner at the low side of voxel (i, j, k).
  std::unordered_map<std::uint64_t, Index> corner_id;
  const auto cx = static_cast<std::uint64_t>(nx + 1), cy = static_cast<std::uint64_t>(ny + 1);
  auto corner = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    const std::uint64_t key =
        (static_cast<std::uint64_t>(k) * cy + static_cast<std::uint64_t>(j)) * cx + static_cast<std::uint64_t>(i);
    const auto [it, added] = corner_id.try_emplace(key, static_cast<Index>(plc.point_count()));
    if (added) {
      if (plc.point_count() >= static_cast<std::size_t>(std::numeric_limits<Index>::max()))
        throw InvalidArgumentError(codes.source + ": too many interface vertices for one mesh");
      plc.points.push_back(codes.origin[0] + (static_cast<double>(i) - 0.5) * codes.spacing[0]);
      plc.points.push_back(codes.origin[1] + (static_cast<double>(j) - 0.5) * codes.spacing[1]);
      plc.points.push_back(codes.origin[2] + (static_cast<double>(k) - 0.5) * codes.spacing[2]);
    }
    return it->second;
  };
  bool any = false;
  // Between voxel (i, j, k) and its neighbour before it along each axis (index -1 is the outside),
  // and past the last voxel along each axis.
  for (std::int64_t k = 0; k <= nz; ++k)
    for (std::int64_t j = 0; j <= ny; ++j)
      for (std::int64_t i = 0; i <= nx; ++i) {
        const std::uint32_t here = code(i, j, k);
        any = any || here != 0;
        const std::uint32_t before[3] = {code(i - 1, j, k), code(i, j - 1, k), code(i, j, k - 1)};
        for (int a = 0; a < 3; ++a) {
          const std::uint32_t other = before[a];
          if (other == here) continue;
          // Inside the image's range across the face: the face lies on plane `a` = index.
          if ((a != 0 && i == nx) || (a != 1 && j == ny) || (a != 2 && k == nz)) continue;
          PlcFacet f;
          const std::uint32_t hi = std::max(here, other), lo = std::min(here, other);
          f.marker = hi < (1u << 15) ? static_cast<int>(hi << 16 | lo) : 1;
          if (a == 0)
            f.polygons.push_back({corner(i, j, k), corner(i, j + 1, k), corner(i, j + 1, k + 1), corner(i, j, k + 1)});
          else if (a == 1)
            f.polygons.push_back({corner(i, j, k), corner(i + 1, j, k), corner(i + 1, j, k + 1), corner(i, j, k + 1)});
          else
            f.polygons.push_back({corner(i, j, k), corner(i + 1, j, k), corner(i + 1, j + 1, k), corner(i, j + 1, k)});
          plc.facets.push_back(std::move(f));
        }
      }
  if (!any) throw InvalidArgumentError(codes.source + ": no voxel is meshed (every label ignored)");
  if (squares) *squares = plc.facets.size();
  return plc;
}

ConformingMesh conforming_mesh(const Volume& codes, double radius_edge, double min_dihedral, std::size_t max_cells,
                               double time_limit, const CancelFlag* cancel, Progress* progress) {
  ConformingMesh out;
  auto t = Clock::now();
  if (progress) progress->stage("extracting the interfaces", 0, 0.1);
  engines::MeshRequest request;
  request.input = interface_plc(codes, &out.interface_squares);
  out.interface_vertices = request.input.point_count();
  out.stages.emplace_back("interfaces", seconds_since(t));
  check_cancel(cancel);
  request.triangulation = engines::Triangulation::Constrained;
  request.radius_edge = radius_edge;
  request.min_dihedral = min_dihedral;
  request.max_cells = max_cells;
  request.time_limit = time_limit;
  t = Clock::now();
  if (progress) {  // TetGen reports nothing while it runs: the bar is busy
    progress->stage("TetGen", 0.1, 0.9);
    progress->stage_of_unknown_length("TetGen on " + std::to_string(out.interface_squares) + " interface squares");
  }
  const auto engine = engines::make_engine("tetgen");
  engines::MeshResult made = engine->mesh(request, cancel);
  request = {};
  out.options = made.report.options;
  out.warnings = made.report.warnings;
  out.stages.emplace_back("tetgen", seconds_since(t));
  t = Clock::now();
  if (progress) progress->stage("labelling the cells", 0.9, 1.0);
  out.mesh = detail::keep_labelled_cells(std::move(made.mesh), codes, out.dropped_cells);
  out.stages.emplace_back("cell labels", seconds_since(t));
  return out;
}

}  // namespace amesh::volume
