// Conversion between the core Mesh and vtkUnstructuredGrid. This is the one public header of
// the I/O layer with VTK types; core/ proper never sees VTK. Used by the .vtu reader/writer, the
// views and the tests that compare with VTK's Verdict measures.
#pragma once

#include <string>

#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include "core/mesh.h"

namespace amesh::io {

// Points (z = 0 in 2D), one VTK cell per mesh cell, the regions as the Int32 cell array
// "region", every attribute as a double array of the same name. Without cells: the points and
// the arrays only (a view that needs the cells later adds them with add_cells).
vtkSmartPointer<vtkUnstructuredGrid> mesh_to_grid(const Mesh& mesh, bool with_cells = true);

// Sets the grid's cells to the mesh's (one VTK cell per mesh cell, ids as in the mesh).
void add_cells(vtkUnstructuredGrid* grid, const Mesh& mesh);

// The inverse. Keeps the cells of the highest dimension (vertex, line, triangle, tetrahedron);
// any other cell type is an error naming `source` and the cell. 2D when every z is 0 and there
// are no tetrahedra.
Mesh grid_to_mesh(vtkUnstructuredGrid* grid, const std::string& source);

}  // namespace amesh::io
