// The domain of a 2D PSLG as pieces bounded by closed loops of its segments, for the engines
// that mesh a plane domain from its boundary (netgen2d, gmsh2d). Built on cgal2d's constrained
// triangulation under cgal2d's rules (outside: what the unbounded face or a hole seed reaches
// without crossing a segment; regions flood-filled from their seeds), so every 2D engine meshes
// the same domain from the same input.
#pragma once

#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/plc.h"
#include "core/progress.h"

namespace amesh::engines {

// A connected piece of the domain: no segment inside it separates it.
struct PlanarPiece {
  Index region = 0;  // the region seed's attribute (0: none reached it)
  // Closed walks of point indices with the piece on their left: the outer boundary
  // (counter-clockwise) first, then the holes' boundaries (clockwise).
  std::vector<std::vector<Index>> loops;
  std::vector<Index> inner_segments;  // pairs: segments with the piece on both sides (a crack, a dangling line)
  std::vector<Index> inner_points;    // input points inside the piece on no segment
};

struct PlanarDomain {
  // 2 coordinates per point: the input points the domain uses (in input order), then the points
  // where input segments cross.
  std::vector<double> points;
  std::vector<PlanarPiece> pieces;
  bool regions = false;  // the input has region seeds
  std::vector<std::string> warnings;
};

// Throws InvalidMeshError (its message starting with `engine`) when the input spans no area or
// leaves no domain.
PlanarDomain planar_domain(const Plc& pslg, const std::string& engine, const CancelFlag* cancel = nullptr);

// One point inside every bounded piece of the plane that the PSLG's segments enclose and no
// region seed reaches (the holes of a mesh whose every piece has a seed).
std::vector<double> hole_seeds(const Plc& pslg, const CancelFlag* cancel = nullptr);

}  // namespace amesh::engines
