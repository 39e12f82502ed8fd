// Hull extraction (DOMAIN.md section 5): the (p-1)-faces that belong to exactly one p-cell,
// oriented outwards (the boundary operator of core/topology.h applied to their cell), and
// optionally the interfaces between regions. Faces are found by sorting their vertex tuples
// and keeping those seen once (or, for interfaces, twice with different regions).
#pragma once

#include <cstdint>
#include <optional>

#include "core/mesh.h"

namespace amesh {

struct HullOptions {
  bool boundary = true;     // faces on the boundary of the complex
  bool interfaces = false;  // faces between two cells of different regions
  bool compact = true;      // keep only the vertices the faces use (false: all, same ids as the input)
};

// A mesh of dimension p-1 in the same R^d holding the selected faces, with only the vertices they
// use unless options.compact is false (vertex attributes follow). Every face carries the cell attributes "source_cell"
// (the cell it was taken from) and "neighbour_region" (region across the face; -1 on the boundary), and its region is
// that of the source cell. Interface faces are oriented outwards from the cell with the smaller region id. Faces are
// ordered by source cell, then by the opposite vertex.
Mesh hull(const Mesh& mesh, const HullOptions& options = {});

}  // namespace amesh

namespace amesh {

// What `amesh hull --json` and the studio's Hull Extraction panel report about a hull.
struct HullReport {
  std::size_t faces = 0;
  std::size_t interface_faces = 0;  // faces with a region on both sides
  std::size_t vertices = 0;
  std::size_t components = 0;  // connected pieces (faces sharing a vertex)
  bool closed = false;         // no (p-2)-face of the hull belongs to one face only (it has no boundary)
  bool manifold = false;       // every (p-2)-face is shared by at most two faces
  std::int64_t euler_characteristic = 0;
  std::optional<std::int64_t> genus;  // closed manifold triangle surfaces: sum over components of (2 - chi_k) / 2
  double area = 0;                    // total measure of the faces (length in 2D)
  bool volume_check = false;          // the cells fill their space (p = d) and only the boundary was extracted
  double mesh_measure = 0;            // volume (area) of the input's cells
  double enclosed_measure = 0;        // volume (area) the hull encloses
};

HullReport hull_report(const Mesh& input, const Mesh& hull, const HullOptions& options);

}  // namespace amesh
