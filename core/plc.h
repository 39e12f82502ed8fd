// Piecewise linear complexes: the input of a mesher (DOMAIN.md section 6). In 2D a planar
// straight line graph (points + segments), in 3D polygonal facets that may have holes.
#pragma once

#include <array>
#include <vector>

#include "core/mesh.h"

namespace amesh {

struct PlcFacet {
  std::vector<std::vector<Index>> polygons;  // each a closed loop of point ids
  std::vector<double> holes;                 // 3 coordinates per hole point inside the facet plane
  int marker = 0;                            // boundary marker
};

struct PlcRegion {
  std::array<double, 3> point{};  // a point inside the region (z unused in 2D)
  double attribute = 0.0;         // region attribute (becomes the region id)
  double max_size = -1.0;         // maximum cell area/volume in the region; <= 0: no bound
};

struct Plc {
  int dimension = 3;                 // 2: PSLG, 3: PLC
  std::vector<double> points;        // dimension coordinates per point
  std::vector<int> point_markers;    // empty or one per point
  std::vector<Index> segments;       // 2D: 2 point ids per segment
  std::vector<int> segment_markers;  // 2D: empty or one per segment
  std::vector<PlcFacet> facets;      // 3D
  std::vector<double> holes;         // dimension coordinates per hole seed point
  std::vector<PlcRegion> regions;

  std::size_t point_count() const { return points.size() / static_cast<std::size_t>(dimension); }
};

// A PLC whose facets are the triangles of a closed surface (p = 2 in R^3) and whose points are its
// vertices; facet markers are the triangles' regions (0 without).
Plc plc_from_surface(const Mesh& surface);

}  // namespace amesh
