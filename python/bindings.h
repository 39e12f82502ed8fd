// What the binding files of the module amesh._amesh share: numpy arrays in and out, core report
// trees as Python objects, the Mesh holder, and one bind_<subject> per subject (bind_<subject>.cpp),
// called in this order by PYBIND11_MODULE (amesh_module.cpp).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/mesh.h"
#include "core/report_tree.h"

namespace py = pybind11;

namespace amesh::python {

// ---- arrays ----

// A computed vector handed to numpy without a copy: the array owns it through a capsule.
template <class T>
py::array_t<T> to_numpy(std::vector<T>&& values, std::vector<py::ssize_t> shape = {}) {
  auto* owner = new std::vector<T>(std::move(values));
  py::capsule free_owner(owner, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  if (shape.empty()) shape = {static_cast<py::ssize_t>(owner->size())};
  return py::array_t<T>(shape, owner->data(), free_owner);
}

// A read-only view of a mesh's vector, alive as long as `base` (the Python Mesh).
template <class T>
py::array_t<T> view(const std::vector<T>& values, std::vector<py::ssize_t> shape, py::handle base) {
  py::array_t<T> a(shape, values.data(), base);
  a.attr("flags").attr("writeable") = false;
  return a;
}

// A C-contiguous copy of `obj` as T with `columns` columns (0: any; 1-D arrays allowed then).
// Integer targets take integer arrays only (a float id is refused, not truncated), each value in
// T's range (an int64 id of 2^32 is refused, not wrapped).
template <class T>
std::vector<T> from_numpy(const py::handle& obj, const char* what, int columns, std::size_t* rows_out = nullptr,
                          int* columns_out = nullptr) {
  if constexpr (std::is_integral_v<T>) {
    // Without forcecast numpy converts only what it can convert safely: no floats.
    auto wide = py::array_t<std::int64_t, py::array::c_style>::ensure(obj);
    if (!wide) throw InvalidArgumentError(std::string(what) + ": expected an array of integers (within int64)");
    for (py::ssize_t i = 0; i < wide.size(); ++i) {
      const std::int64_t v = wide.data()[i];
      if (v < std::numeric_limits<T>::min() || v > std::numeric_limits<T>::max()) {
        throw InvalidArgumentError(std::string(what) + ": value " + std::to_string(v) + " is out of range");
      }
    }
  }
  auto a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a) throw InvalidArgumentError(std::string(what) + ": not an array of numbers");
  if (a.ndim() != 1 && a.ndim() != 2)
    throw InvalidArgumentError(std::string(what) + ": expected a 1-D or 2-D array, got " + std::to_string(a.ndim()) +
                               " dimensions");
  const std::size_t rows = static_cast<std::size_t>(a.shape(0));
  const int cols = a.ndim() == 2 ? static_cast<int>(a.shape(1)) : 1;
  if (columns > 0 && cols != columns) {
    throw InvalidArgumentError(std::string(what) + ": expected " + std::to_string(columns) + " columns, got " +
                               std::to_string(cols));
  }
  if (rows_out) *rows_out = rows;
  if (columns_out) *columns_out = cols;
  return std::vector<T>(a.data(), a.data() + a.size());
}

// ---- meshes ----

// Meshes are held by shared_ptr: a Mesh handed to Python is a new (immutable) one.
using MeshPtr = std::shared_ptr<Mesh>;
inline MeshPtr share(Mesh&& m) { return std::make_shared<Mesh>(std::move(m)); }

// ---- reports as dicts ----

// A core report tree as Python objects: maps as dicts, lists as lists, numeric arrays as numpy
// arrays (the same schema as the CLI's JSON, docs/reports.md).
py::object to_python(const report::Node& n);

// ---- the subjects, in the module's order ----

// The module's exceptions and the remedy translator: first, before anything that throws.
void bind_errors(py::module_& m);
// The class Mesh.
void bind_mesh(py::module_& m);
// The class Plc (a mesher's input).
void bind_plc(py::module_& m);
// Reading and writing meshes and .poly files, the formats.
void bind_files(py::module_& m);
// Quality measures, classification, evaluation, angle histograms.
void bind_quality(py::module_& m);
// Hulls and their report.
void bind_hull(py::module_& m);
// The mesher engines: mesh and remesh.
void bind_engines(py::module_& m);
// Image meshing.
void bind_image(py::module_& m);
void bind_volume(py::module_& m);
// Refinement.
void bind_refine(py::module_& m);
// Collision of two meshes.
void bind_collision(py::module_& m);

}  // namespace amesh::python
