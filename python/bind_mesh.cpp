// The class Mesh: arrays copied in once (validated), read-only numpy views of its own arrays out.
#include <cstddef>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "python/bindings.h"

namespace amesh::python {

namespace {

py::array attribute_view(const Attribute& a, std::size_t items, py::handle base) {
  const auto n = static_cast<py::ssize_t>(items);
  if (a.components == 1) return view(a.values, {n}, base);
  return view(a.values, {n, static_cast<py::ssize_t>(a.components)}, base);
}

std::vector<Attribute> attributes_from(const py::object& data, std::size_t items, const char* what) {
  std::vector<Attribute> out;
  if (data.is_none()) return out;
  for (const auto& [key, value] : data.cast<py::dict>()) {
    Attribute a;
    a.name = py::str(key);
    std::size_t rows = 0;
    a.values = from_numpy<double>(value, (std::string(what) + " '" + a.name + "'").c_str(), 0, &rows, &a.components);
    if (rows != items) {
      throw InvalidArgumentError(std::string(what) + " '" + a.name + "' has " + std::to_string(rows) +
                                 " rows, the mesh " + std::to_string(items));
    }
    out.push_back(std::move(a));
  }
  return out;
}

Mesh make_mesh(const py::object& points, const py::object& cells, const py::object& regions,
               const py::object& point_data, const py::object& cell_data) {
  Mesh m;
  std::size_t vertices = 0;
  int d = 0;
  m.points = from_numpy<double>(points, "points", 0, &vertices, &d);
  if (d != 2 && d != 3)
    throw InvalidArgumentError("points: expected 2 or 3 columns (coordinates), got " + std::to_string(d));
  m.dimension = d;
  std::size_t count = 0;
  int k = 0;
  m.cells = from_numpy<Index>(cells, "cells", 0, &count, &k);
  if (k < 1 || k > 4)
    throw InvalidArgumentError("cells: expected 1 to 4 columns (vertices per cell), got " + std::to_string(k));
  m.cell_dimension = k - 1;
  if (!regions.is_none()) {
    std::size_t n = 0;
    m.regions = from_numpy<Index>(regions, "regions", 1, &n);
    if (n != count)
      throw InvalidArgumentError("regions: " + std::to_string(n) + " values for " + std::to_string(count) + " cells");
  }
  for (Attribute& a : attributes_from(point_data, vertices, "point_data")) m.set_vertex_attribute(std::move(a));
  for (Attribute& a : attributes_from(cell_data, count, "cell_data")) m.set_cell_attribute(std::move(a));
  validate(m);
  return m;
}

}  // namespace

void bind_mesh(py::module_& m) {
  py::class_<Mesh, MeshPtr>(m, "Mesh", R"(A simplicial mesh: points (n, d) and cells (m, p + 1) of one kind.

Mesh(points, cells, regions=None, point_data=None, cell_data=None) copies the arrays in and
validates them (vertex ids 0-based and in range, coordinates finite). The properties are
read-only numpy views of the mesh's own arrays.)")
      .def(py::init([](const py::object& points, const py::object& cells, const py::object& regions,
                       const py::object& point_data, const py::object& cell_data) {
             return share(make_mesh(points, cells, regions, point_data, cell_data));
           }),
           py::arg("points"), py::arg("cells"), py::arg("regions") = py::none(), py::arg("point_data") = py::none(),
           py::arg("cell_data") = py::none())
      .def_property_readonly(
          "dimension", [](const Mesh& self) { return self.dimension; }, "embedding dimension d (2 or 3)")
      .def_property_readonly(
          "cell_dimension", [](const Mesh& self) { return self.cell_dimension; },
          "topological dimension p of the cells (3 tetrahedra, 2 triangles, 1 segments, 0 points)")
      .def_property_readonly("cell_kind",
                             [](const Mesh& self) { return std::string(cell_kind_name(self.cell_dimension)); })
      .def_property_readonly("vertex_count", &Mesh::vertex_count)
      .def_property_readonly("cell_count", &Mesh::cell_count)
      .def_property_readonly(
          "points",
          [](py::object self) {
            const Mesh& mesh = self.cast<const Mesh&>();
            return view(mesh.points, {static_cast<py::ssize_t>(mesh.vertex_count()), mesh.dimension}, self);
          })
      .def_property_readonly(
          "cells",
          [](py::object self) {
            const Mesh& mesh = self.cast<const Mesh&>();
            return view(mesh.cells, {static_cast<py::ssize_t>(mesh.cell_count()), mesh.vertices_per_cell()}, self);
          })
      .def_property_readonly(
          "regions",
          [](py::object self) -> py::object {
            const Mesh& mesh = self.cast<const Mesh&>();
            if (!mesh.has_regions()) return py::none();
            return view(mesh.regions, {static_cast<py::ssize_t>(mesh.cell_count())}, self);
          },
          "one region id per cell, or None")
      .def_property_readonly("point_data",
                             [](py::object self) {
                               const Mesh& mesh = self.cast<const Mesh&>();
                               py::dict d;
                               for (const Attribute& a : mesh.vertex_attributes)
                                 d[py::str(a.name)] = attribute_view(a, mesh.vertex_count(), self);
                               return d;
                             })
      .def_property_readonly("cell_data",
                             [](py::object self) {
                               const Mesh& mesh = self.cast<const Mesh&>();
                               py::dict d;
                               for (const Attribute& a : mesh.cell_attributes)
                                 d[py::str(a.name)] = attribute_view(a, mesh.cell_count(), self);
                               return d;
                             })
      .def("__repr__", [](const Mesh& self) {
        return "<amesh.Mesh: " + std::to_string(self.cell_count()) + " " +
               std::string(cell_kind_plural(self.cell_dimension)) + ", " + std::to_string(self.vertex_count()) +
               " vertices in R^" + std::to_string(self.dimension) + ">";
      });
}

}  // namespace amesh::python
