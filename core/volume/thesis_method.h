// The thesis' image meshing lifted to 3D (DOMAIN.md section 10.2, the `thesis` method of
// `amesh volume`): important voxels by contrast to their six face neighbours, symmetric
// topology-preserving thinning of the important voxels that are not on the domain's boundary, a
// Delaunay tetrahedralisation of the kept voxel centres plus the corners of the image's box, each
// cell's region the label at its centroid (cells whose centroid lies outside are dropped).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/errors.h"
#include "core/mesh.h"
#include "core/progress.h"
#include "core/volume/volume.h"

namespace amesh::volume {

// What the method looks at: the region codes (an integer image: 0 outside, not meshed) and, for a
// grey image, its values: then a face neighbour differing by more than `tolerance` makes a voxel
// important. Without grey values any difference of the codes does (a label image).
struct ThesisInput {
  const Volume* codes = nullptr;
  const Volume* grey = nullptr;
  double tolerance = 0;
};

// The tolerance of a threshold in percent, on the 2D pipeline's scale: percent * 256 / 100 for
// 8-bit images, percent of the value range (max - min) for any other. Throws
// InvalidArgumentError unless 0 <= percent <= 100.
double grey_tolerance(const Volume& grey, double threshold_percent);
// The same for an image of `type` whose values span min..max (what a caller that keeps the range
// passes, instead of a pass over every voxel per call).
double grey_tolerance(VoxelType type, double min, double max, double threshold_percent);

// Per voxel: 0 not important, 1 important, 2 on the boundary of the meshed voxels (a face
// neighbour outside, or the image's border): always kept. Uses every core.
std::vector<std::uint8_t> important_voxels(const ThesisInput& input);
// The same for the voxels of one slice only, across `axis` (0 x, 1 y, 2 z) at `index`: the two
// other axes in order, the first fastest (z: x then y; y: x then z; x: y then z). What the studio
// draws live while a threshold or the slice moves. InvalidArgumentError for a slice outside.
std::vector<std::uint8_t> important_voxels_slice(const ThesisInput& input, int axis, std::int64_t index);

// `iterations` rounds of symmetric thinning of the 1-voxels of `mask` (2-voxels stay): each round
// peels one layer from each of the six sides, deleting only simple voxels (26-connected
// foreground, 6-connected background: the topology is kept), never a voxel one voxel thick along
// some axis (sheets and lines are not eaten from their rims) and never a band two voxels thick
// (a sharp edge: each side carries one of the two values). Returns the rounds that removed
// something. Throws InvalidArgumentError for a mask of the wrong size or iterations < 0.
int thin_voxels(std::vector<std::uint8_t>& mask, const std::array<std::int64_t, 3>& dims, int iterations,
                const CancelFlag* cancel = nullptr);
// Whether the centre of a 3x3x3 block is a simple voxel: bit (dx+1) + 3 (dy+1) + 9 (dz+1) set
// for a foreground voxel (bit 13, the centre itself, is ignored).
bool simple_voxel(std::uint32_t cube);

struct ThesisMesh {
  Mesh mesh;                                // tetrahedra, region = code; grey images: the vertex attribute "value"
  std::size_t important = 0, boundary = 0;  // voxels before thinning (1s, 2s)
  std::size_t kept = 0;                     // voxels after thinning: the points with the box corners
  int thinning = 0;                         // rounds that removed something
  std::size_t dropped_cells = 0;            // Delaunay cells whose centroid lies outside
  double psnr = 0;                          // grey images: of the interpolated values (dB); labels: 0
  std::size_t psnr_voxels = 0;              // the voxels it is measured over (meshed voxels in cells)
  std::vector<std::pair<std::string, double>> stages;
};

// The whole method: important voxels, thinning, the Delaunay tetrahedralisation (TetGen, in the
// worker), labels, and for grey images the PSNR of the linearly interpolated values against
// every meshed voxel. Throws InvalidArgumentError for an image thinner than two voxels along an
// axis or without important voxels, EngineError, Cancelled.
ThesisMesh thesis_mesh(const ThesisInput& input, int thinning_iterations, std::size_t max_cells, double time_limit,
                       const CancelFlag* cancel = nullptr, Progress* progress = nullptr);

}  // namespace amesh::volume
