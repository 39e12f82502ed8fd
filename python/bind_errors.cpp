// The module's exceptions (ParseError, InvalidMeshError, EngineError, ...; subclasses of ValueError,
// OSError or RuntimeError) and the translator that adds a remedy's advice in Python's terms.
#include <exception>
#include <string>

#include "core/engines/mesher.h"
#include "core/errors.h"
#include "core/progress.h"
#include "python/bindings.h"

namespace amesh::python {

void bind_errors(py::module_& m) {
  // Base classes first: pybind11 tries the translators of derived classes (registered later) first.
  auto error = py::register_exception<Error>(m, "Error", PyExc_RuntimeError);
  static py::handle file_error = py::register_exception<FileError>(m, "FileError", PyExc_OSError).ptr();
  py::register_exception<ParseError>(m, "ParseError", PyExc_ValueError);
  static py::handle mesh_error =
      py::register_exception<InvalidMeshError>(m, "InvalidMeshError", PyExc_ValueError).ptr();
  static py::handle argument_error =
      py::register_exception<InvalidArgumentError>(m, "InvalidArgumentError", PyExc_ValueError).ptr();
  static py::handle engine_error = py::register_exception<engines::EngineError>(m, "EngineError", error.ptr()).ptr();
  static py::handle base_error = error.ptr();
  py::register_exception<Cancelled>(m, "Cancelled", error.ptr());
  // Errors that carry a remedy get the advice in Python's terms (the module's arguments); the
  // translator runs before the ones above (pybind11 tries the latest registered first).
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      const char* advice = "";
      switch (e.remedy()) {
        case Remedy::None:
        default:
          throw;
        case Remedy::RaiseCellBudget:
          advice = "loosen the bounds, or raise max_cells";
          break;
        case Remedy::PlainDelaunay:
          advice = "triangulation=\"delaunay\" triangulates the points alone";
          break;
        case Remedy::ColourByQuality:
          advice = "colour by quality instead";
          break;
        case Remedy::TetrahedraliseB:
          advice = "tetrahedralise B first with amesh.remesh(B), or use mode=\"overlap\"";
          break;
      }
      const std::string text = std::string(e.what()) + " (" + advice + ")";
      const py::handle kind = dynamic_cast<const InvalidArgumentError*>(&e)   ? argument_error
                              : dynamic_cast<const InvalidMeshError*>(&e)     ? mesh_error
                              : dynamic_cast<const engines::EngineError*>(&e) ? engine_error
                              : dynamic_cast<const FileError*>(&e)            ? file_error
                                                                              : base_error;
      PyErr_SetString(kind.ptr(), text.c_str());
    }
  });
  (void)error;
}

}  // namespace amesh::python
