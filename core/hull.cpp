#include "core/hull.h"

#include <algorithm>
#include <utility>

#include <cmath>

#include "core/errors.h"
#include "core/geometry.h"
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
      const auto f =
          static_cast<std::size_t>(faces.cell_sub_cells[c * static_cast<std::size_t>(k) + static_cast<std::size_t>(l)]);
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
    const std::size_t start =
        (f.cell * static_cast<std::size_t>(k) + static_cast<std::size_t>(f.opposite)) * static_cast<std::size_t>(p);
    out.cells.insert(out.cells.end(), oriented.begin() + static_cast<std::ptrdiff_t>(start),
                     oriented.begin() + static_cast<std::ptrdiff_t>(start + static_cast<std::size_t>(p)));
    if (regions) out.regions.push_back(mesh.regions[f.cell]);
    source.values.push_back(static_cast<double>(f.cell));
    neighbour.values.push_back(static_cast<double>(f.neighbour_region));
  }
  out.cell_attributes.push_back(std::move(source));
  out.cell_attributes.push_back(std::move(neighbour));
  // A consistently flipped mesh (every cell negatively oriented) is its own mirror: its hull
  // still faces outwards.
  if (p == mesh.dimension && p >= 2 && count_orientations(mesh).consistently_flipped()) {
    const auto fk = static_cast<std::size_t>(p);
    for (std::size_t f = 0; f < out.cell_count(); ++f) std::swap(out.cells[f * fk], out.cells[f * fk + 1]);
  }
  return options.compact ? compact_vertices(out) : out;
}

}  // namespace amesh

namespace amesh {

HullReport hull_report(const Mesh& input, const Mesh& h, const HullOptions& options) {
  HullReport r;
  r.faces = h.cell_count();
  r.vertices = h.vertex_count();
  if (const Attribute* nr = h.find_cell_attribute("neighbour_region"))
    for (double v : nr->values) r.interface_faces += v >= 0 ? 1 : 0;
  const int k = h.vertices_per_cell();
  // The hull's own faces (its (q-1)-sub-cells) and how many hull cells share each: closed when
  // none belongs to one cell only, manifold when none to more than two.
  if (h.cell_dimension >= 1 && r.faces > 0) {
    const SubCells ridges = unique_sub_cells(h, h.cell_dimension - 1);
    r.closed = std::none_of(ridges.incidence.begin(), ridges.incidence.end(), [](std::int32_t n) { return n == 1; });
    r.manifold = std::none_of(ridges.incidence.begin(), ridges.incidence.end(), [](std::int32_t n) { return n > 2; });
  }
  // Connected components: faces sharing a vertex.
  std::vector<Index> parent(h.vertex_count());
  for (std::size_t v = 0; v < parent.size(); ++v) parent[v] = static_cast<Index>(v);
  auto root = [&](Index v) {
    while (parent[static_cast<std::size_t>(v)] != v) {
      parent[static_cast<std::size_t>(v)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
      v = parent[static_cast<std::size_t>(v)];
    }
    return v;
  };
  std::vector<char> used(h.vertex_count(), 0);
  for (std::size_t c = 0; c < r.faces; ++c) {
    const Index* v = h.cells.data() + c * static_cast<std::size_t>(k);
    used[static_cast<std::size_t>(v[0])] = 1;
    for (int i = 1; i < k; ++i) {
      used[static_cast<std::size_t>(v[i])] = 1;
      const Index a = root(v[0]), b = root(v[i]);
      if (a != b) parent[static_cast<std::size_t>(b)] = a;
    }
  }
  for (std::size_t v = 0; v < parent.size(); ++v)
    if (used[v] && root(static_cast<Index>(v)) == static_cast<Index>(v)) ++r.components;
  r.euler_characteristic = r.faces > 0 ? euler_characteristic(h) : 0;
  if (h.cell_dimension == 2 && r.closed && r.manifold && r.faces > 0) {
    const std::int64_t twice = 2 * static_cast<std::int64_t>(r.components) - r.euler_characteristic;
    if (twice >= 0 && twice % 2 == 0) r.genus = twice / 2;
  }
  if (r.faces > 0) {
    double area = 0;
    for (std::size_t c = 0; c < r.faces; ++c) area += std::abs(cell_measure(h, c));
    r.area = area;
  }
  r.volume_check = options.boundary && !options.interfaces && input.cell_dimension == input.dimension && r.faces > 0;
  if (r.volume_check) {
    r.mesh_measure = total_measure(input);
    if (r.mesh_measure < 0 && count_orientations(input).consistently_flipped())
      r.mesh_measure = -r.mesh_measure;  // the mirror
    r.enclosed_measure = enclosed_volume(h);
  }
  return r;
}

}  // namespace amesh
