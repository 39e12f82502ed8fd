// Files: reading and writing meshes (the formats), reading .poly files, a surface as a PLC.
#include <memory>
#include <optional>
#include <string>

#include "core/io/mesh_io.h"
#include "core/io/poly_io.h"
#include "core/plc.h"
#include "python/bindings.h"

namespace amesh::python {

void bind_files(py::module_& m) {
  m.def(
      "read",
      [](const std::string& path, std::optional<std::string> format) {
        std::optional<io::MeshFormat> f;
        if (format) f = io::parse_format_name(*format);
        Mesh mesh;
        {
          py::gil_scoped_release release;
          mesh = io::read_mesh(path, f);
        }
        return share(std::move(mesh));
      },
      py::arg("path"), py::arg("format") = py::none(),
      "Reads a mesh file; the format follows from the extension unless given (see formats()).");
  m.def(
      "write",
      [](const Mesh& mesh, const std::string& path, std::optional<std::string> format) {
        std::optional<io::MeshFormat> f;
        if (format) f = io::parse_format_name(*format);
        py::gil_scoped_release release;
        io::write_mesh(mesh, path, f);
      },
      py::arg("mesh"), py::arg("path"), py::arg("format") = py::none(),
      "Writes a mesh atomically (an old file stays intact on failure).");
  m.def("formats", [] {
    py::list out;
    for (const io::FormatInfo& f : io::mesh_formats()) {
      py::dict d;
      d["name"] = std::string(f.name);
      d["extension"] = std::string(f.extension);
      d["description"] = std::string(f.description);
      d["holds"] = std::string(f.holds);
      out.append(d);
    }
    return out;
  });
  m.def(
      "detect_format",
      [](const std::string& path) { return std::string(io::format_info(io::detect_format(path)).name); },
      py::arg("path"));
  m.def(
      "read_plc", [](const std::string& path) { return std::make_shared<Plc>(io::read_poly(path)); }, py::arg("path"),
      "Reads a TetGen/Triangle .poly file as a PSLG (2D) or PLC (3D).");
  m.def(
      "plc_from_surface", [](const Mesh& surface) { return std::make_shared<Plc>(plc_from_surface(surface)); },
      py::arg("surface"));
}

}  // namespace amesh::python
