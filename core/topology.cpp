#include "core/topology.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>

#include "core/errors.h"
#include "core/parallel.h"

namespace amesh {
namespace {

// Local vertex tuples of size m out of k, in lexicographic order.
std::vector<std::array<int, 4>> combinations(int k, int m) {
  std::vector<std::array<int, 4>> out;
  std::array<int, 4> c{};
  for (int i = 0; i < m; ++i) c[i] = i;
  while (true) {
    out.push_back(c);
    int i = m - 1;
    while (i >= 0 && c[i] == k - m + i) --i;
    if (i < 0) break;
    ++c[i];
    for (int j = i + 1; j < m; ++j) c[j] = c[j - 1] + 1;
  }
  return out;
}

void require_topology(const Mesh& mesh) {
  if (mesh.cell_dimension < 0 || mesh.cell_dimension > 3) {
    throw InvalidMeshError("cell dimension " + std::to_string(mesh.cell_dimension) + " is not supported");
  }
}

}  // namespace

std::vector<Index> boundary_faces(const Mesh& mesh) {
  require_topology(mesh);
  const int p = mesh.cell_dimension;
  if (p < 1) throw InvalidMeshError("points have no boundary faces");
  const int k = p + 1;
  const std::size_t n = mesh.cell_count();
  std::vector<Index> out(n * static_cast<std::size_t>(k) * static_cast<std::size_t>(p));
  std::size_t w = 0;
  for (std::size_t c = 0; c < n; ++c) {
    const Index* v = mesh.cells.data() + c * static_cast<std::size_t>(k);
    for (int i = 0; i < k; ++i) {
      const std::size_t start = w;
      for (int j = 0; j < k; ++j) {
        if (j != i) out[w++] = v[j];
      }
      if ((i % 2 == 1) && p >= 2) std::swap(out[start], out[start + 1]);
    }
  }
  return out;
}

SubCells unique_sub_cells(const Mesh& mesh, int dim) {
  require_topology(mesh);
  const int p = mesh.cell_dimension;
  if (dim < 0 || dim > p) {
    throw InvalidArgumentError("sub-cell dimension " + std::to_string(dim) + " is not within 0.." + std::to_string(p));
  }
  const int k = p + 1;
  const int m = dim + 1;
  const auto local = combinations(k, m);
  const std::size_t per_cell = local.size();
  const std::size_t n = mesh.cell_count();

  struct Entry {
    std::array<Index, 4> key;
    std::size_t slot;  // cell * per_cell + local index
  };
  std::vector<Entry> entries(n * per_cell);
  for (std::size_t c = 0; c < n; ++c) {
    const Index* v = mesh.cells.data() + c * static_cast<std::size_t>(k);
    for (std::size_t l = 0; l < per_cell; ++l) {
      Entry& e = entries[c * per_cell + l];
      e.key = {-1, -1, -1, -1};
      for (int i = 0; i < m; ++i) e.key[i] = v[local[l][i]];
      std::sort(e.key.begin(), e.key.begin() + m);
      e.slot = c * per_cell + l;
    }
  }
  std::sort(entries.begin(), entries.end(),
            [](const Entry& a, const Entry& b) { return a.key != b.key ? a.key < b.key : a.slot < b.slot; });

  SubCells out;
  out.dimension = dim;
  out.cell_sub_cells.resize(n * per_cell);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (i == 0 || entries[i].key != entries[i - 1].key) {
      for (int j = 0; j < m; ++j) out.vertices.push_back(entries[i].key[j]);
      out.incidence.push_back(0);
    }
    ++out.incidence.back();
    out.cell_sub_cells[entries[i].slot] = static_cast<Index>(out.incidence.size() - 1);
  }
  return out;
}

VertexCells vertex_cells(const Mesh& mesh) {
  VertexCells out;
  const std::size_t nv = mesh.vertex_count();
  const auto k = static_cast<std::size_t>(mesh.vertices_per_cell());
  out.offsets.assign(nv + 1, 0);
  for (Index v : mesh.cells) ++out.offsets[static_cast<std::size_t>(v) + 1];
  std::partial_sum(out.offsets.begin(), out.offsets.end(), out.offsets.begin());
  out.cells.resize(mesh.cells.size());
  std::vector<std::int64_t> fill(out.offsets.begin(), out.offsets.end() - 1);
  for (std::size_t i = 0; i < mesh.cells.size(); ++i) {
    out.cells[static_cast<std::size_t>(fill[static_cast<std::size_t>(mesh.cells[i])]++)] = static_cast<Index>(i / k);
  }
  return out;
}

