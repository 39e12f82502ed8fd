// The Python module amesh._amesh (pybind11): meshes as numpy arrays, the file formats, evaluation,
// hulls, the mesher engines, image meshing, refinement and collision.
//
// A Mesh is immutable from Python: its arrays come out as read-only numpy views of the C++ vectors
// (no copy; the view keeps the Mesh alive), and a changed mesh is a new Mesh. Arrays going in are
// copied once into the mesh (it owns its vectors). Computed per-cell arrays move into numpy
// without a copy. Long computations release the GIL. Errors become Python exceptions of the
// module (ParseError, InvalidMeshError, EngineError; subclasses of ValueError, OSError or
// RuntimeError) carrying the C++ message: which file, which line, what is wrong.
//
// One file per subject (bind_*.cpp, declared in bindings.h); this one puts them together, in order.
#include <pybind11/pybind11.h>

#include "core/engines/versions.h"
#include "python/bindings.h"

PYBIND11_MODULE(_amesh, m) {
  m.doc() =
      "Adaptive Mesh Studio's core: meshes, formats, quality, hulls, engines, image meshing, refinement, collision";
  m.attr("__version__") = amesh::engines::amesh_version();

  // The exceptions first: everything after may throw them.
  amesh::python::bind_errors(m);
  amesh::python::bind_mesh(m);
  amesh::python::bind_plc(m);
  amesh::python::bind_files(m);
  amesh::python::bind_quality(m);
  amesh::python::bind_hull(m);
  amesh::python::bind_engines(m);
  amesh::python::bind_image(m);
  amesh::python::bind_volume(m);
  amesh::python::bind_refine(m);
  amesh::python::bind_collision(m);
}
