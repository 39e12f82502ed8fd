// The Python module amesh._amesh (pybind11): meshes as numpy arrays, the file formats, evaluation,
// hulls, the mesher engines, image meshing, refinement and collision.
//
// A Mesh is immutable from Python: its arrays come out as read-only numpy views of the C++ vectors
// (no copy; the view keeps the Mesh alive), and a changed mesh is a new Mesh. Arrays going in are
// copied once into the mesh (it owns its vectors). Computed per-cell arrays move into numpy
// without a copy. Long computations release the GIL. Errors become Python exceptions of the
// module (ParseError, InvalidMeshError, EngineError; subclasses of ValueError, OSError or
// RuntimeError) carrying the C++ message: which file, which line, what is wrong.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <limits>
#include <type_traits>
#include <vector>

#include "core/classify.h"
#include "core/collision/collision.h"
#include "core/engines/mesher.h"
#include "core/engines/remesh.h"
#include "core/engines/versions.h"
#include "core/errors.h"
#include "core/evaluation.h"
#include "core/geometry.h"
#include "core/hull.h"
#include "core/image/image.h"
#include "core/image/image_mesher.h"
#include "core/io/image_io.h"
#include "core/io/mesh_io.h"
#include "core/io/poly_io.h"
#include "core/plc.h"
#include "core/progress.h"
#include "core/quality.h"
#include "core/image/image_report.h"
#include "core/refine/refine.h"
#include "core/refine/refine_report.h"
#include "core/report_tree.h"

namespace py = pybind11;
using namespace amesh;

