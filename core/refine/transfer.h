// Attributes across a remeshing: an engine's pass returns a mesh without the input's vertex and
// cell attributes (an image mesh's colours); they are carried over by location in the input.
#pragma once

#include "core/mesh.h"

namespace amesh::refine {

// Gives `to` every vertex and cell attribute of `from` (p = d meshes of one dimension): a vertex
// of `to` at the position of the vertex of `from` with the same number keeps its values, any
// other takes the values interpolated linearly in the cell of `from` that contains it (the
// nearest cell when none does, at the domain's edge); a cell takes the values of the cell of
// `from` that contains its barycentre.
void transfer_attributes(const Mesh& from, Mesh& to);

}  // namespace amesh::refine
