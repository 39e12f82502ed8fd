// How far a mesh's interfaces lie from the image's: for every face between two regions (or a
// region and the outside) of a tetrahedral mesh whose regions are the image's labels, sampled at
// its corners, edge midpoints and centroid, the distance to the nearest voxel face between voxels
// of the same two labels (the label image's own interface, halfway between voxel centres), in
// voxels (the cube root of the voxel's volume). Searched within `radius` voxels: a sample farther
// than that counts as `radius` and in `beyond_radius`.
#pragma once

#include <array>
#include <cstddef>

#include "core/mesh.h"
#include "core/volume/volume.h"

namespace amesh::volume {

struct InterfaceDistance {
  std::size_t faces = 0, samples = 0;
  double max = 0, mean = 0;        // voxels
  std::array<double, 3> max_at{};  // where the largest distance was found
  std::size_t beyond_radius = 0;
  int radius = 0;
};

// Uses all cores.
InterfaceDistance interface_distance(const Volume& labels, const Mesh& mesh, int radius = 3);

}  // namespace amesh::volume