namespace {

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

py::array attribute_view(const Attribute& a, std::size_t items, py::handle base) {
  const auto n = static_cast<py::ssize_t>(items);
  if (a.components == 1) return view(a.values, {n}, base);
  return view(a.values, {n, static_cast<py::ssize_t>(a.components)}, base);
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

using MeshPtr = std::shared_ptr<Mesh>;
MeshPtr share(Mesh&& m) { return std::make_shared<Mesh>(std::move(m)); }

// ---- reports as dicts ----

// A core report tree as Python objects: maps as dicts, lists as lists, numeric arrays as numpy
// arrays (the same schema as the CLI's JSON, docs/reports.md).
py::object to_python(const report::Node& n) {
  using K = report::Node::Kind;
  switch (n.kind()) {
    case K::Null:
      return py::none();
    case K::Bool:
      return py::bool_(n.as_bool());
    case K::Int:
      return py::int_(n.as_int());
    case K::UInt:
      return py::int_(n.as_uint());
    case K::Real:
      return py::float_(n.as_real());
    case K::Text:
      return py::str(n.as_text());
    case K::List: {
      py::list l;
      for (const auto& item : n.items()) l.append(to_python(item));
      return l;
    }
    case K::Map: {
      py::dict d;
      for (std::size_t i = 0; i < n.keys().size(); ++i) d[py::str(n.keys()[i])] = to_python(n.items()[i]);
      return d;
    }
    case K::Ints:
      return to_numpy(std::vector<std::int64_t>(n.int_values()));
    case K::Reals:
      return to_numpy(std::vector<double>(n.real_values()));
  }
  return py::none();
}

py::dict histogram_dict(const Histogram& h) { return py::dict(to_python(report::histogram_node(h))); }

py::dict summary_dict(const QualitySummary& s) { return py::dict(to_python(report::summary_node(s))); }

py::dict class_counts_dict(const std::vector<ClassCount>& counts) {
  py::dict d;
  for (const ClassCount& c : counts) d[py::str(std::string(class_name(c.cell_class)))] = c.count;
  return d;
}

py::dict classification_dict(Classification&& c) {
  py::dict d;
  d["counts"] = class_counts_dict(class_counts(c));
  d["degenerate_count"] = degenerate_count(c);
  std::vector<std::uint8_t> codes(c.classes.size());
  for (std::size_t i = 0; i < codes.size(); ++i) codes[i] = static_cast<std::uint8_t>(c.classes[i]);
  d["classes"] = to_numpy(std::move(codes));
  d["degrees"] = to_numpy(std::move(c.degrees));
  d["degenerate"] = to_numpy(std::move(c.degenerate));
  return d;
}

py::dict engine_report_dict(const engines::MeshReport& r) {
  py::dict d;
  d["engine"] = r.engine;
  d["options"] = r.options;
  d["input_points"] = r.input_points;
  d["vertices"] = r.vertices;
  d["cells"] = r.cells;
  d["steiner_points"] = r.steiner_points;
  d["seconds"] = r.seconds;
  d["warnings"] = r.warnings;
  return d;
}

py::dict image_report_dict(const image::ImageMeshReport& r) { return py::dict(to_python(image::report_node(r))); }

py::dict hull_report_dict(const HullReport& r) {
  py::dict d;
  d["faces"] = r.faces;
  d["interface_faces"] = r.interface_faces;
  d["vertices"] = r.vertices;
  d["components"] = r.components;
  d["closed"] = r.closed;
  d["manifold"] = r.manifold;
  d["euler_characteristic"] = r.euler_characteristic;
  d["genus"] = r.genus ? py::object(py::int_(*r.genus)) : py::object(py::none());
  d["area"] = r.area;
  if (r.volume_check) {
    d["mesh_measure"] = r.mesh_measure;
    d["enclosed_measure"] = r.enclosed_measure;
  }
  return d;
}

// ---- requests ----

engines::Triangulation parse_triangulation(const std::string& name) {
  if (name == "constrained") return engines::Triangulation::Constrained;
  if (name == "conforming") return engines::Triangulation::Conforming;
  if (name == "delaunay") return engines::Triangulation::Delaunay;
  throw InvalidArgumentError("unknown triangulation '" + name + "' (constrained, conforming, delaunay)");
}

struct EngineArgs {
  std::optional<std::string> engine;
  std::string triangulation;
  double min_angle, radius_edge, min_dihedral, max_size;
  bool split_boundary;
  std::size_t max_cells;
  std::map<std::string, double> options;
  engines::MeshRequest request() const {
    engines::MeshRequest r;
    r.triangulation = parse_triangulation(triangulation);
    r.min_angle = min_angle;
    r.radius_edge = radius_edge;
    r.min_dihedral = min_dihedral;
    r.max_size = max_size;
    r.split_boundary = split_boundary;
    r.max_cells = max_cells;
    r.engine_options = options;
    return r;
  }
};

std::pair<MeshPtr, py::dict> run_mesher(const Plc& plc, const EngineArgs& args) {
  engines::MeshRequest request = args.request();
  request.input = plc;
  const std::string name = args.engine.value_or(engines::default_engine(plc.dimension));
  const auto engine = engines::make_engine(name);
  engines::check_options(*engine, request);
  engines::check_input(*engine, request);
  engines::MeshResult result;
  {
    py::gil_scoped_release release;
    result = engine->mesh(request);
  }
  return {share(std::move(result.mesh)), engine_report_dict(result.report)};
}

image::Image image_from_array(const py::array& array) {
  if (array.ndim() != 2 && array.ndim() != 3)
    throw InvalidArgumentError("image: expected an array of shape (height, width) or (height, width, channels)");
  const int channels = array.ndim() == 3 ? static_cast<int>(array.shape(2)) : 1;
  if (channels < 1 || channels > 4)
    throw InvalidArgumentError("image: 1 to 4 channels (grey, grey+alpha, RGB, RGBA), got " + std::to_string(channels));
  double scale = 1.0;  // to the 0..255 scale of image::Image
  int bits = 8;
  if (py::isinstance<py::array_t<std::uint8_t>>(array)) {
    scale = 1.0;
  } else if (py::isinstance<py::array_t<std::uint16_t>>(array)) {
    scale = 255.0 / 65535.0;
    bits = 16;
  } else if (py::isinstance<py::array_t<float>>(array) || py::isinstance<py::array_t<double>>(array)) {
    scale = 255.0;  // floats in 0..1
    bits = 32;
  } else {
    throw InvalidArgumentError("image: dtype must be uint8, uint16 or float (0..1)");
  }
  const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
  image::Image img;
  img.height = static_cast<int>(array.shape(0));
  img.width = static_cast<int>(array.shape(1));
  if (img.width < 1 || img.height < 1) throw InvalidArgumentError("image: empty");
  img.source = "array";
  img.source_channels = channels;
  img.source_bits = bits;
  // uint8 arrays go into the byte store (as 8-bit files do), the others into floats.
  auto fill = [&](auto* out_store) {
    using T = std::remove_reference_t<decltype(*out_store)>;
    const double* v = values.data();
    for (std::size_t p = 0; p < img.pixel_count(); ++p) {
      const double* px = v + p * static_cast<std::size_t>(channels);
      T* out = out_store + p * 4;
      for (int c = 0; c < channels; ++c) {
        if (!std::isfinite(px[c])) throw InvalidArgumentError("image: pixel " + std::to_string(p) + " is not finite");
      }
      const bool grey = channels <= 2;
      for (int c = 0; c < 3; ++c) out[c] = static_cast<T>((grey ? px[0] : px[c]) * scale);
      out[3] = channels == 2 || channels == 4 ? static_cast<T>(px[channels - 1] * scale) : static_cast<T>(255);
    }
  };
  if (bits == 8) {
    img.rgba8.resize(img.pixel_count() * 4);
    fill(img.rgba8.data());
  } else {
    img.rgba.resize(img.pixel_count() * 4);
    fill(img.rgba.data());
  }
  return img;
}

refine::Target make_target(const std::string& measure, std::optional<double> below,
                           const std::vector<std::string>& classes, double min_degree) {
  refine::Target t;
  t.measure = parse_measure(measure);
  if (below) t.threshold = *below;
  for (const std::string& c : classes) t.classes.push_back(parse_cell_class(c));
  t.min_degree = min_degree;
  return t;
}

std::array<double, 3> triple(const std::vector<double>& v, const char* what) {
  if (v.size() != 3 && v.size() != 2) throw InvalidArgumentError(std::string(what) + ": 2 or 3 numbers");
  return {v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

}  // namespace

PYBIND11_MODULE(_amesh, m) {
  m.doc() =
      "Adaptive Mesh Studio's core: meshes, formats, quality, hulls, engines, image meshing, refinement, collision";
  m.attr("__version__") = engines::amesh_version();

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
          advice = "amesh.remesh(B) tetrahedralises it";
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

  py::class_<Plc, std::shared_ptr<Plc>>(m, "Plc",
                                        R"(A mesher's input: a 2D PSLG (points and segments) or a 3D PLC (facets).

Plc(points, segments=None, holes=None, regions=None) builds a 2D PSLG: points (n, 2), segments
(k, 2) point ids, holes (h, 2) seed points, regions a list of (x, y, id[, max_area]). A 3D PLC comes
from read_plc (.poly) or plc_from_surface.)")
      .def(py::init([](const py::object& points, const py::object& segments, const py::object& holes,
                       const py::object& regions) {
             auto plc = std::make_shared<Plc>();
             plc->dimension = 2;
             plc->points = from_numpy<double>(points, "points", 2);
             if (!segments.is_none()) plc->segments = from_numpy<Index>(segments, "segments", 2);
             for (Index s : plc->segments) {
               if (s < 0 || static_cast<std::size_t>(s) >= plc->point_count()) {
                 throw InvalidArgumentError("segments: point id " + std::to_string(s) + " is out of range");
               }
             }
             if (!holes.is_none()) plc->holes = from_numpy<double>(holes, "holes", 2);
             if (!regions.is_none()) {
               for (const auto& r : regions.cast<std::vector<std::vector<double>>>()) {
                 if (r.size() < 3 || r.size() > 4)
                   throw InvalidArgumentError("regions: each is (x, y, id[, max_area])");
                 plc->regions.push_back({{r[0], r[1], 0.0}, r[2], r.size() == 4 ? r[3] : -1.0});
               }
             }
             return plc;
           }),
           py::arg("points"), py::arg("segments") = py::none(), py::arg("holes") = py::none(),
           py::arg("regions") = py::none())
      .def_property_readonly("dimension", [](const Plc& self) { return self.dimension; })
      .def_property_readonly("point_count", &Plc::point_count)
      .def_property_readonly(
          "points",
          [](py::object self) {
            const Plc& plc = self.cast<const Plc&>();
            return view(plc.points, {static_cast<py::ssize_t>(plc.point_count()), plc.dimension}, self);
          })
      .def_property_readonly("segment_count", [](const Plc& self) { return self.segments.size() / 2; })
      .def_property_readonly("facet_count", [](const Plc& self) { return self.facets.size(); })
      .def("__repr__", [](const Plc& self) {
        return "<amesh.Plc: " + std::to_string(self.dimension) + "D, " + std::to_string(self.point_count()) +
               " points, " +
               (self.dimension == 2 ? std::to_string(self.segments.size() / 2) + " segments>"
                                    : std::to_string(self.facets.size()) + " facets>");
      });

  // ---- files ----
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

  // ---- evaluation ----
  m.def("measures", [] {
    std::vector<std::string> out;
    for (QualityMeasure q : all_quality_measures()) out.emplace_back(measure_name(q));
    return out;
  });
  m.def(
      "class_names",
      [] {
        std::vector<std::string> out;
        for (int c = 0; c <= static_cast<int>(CellClass::Sliver); ++c)
          out.emplace_back(class_name(static_cast<CellClass>(c)));
        return out;
      },
      "Names of the class codes evaluate() and classify() return, by code.");
  m.def(
      "quality",
      [](const Mesh& mesh, const std::string& measure) {
        const QualityMeasure q = parse_measure(measure);
        std::vector<double> values;
        {
          py::gil_scoped_release release;
          values = cell_quality(mesh, q);
        }
        return to_numpy(std::move(values));
      },
      py::arg("mesh"), py::arg("measure") = "shape", "Per-cell quality (measures() lists the names).");
  m.def(
      "quality_summary",
      [](const Mesh& mesh, const std::string& measure) {
        const QualityMeasure q = parse_measure(measure);
        QualitySummary s;
        {
          py::gil_scoped_release release;
          s = quality_summary(cell_quality(mesh, q), q);
        }
        return summary_dict(s);
      },
      py::arg("mesh"), py::arg("measure") = "shape");
  m.def(
      "evaluate",
      [](const Mesh& mesh) {
        CellEvaluation e;
        {
          py::gil_scoped_release release;
          e = evaluate_cells(mesh);
        }
        py::dict d = classification_dict(std::move(e.classification));
        d["shape"] = to_numpy(std::move(e.shape));
        d["min_angle"] = to_numpy(std::move(e.min_angle));
        d["max_angle"] = to_numpy(std::move(e.max_angle));
        return d;
      },
      py::arg("mesh"),
      "Shape quality, min and max (dihedral) angle in degrees, class code, degree (percent) and "
      "degenerate flag of every cell, with the counts per class.");
  m.def(
      "classify",
      [](const Mesh& mesh) {
        Classification c;
        {
          py::gil_scoped_release release;
          c = classify_cells(mesh);
        }
        return classification_dict(std::move(c));
      },
      py::arg("mesh"));
  m.def(
      "cell_angles",
      [](const Mesh& mesh, std::size_t cell) {
        if (cell >= mesh.cell_count()) throw InvalidArgumentError("cell " + std::to_string(cell) + " is out of range");
        return cell_angles(mesh, cell);
      },
      py::arg("mesh"), py::arg("cell"), "The angles (triangles) or dihedral angles (tetrahedra) of one cell, degrees.");
  m.def(
      "angle_histogram",
      [](const Mesh& mesh, double bin_width) { return histogram_dict(angle_histogram(mesh, bin_width)); },
      py::arg("mesh"), py::arg("bin_width") = 5.0);
  m.def(
      "total_measure", [](const Mesh& mesh) { return total_measure(mesh); }, py::arg("mesh"));

  // ---- hull ----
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

  // ---- engines ----
  m.def("engines", &engines::engine_names);
  m.def(
      "mesh",
      [](const Plc& plc, std::optional<std::string> engine, const std::string& triangulation, double min_angle,
         double radius_edge, double min_dihedral, double max_size, bool split_boundary, std::size_t max_cells,
         const std::map<std::string, double>& options) {
        return run_mesher(plc, {engine, triangulation, min_angle, radius_edge, min_dihedral, max_size, split_boundary,
                                max_cells, options});
      },
      py::arg("plc"), py::arg("engine") = py::none(), py::arg("triangulation") = "constrained",
      py::arg("min_angle") = 0.0, py::arg("radius_edge") = 0.0, py::arg("min_dihedral") = 0.0,
      py::arg("max_size") = 0.0, py::arg("split_boundary") = true,
      py::arg("max_cells") = engines::MeshRequest::kDefaultMaxCells,
      py::arg("options") = std::map<std::string, double>{},
      "Meshes a PSLG or PLC with an engine (engines(); default cgal2d in 2D, tetgen in 3D). Returns (mesh, report).");
  m.def(
      "remesh",
      [](const Mesh& input, std::optional<std::string> engine, double radius_edge, double min_dihedral, double max_size,
         std::size_t max_cells, const std::map<std::string, double>& options) {
        EngineArgs args{engine, "constrained", 0.0, radius_edge, min_dihedral, max_size, true, max_cells, options};
        engines::MeshResult result;
        const engines::MeshRequest request = args.request();
        const std::string name = engine.value_or(engines::default_engine(3));
        {
          py::gil_scoped_release release;
          result = engines::remesh(input, request, name, "mesh");
        }
        return std::make_pair(share(std::move(result.mesh)), engine_report_dict(result.report));
      },
      py::arg("mesh"), py::arg("engine") = py::none(), py::arg("radius_edge") = 0.0, py::arg("min_dihedral") = 0.0,
      py::arg("max_size") = 0.0, py::arg("max_cells") = engines::MeshRequest::kDefaultMaxCells,
      py::arg("options") = std::map<std::string, double>{},
      "A new tetrahedral mesh of a volume mesh's hull (regions kept) or of a closed surface. Returns (mesh, report).");

  // ---- image meshing ----
  m.def(
      "mesh_image",
      [](const py::object& source, double threshold, int thinning, const std::string& mode, double min_angle,
         double max_area, int classes, const std::vector<std::string>& ignore, bool ignore_transparent,
         bool auto_background, const std::string& engine, const std::string& strategy, std::size_t vertices,
         double psnr, const std::string& colours, bool flips) {
        image::Image img;
        if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
          const std::string path = py::str(py::module_::import("os").attr("fsdecode")(source));
          py::gil_scoped_release release;
          img = io::read_image(path);
        } else {
          img = image_from_array(source.cast<py::array>());
        }
        image::ImageMeshParams p;
        p.strategy = image::parse_strategy(strategy);
        if (p.strategy == image::Strategy::Error && (vertices > 0) == (psnr > 0))
          throw InvalidArgumentError("strategy 'error' needs exactly one of vertices=N and psnr=DB");
        if (p.strategy == image::Strategy::Threshold && (vertices > 0 || psnr > 0))
          throw InvalidArgumentError("vertices and psnr belong to strategy='error'");
        p.vertices = vertices;
        p.psnr_db = psnr;
        p.flips = flips;
        p.remesh.colours = image::parse_vertex_colours(colours);
        p.threshold_percent = threshold;
        p.thinning_iterations = thinning;
        p.remesh.mode = image::parse_fill_mode(mode);
        p.remesh.min_angle = min_angle;
        p.remesh.max_area = max_area;
        p.remesh.classes = classes;
        p.remesh.engine = engine;
        for (const std::string& layer : ignore) p.layers.ignore.push_back(image::parse_ignore_layer(layer));
        p.layers.ignore_transparent = ignore_transparent;
        p.layers.auto_background = auto_background;
        image::ImageMeshResult result;
        {
          py::gil_scoped_release release;
          result = image::mesh_image(img, p);
        }
        return std::make_pair(share(std::move(result.mesh)), image_report_dict(result.report));
      },
      py::arg("image"), py::arg("threshold") = 4.0, py::arg("thinning") = 0, py::arg("mode") = "fill",
      py::arg("min_angle") = 0.0, py::arg("max_area") = 0.0, py::arg("classes") = 0,
      py::arg("ignore") = std::vector<std::string>{}, py::arg("ignore_transparent") = true,
      py::arg("auto_background") = false, py::arg("engine") = "cgal2d", py::arg("strategy") = "threshold",
      py::arg("vertices") = 0, py::arg("psnr") = 0.0, py::arg("colours") = "auto", py::arg("flips") = true,
      R"(Meshes an image (a file path, or an array (h, w[, c]) of uint8, uint16 or floats in 0..1): the
thesis' threshold method (strategy="threshold", threshold, thinning) or error-driven greedy insertion
(strategy="error" with vertices=N, every vertex counted, or psnr=DB, the fewest vertices reaching it).
colours: "sampled", "fitted" (least squares) or "auto" (sampled for threshold, fitted for error).
flips: the error strategy's own triangulation with data-dependent edge flips (False: the engine's
Delaunay triangulation of the chosen pixels); under min_angle/max_area, the engine's quality mesh
with its vertices moved and edges flipped within the bounds (False: as the engine made it).
Returns (mesh, report) with the vertex and cell colours as point/cell data "color" and the report's
fidelity (psnr_db) computed with those colours.)");

  // ---- refinement ----
  m.def(
      "refine",
      [](const Mesh& input, const std::string& measure, std::optional<double> below,
         const std::vector<std::string>& classes, double min_degree, const std::string& boundary,
         const std::string& strategy, int max_iterations, double time_limit, double max_growth, bool insertion,
         const std::map<std::string, double>& also) {
        refine::RefineParams p;
        p.target = make_target(measure, below, classes, min_degree);
        for (const auto& [name, threshold] : also) p.target.also.push_back({parse_measure(name), threshold});
        p.boundary = refine::parse_boundary_policy(boundary);
        p.strategy = refine::parse_strategy(strategy);
        p.max_iterations = max_iterations;
        p.time_limit = time_limit;
        p.max_growth = max_growth;
        p.insertion = insertion;
        p.publish = false;
        refine::RefineResult r;
        {
          py::gil_scoped_release release;
          r = refine::refine(input, p);
        }
        const refine::MeshFigures before = refine::mesh_figures(input, p.target);
        const refine::MeshFigures after = refine::mesh_figures(r.mesh, p.target);
        py::dict d(to_python(refine::report_node(p, r, before, after)));
        return std::make_pair(share(std::move(r.mesh)), d);
      },
      py::arg("mesh"), py::arg("measure") = "shape", py::arg("below") = py::none(),
      py::arg("classes") = std::vector<std::string>{}, py::arg("min_degree") = 0.0, py::arg("boundary") = "keep",
      py::arg("strategy") = "auto", py::arg("max_iterations") = 50, py::arg("time_limit") = 0.0,
      py::arg("max_growth") = 3.0, py::arg("insertion") = true, py::arg("also") = std::map<std::string, double>{},
      "Improves the cells that miss the target without ever making the worst cell worse. also: further bounds every "
      "cell "
      "must meet, e.g. {\"max-dihedral\": 140, \"shape\": 0.3}. Returns (mesh, report with history).");

  // ---- collision ----
  m.def(
      "collide",
      [](const Mesh& a, const Mesh& b, const std::string& mode, bool contact, const std::vector<double>& move,
         double degrees, const std::vector<double>& axis, const std::vector<double>& pivot, int steps) {
        if (steps < 1) throw InvalidArgumentError("steps must be at least 1");
        collision::Options o;
        o.mode = collision::parse_mode(mode);
        o.contact = contact;
        collision::Path path;
        path.move = triple(move, "move");
        path.degrees = degrees;
        path.axis = triple(axis, "axis");
        path.pivot = triple(pivot, "pivot");
        path.steps = steps;
        // Without a motion B stays in place: one step.
        const bool moves = steps > 1 || degrees != 0 || path.move != std::array<double, 3>{0, 0, 0};
        const int last = moves ? steps : 0;
        std::vector<collision::StepResult> results;
        {
          py::gil_scoped_release release;
          collision::Collider collider(a, b, o);
          for (int k = 0; k <= last; ++k) results.push_back(collider.run(path.at_step(k)));
        }
        py::list out;
        for (collision::StepResult& s : results) {
          py::dict d;
          d["tagged_count"] = s.tagged_count;
          d["involved_count"] = s.involved_count;
          d["vertices_inside"] = s.vertices_inside;
          d["vertex_rule_count"] = s.vertex_rule_count;
          d["seconds"] = s.seconds;
          d["tagged"] = to_numpy(std::move(s.tagged));
          d["involved"] = to_numpy(std::move(s.involved));
          out.append(d);
        }
        return out;
      },
      py::arg("a"), py::arg("b"), py::arg("mode") = "vertex", py::arg("contact") = false,
      py::arg("move") = std::vector<double>{0, 0, 0}, py::arg("degrees") = 0.0,
      py::arg("axis") = std::vector<double>{0, 0, 1}, py::arg("pivot") = std::vector<double>{0, 0, 0},
      py::arg("steps") = 1,
      R"(The cells of A that collide with B as B moves (rotation about pivot by up to `degrees`, translation
by up to `move`, in `steps` steps; without a move, one step with B in place). Returns one dict per
step with the per-cell flags "tagged" (A) and "involved" (B) and their counts.)");
  m.def(
      "collision_free",
      [](const Mesh& a, const py::object& tagged) {
        collision::StepResult s;
        std::size_t n = 0;
        s.tagged = from_numpy<std::uint8_t>(tagged, "tagged", 1, &n);
        if (n != a.cell_count())
          throw InvalidArgumentError("tagged: " + std::to_string(n) + " flags for " + std::to_string(a.cell_count()) +
                                     " cells");
        return share(collision::collision_free(a, s));
      },
      py::arg("a"), py::arg("tagged"), "A without its tagged cells (vertices compacted; regions and attributes kept).");
}
