// Hull extraction (DOMAIN.md section 5): the (p-1)-faces that belong to exactly one p-cell,
// oriented outwards (the boundary operator of core/topology.h applied to their cell), and
// optionally the interfaces between regions. Faces are found by sorting their vertex tuples
// and keeping those seen once (or, for interfaces, twice with different regions).
#pragma once

#include "core/mesh.h"

namespace amesh {

struct HullOptions {
  bool boundary = true;     // faces on the boundary of the complex
  bool interfaces = false;  // faces between two cells of different regions
  bool compact = true;      // keep only the vertices the faces use (false: all, same ids as the input)
};

// A mesh of dimension p-1 in the same R^d holding the selected faces, with only the vertices they
// use unless options.compact is false (vertex attributes follow). Every face carries the cell attributes "source_cell" (the cell it
// was taken from) and "neighbour_region" (region across the face; -1 on the boundary), and its
// region is that of the source cell. Interface faces are oriented outwards from the cell with the
// smaller region id. Faces are ordered by source cell, then by the opposite vertex.
Mesh hull(const Mesh& mesh, const HullOptions& options = {});

}  // namespace amesh
