// Hulls: the boundary faces (and region interfaces) of a mesh, and the hull's report.
#include "core/hull.h"
#include "python/bindings.h"

namespace amesh::python {

namespace {

py::dict hull_report_dict(const HullReport& r) { return py::dict(to_python(report::hull_node(r))); }

}  // namespace

void bind_hull(py::module_& m) {
  m.def(
      "hull",
      [](const Mesh& mesh, bool boundary, bool interfaces, bool compact) {
        HullOptions o;
        o.boundary = boundary;
        o.interfaces = interfaces;
        o.compact = compact;
        Mesh h;
        {
          py::gil_scoped_release release;
          h = hull(mesh, o);
        }
        return share(std::move(h));
      },
      py::arg("mesh"), py::arg("boundary") = true, py::arg("interfaces") = false, py::arg("compact") = true,
      "The boundary faces (and region interfaces), outward oriented; cell data source_cell and neighbour_region.");
  m.def(
      "hull_report",
      [](const Mesh& input, const Mesh& h, bool boundary, bool interfaces) {
        HullOptions o;
        o.boundary = boundary;
        o.interfaces = interfaces;
        return hull_report_dict(hull_report(input, h, o));
      },
      py::arg("mesh"), py::arg("hull"), py::arg("boundary") = true, py::arg("interfaces") = false);
}

}  // namespace amesh::python
