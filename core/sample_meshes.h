// Generated sample meshes: the project's own test and demo data (no third-party files).
#pragma once

#include <cstdint>

#include "core/mesh.h"
#include "core/plc.h"

namespace amesh {

struct BoxSampleParams {
  int nx = 6, ny = 6, nz = 6;  // cubes per axis, 1..1000; 6 tetrahedra per cube
  double size = 1.0;           // edge length of the box [0, size]^3
  double jitter = 0.15;        // random displacement of interior vertices, fraction of a cube, 0..0.3
  double bad_fraction = 0.02;  // fraction of interior vertices pushed hard (slivers, caps, needles), 0..1
  std::uint64_t seed = 1;      // the same seed gives the same mesh
  bool two_regions = true;     // region 1 for x < size/2, region 2 otherwise
};

// A positively oriented, conforming tetrahedral mesh of a box (Kuhn subdivision of a cube grid)
// whose interior vertices are jittered and, for a fraction of them, pushed far enough to make
// deliberately bad cells while every tetrahedron keeps a positive volume.
Mesh box_tetrahedra(const BoxSampleParams& params = {});

struct SquareSampleParams {
  int nx = 8, ny = 8;  // squares per axis, 1..5000; 2 triangles per square
  double size = 1.0;
  double jitter = 0.15;
  double bad_fraction = 0.05;
  std::uint64_t seed = 1;
};

// The 2D counterpart: a triangulated square with jittered and some badly pushed vertices.
Mesh square_triangles(const SquareSampleParams& params = {});

// Flat facets meeting at oblique angles (issue 30's case class, for tests and benchmarks): a house
// of [0, 2] x [0, 1] x [0, 1] with a gabled roof whose ridge runs along x at y = 0.5, z = 1.5, and
// a triangular prism whose top is its base moved by (0.4, 0.3, 1.2), so its sides are slanted.
Plc house_plc();
Plc slanted_prism_plc();

}  // namespace amesh