namespace {

// Tetrahedra: every face (the one opposite vertex i of cell c, slot 4 c + i) is filed under its
// smallest vertex by a counting sort; each vertex's few faces (about 24 in a tetrahedral mesh)
// are then sorted by their other two vertices, in parallel over the vertices, and equal
// neighbours are paired. 12 bytes per face and one scattering pass: opening a mesh of a million
// cells spends most of this function in first touches of fresh memory, so it touches little.
std::vector<Index> tet_neighbours(const Mesh& mesh) {
  const std::size_t n = mesh.cell_count(), nv = mesh.vertex_count();
  const Index* cv = mesh.cells.data();
  auto face_of = [cv](std::size_t c, int i, std::uint32_t f[3]) {
    int m = 0;
    for (int j = 0; j < 4; ++j)
      if (j != i) f[m++] = static_cast<std::uint32_t>(cv[4 * c + static_cast<std::size_t>(j)]);
    if (f[0] > f[1]) std::swap(f[0], f[1]);
    if (f[1] > f[2]) std::swap(f[1], f[2]);
    if (f[0] > f[1]) std::swap(f[0], f[1]);
  };
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (std::size_t c = 0; c < n; ++c) {
    // The smallest vertex of the face opposite i is the cell's smallest unless i is that one.
    const Index* v = cv + 4 * c;
    const auto lowest = static_cast<int>(std::min_element(v, v + 4) - v);
    std::uint32_t second = std::numeric_limits<std::uint32_t>::max();
    for (int j = 0; j < 4; ++j)
      if (j != lowest) second = std::min(second, static_cast<std::uint32_t>(v[j]));
    start[static_cast<std::size_t>(v[lowest]) + 1] += 3;
    start[static_cast<std::size_t>(second) + 1] += 1;
  }
  for (std::size_t i = 0; i < nv; ++i) start[i + 1] += start[i];
  struct Entry {
    std::uint32_t f1, f2, slot;
  };
  std::unique_ptr<Entry[]> entries(new Entry[4 * n]);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t c = 0; c < n; ++c)
      for (int i = 0; i < 4; ++i) {
        std::uint32_t f[3];
        face_of(c, i, f);
        entries[fill[f[0]]++] = {f[1], f[2], static_cast<std::uint32_t>(4 * c + static_cast<std::size_t>(i))};
      }
  }
  std::vector<Index> out(4 * n, -1);
  parallel_for_chunks(
      nv,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
          Entry* first = entries.get() + start[v];
          Entry* last = entries.get() + start[v + 1];
          std::sort(first, last,
                    [](const Entry& x, const Entry& y) { return x.f1 != y.f1 ? x.f1 < y.f1 : x.f2 < y.f2; });
          for (Entry* i = first; i < last;) {
            Entry* j = i + 1;
            while (j < last && j->f1 == i->f1 && j->f2 == i->f2) ++j;
            if (j - i == 2) {  // a manifold interior face; more than two cells: non-manifold, -1
              out[i->slot] = static_cast<Index>(i[1].slot / 4);
              out[i[1].slot] = static_cast<Index>(i->slot / 4);
            }
            i = j;
          }
        }
      },
      4096);
  return out;
}

}  // namespace

std::vector<Index> cell_neighbours(const Mesh& mesh) {
  const int p = mesh.cell_dimension;
  if (p < 1) throw InvalidMeshError("points have no neighbours across faces");
  if (p == 3 && 4 * mesh.cell_count() < (std::size_t{1} << 32)) return tet_neighbours(mesh);
  const SubCells faces = unique_sub_cells(mesh, p - 1);
  const int k = p + 1;
  const std::size_t n = mesh.cell_count();
  // Lexicographic local tuple l of size p omits vertex p - l.
  std::vector<Index> first(faces.count(), -1);
  std::vector<Index> out(n * static_cast<std::size_t>(k), -1);
  for (std::size_t c = 0; c < n; ++c) {
    for (int l = 0; l < k; ++l) {
      const Index f = faces.cell_sub_cells[c * static_cast<std::size_t>(k) + static_cast<std::size_t>(l)];
      if (faces.incidence[static_cast<std::size_t>(f)] != 2) continue;
      Index& other = first[static_cast<std::size_t>(f)];
      if (other < 0) {
        other = static_cast<Index>(c * static_cast<std::size_t>(k) + static_cast<std::size_t>(p - l));
      } else {
        const auto oc = static_cast<std::size_t>(other) / static_cast<std::size_t>(k);
        out[static_cast<std::size_t>(other)] = static_cast<Index>(c);
        out[c * static_cast<std::size_t>(k) + static_cast<std::size_t>(p - l)] = static_cast<Index>(oc);
      }
    }
  }
  return out;
}

std::int64_t euler_characteristic(const Mesh& mesh) {
  std::int64_t chi = 0;
  for (int dim = 0; dim <= mesh.cell_dimension; ++dim) {
    const auto count = static_cast<std::int64_t>(unique_sub_cells(mesh, dim).count());
    chi += (dim % 2 == 0) ? count : -count;
  }
  return chi;
}

Mesh compact_vertices(const Mesh& mesh, std::vector<Index>* old_ids) {
  const std::size_t nv = mesh.vertex_count();
  std::vector<Index> new_id(nv, -1);
  std::vector<Index> kept;
  for (Index v : mesh.cells) new_id[static_cast<std::size_t>(v)] = 0;  // mark used
  for (std::size_t v = 0; v < nv; ++v) {
    if (new_id[v] == 0) {
      new_id[v] = static_cast<Index>(kept.size());
      kept.push_back(static_cast<Index>(v));
    }
  }
  Mesh out;
  out.dimension = mesh.dimension;
  out.cell_dimension = mesh.cell_dimension;
  const auto d = static_cast<std::size_t>(mesh.dimension);
  out.points.reserve(kept.size() * d);
  for (Index v : kept)
    for (std::size_t x = 0; x < d; ++x) out.points.push_back(mesh.points[static_cast<std::size_t>(v) * d + x]);
  out.cells.reserve(mesh.cells.size());
  for (Index v : mesh.cells) out.cells.push_back(new_id[static_cast<std::size_t>(v)]);
  out.regions = mesh.regions;
  out.cell_attributes = mesh.cell_attributes;
  for (const Attribute& a : mesh.vertex_attributes) {
    Attribute b{a.name, a.components, {}};
    const auto nc = static_cast<std::size_t>(a.components);
    b.values.reserve(kept.size() * nc);
    for (Index v : kept)
      for (std::size_t x = 0; x < nc; ++x) b.values.push_back(a.values[static_cast<std::size_t>(v) * nc + x]);
    out.vertex_attributes.push_back(std::move(b));
  }
  if (old_ids) *old_ids = std::move(kept);
  return out;
}

}  // namespace amesh
