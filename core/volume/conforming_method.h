// The conforming method of `amesh volume` (DOMAIN.md section 10.3): the material interfaces are
// the voxel faces between two different labels (and between a label and the outside), taken as
// they are, so every interface, triple line and corner point of the image is a face, edge or
// vertex of the mesh, at distance 0 from the voxel boundary; TetGen fills the regions (constrained
// Delaunay with its quality bounds, Steiner points allowed on the faces, which keeps them in
// their planes); each cell's region is the label of the voxel holding its centroid (a cell lies in
// one region, so that voxel is of its label); cells in no label (cavities) are dropped.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/mesh.h"
#include "core/plc.h"
#include "core/progress.h"
#include "core/volume/volume.h"

namespace amesh::volume {

// The interfaces of an integer image of region codes (0: outside): a PLC of the voxel faces
// between differing codes, one square facet each (marker = the larger code of the two * 2^16 + the
// smaller, both below 2^15, else 1), vertices at the voxel corners (origin + (index - 1/2) *
// spacing). Throws InvalidArgumentError for a non-integer image or one without a coded voxel.
Plc interface_plc(const Volume& codes, std::size_t* squares = nullptr);

struct ConformingMesh {
  Mesh mesh;  // tetrahedra, region = code
  std::size_t interface_squares = 0, interface_vertices = 0;
  std::size_t dropped_cells = 0;  // cells in no label (a cavity of the background)
  std::string options;            // the engine's switches
  std::vector<std::string> warnings;
  std::vector<std::pair<std::string, double>> stages;
};

// The whole method. radius_edge (>= 1; 0: none) and min_dihedral (degrees, 0: none) go to
// TetGen. Throws InvalidArgumentError, EngineError, TimeLimitError, Cancelled.
ConformingMesh conforming_mesh(const Volume& codes, double radius_edge, double min_dihedral, std::size_t max_cells,
                               double time_limit, const CancelFlag* cancel = nullptr, Progress* progress = nullptr);

}  // namespace amesh::volume
