// Generalised geometry of mesh cells (DOMAIN.md section 2): metric quantity, robust
// orientation, point in cell, barycentre and circumcentre. One implementation per quantity,
// specialised by (p, d) through core/simplex.h. Orientation and containment use exact
// predicates (core/predicates.h, shared with the collision tests and refinement), so a point on a face
// shared by two cells is on the boundary of both and inside neither.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "core/mesh.h"

namespace amesh {

// Signed length/area/volume of one cell when p = d, unsigned when p < d.
double cell_measure(const Mesh& mesh, std::size_t cell);
// cell_measure for every cell (uses all cores for large meshes).
std::vector<double> cell_measures(const Mesh& mesh);
// Sum of the signed cell measures.
double total_measure(const Mesh& mesh);

// Volume (area in 2D) enclosed by a closed, outward-oriented hull: p = d-1 cells (triangles in
// R^3, segments in R^2), summing the signed cones from the origin over the faces.
double enclosed_volume(const Mesh& hull);

// Exact sign (+1, 0, -1) of the orientation of d+1 points in R^d (d = 2 or 3), `points` holding
// (d+1)*d coordinates: orient2d / orient3d, positive for counter-clockwise / right-handed.
int orientation(const double* points, int d);
// Exact orientation of a cell of a mesh with p = d.
int cell_orientation(const Mesh& mesh, std::size_t cell);

// The cells' orientations (p = d; exact): all positive, all negative (consistently flipped: some
// tools store cells so; treated as the mirror, never as inverted) or mixed (some cells are
// inverted). Zero-volume cells count as degenerate.
struct OrientationCount {
  std::size_t positive = 0, negative = 0, degenerate = 0;
  bool consistently_flipped() const { return negative > 0 && positive == 0; }
  bool mixed() const { return negative > 0 && positive > 0; }
};
OrientationCount count_orientations(const Mesh& mesh);
// Reverses every cell (swaps its last two vertices): the mirror of a consistently flipped mesh.
void flip_cells(Mesh& mesh);

enum class Containment { Outside, Boundary, Inside };

// Where `point` lies relative to a p-simplex in R^p (`vertices`: (p+1)*p coordinates), exactly.
Containment point_in_simplex(const double* point, const double* vertices, int p);
// point_in_simplex for a cell of a mesh with p = d.
Containment point_in_cell(const Mesh& mesh, std::size_t cell, const double* point);

// Barycentre and circumcentre (the point equidistant from all vertices in the cell's affine
// hull); unused coordinates are 0. The circumcentre of a degenerate cell is +inf.
std::array<double, 3> cell_barycentre(const Mesh& mesh, std::size_t cell);
std::array<double, 3> cell_circumcentre(const Mesh& mesh, std::size_t cell);

}  // namespace amesh
