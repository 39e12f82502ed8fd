// Topology of a simplicial complex, generic over the cell dimension p (ViennaGrid 3 style: the
// dimension is an argument, not a type).
//
// Boundary operator: the (p-1)-faces of [v0 .. vp] are (-1)^i [v0 .. ^vi .. vp]; a negative sign
// is realised by swapping the first two vertices of the face. For a positively oriented cell the
// faces then point outwards.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/mesh.h"

namespace amesh {

// The p+1 oriented (p-1)-faces of every cell: (cell_count * (p+1)) faces of p vertices each;
// face i of cell c (opposite vertex i) starts at ((c*(p+1)) + i) * p. p >= 1.
std::vector<Index> boundary_faces(const Mesh& mesh);

// The distinct sub-cells of dimension `dim` (0 <= dim <= p), each as sorted vertex ids.
struct SubCells {
  int dimension = 0;
  std::vector<Index> vertices;          // count * (dim + 1), each tuple sorted ascending
  std::vector<std::int32_t> incidence;  // number of cells containing each sub-cell
  std::vector<Index> cell_sub_cells;    // per cell, its C(p+1, dim+1) sub-cell ids
  std::size_t count() const { return incidence.size(); }
};
SubCells unique_sub_cells(const Mesh& mesh, int dim);

// Vertex-to-cell incidence in compressed rows: cells of vertex v are cells[offsets[v] .. offsets[v+1]).
struct VertexCells {
  std::vector<std::int64_t> offsets;  // vertex_count + 1
  std::vector<Index> cells;
};
VertexCells vertex_cells(const Mesh& mesh);

// Neighbour of every cell across each of its faces (face i opposite vertex i), -1 on the
// boundary. Non-manifold faces (shared by more than two cells) also give -1.
std::vector<Index> cell_neighbours(const Mesh& mesh);

// Euler characteristic sum_k (-1)^k (number of distinct k-cells), counting only vertices that
// some cell uses.
std::int64_t euler_characteristic(const Mesh& mesh);

// A copy of `mesh` keeping only vertices used by cells (vertex attributes follow). When
// `old_ids` is given it receives, for every new vertex, its id in `mesh`.
Mesh compact_vertices(const Mesh& mesh, std::vector<Index>* old_ids = nullptr);

}  // namespace amesh
