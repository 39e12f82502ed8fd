#include "core/hull.h"

#include <algorithm>
#include <utility>

#include "core/errors.h"
#include "core/topology.h"

namespace amesh {

Mesh hull(const Mesh& mesh, const HullOptions& options) {
  const int p = mesh.cell_dimension;
  if (p < 1) throw InvalidMeshError("a mesh of points has no hull");
  const int k = p + 1;
  const SubCells faces = unique_sub_cells(mesh, p - 1);
  const std::vector<Index> oriented = boundary_faces(mesh);
  const std::size_t n = mesh.cell_count();
  const bool regions = mesh.has_regions();

  // For interfaces: the first cell seen on each face of incidence 2.
  std::vector<Index> first_cell;
  if (options.interfaces && regions) first_cell.assign(faces.count(), -1);

  struct Picked {
    std::size_t cell;
    int opposite;
    Index neighbour_region;
  };
  std::vector<Picked> picked;
  for (std::size_t c = 0; c < n; ++c) {
    for (int l = 0; l < k; ++l) {
      const auto f = static_cast<std::size_t>(faces.cell_sub_cells[c * static_cast<std::size_t>(k) + static_cast<std::size_t>(l)]);
      const int opposite = p - l;  // lexicographic local tuple l omits vertex p - l
      if (faces.incidence[f] == 1) {
        if (options.boundary) picked.push_back({c, opposite, -1});
      } else if (faces.incidence[f] == 2 && !first_cell.empty()) {
        if (first_cell[f] < 0) {
          first_cell[f] = static_cast<Index>(c * static_cast<std::size_t>(k) + static_cast<std::size_t>(opposite));
          continue;
        }
        const std::size_t a_slot = static_cast<std::size_t>(first_cell[f]);
        const std::size_t a = a_slot / static_cast<std::size_t>(k);
        const Index ra = mesh.regions[a];
        const Index rb = mesh.regions[c];
        if (ra == rb) continue;
        if (ra < rb) {
          picked.push_back({a, static_cast<int>(a_slot % static_cast<std::size_t>(k)), rb});
        } else {
          picked.push_back({c, opposite, ra});
        }
      }
    }
  }
  std::sort(picked.begin(), picked.end(), [](const Picked& x, const Picked& y) {
    return std::pair(x.cell, x.opposite) < std::pair(y.cell, y.opposite);
  });

  Mesh out;
  out.dimension = mesh.dimension;
  out.cell_dimension = p - 1;
  out.points = mesh.points;
  out.vertex_attributes = mesh.vertex_attributes;
  Attribute source{"source_cell", 1, {}};
  Attribute neighbour{"neighbour_region", 1, {}};
  source.values.reserve(picked.size());
  neighbour.values.reserve(picked.size());
  out.cells.reserve(picked.size() * static_cast<std::size_t>(p));
  for (const Picked& f : picked) {
    const std::size_t start = (f.cell * static_cast<std::size_t>(k) + static_cast<std::size_t>(f.opposite)) * static_cast<std::size_t>(p);
    out.cells.insert(out.cells.end(), oriented.begin() + static_cast<std::ptrdiff_t>(start),
                     oriented.begin() + static_cast<std::ptrdiff_t>(start + static_cast<std::size_t>(p)));
    if (regions) out.regions.push_back(mesh.regions[f.cell]);
    source.values.push_back(static_cast<double>(f.cell));
    neighbour.values.push_back(static_cast<double>(f.neighbour_region));
  }
  out.cell_attributes.push_back(std::move(source));
  out.cell_attributes.push_back(std::move(neighbour));
  return options.compact ? compact_vertices(out) : out;
}

}  // namespace amesh
