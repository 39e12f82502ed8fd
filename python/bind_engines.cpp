// The mesher engines: mesh (a PSLG or PLC) and remesh (a mesh's hull), with the engine's report.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "core/engines/compare.h"
#include "core/engines/mesher.h"
#include "core/engines/remesh.h"
#include "core/classify.h"
#include "core/plc.h"
#include "python/bindings.h"

namespace amesh::python {

namespace {

py::dict engine_report_dict(const engines::MeshReport& r) {
  py::dict d;
  d["engine"] = r.engine;
  d["options"] = r.options;
  d["input_points"] = r.input_points;
  d["vertices"] = r.vertices;
  d["cells"] = r.cells;
  d["steiner_points"] = r.steiner_points;
  d["seconds"] = r.seconds;
  d["worker_peak_bytes"] = r.worker_peak_bytes;
  d["warnings"] = r.warnings;
  return d;
}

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
  double time_limit = 0.0;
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
    r.time_limit = time_limit;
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

}  // namespace

void bind_engines(py::module_& m) {
  m.def("engines", &engines::engine_names);
  m.def(
      "mesh",
      [](const Plc& plc, std::optional<std::string> engine, const std::string& triangulation, double min_angle,
         double radius_edge, double min_dihedral, double max_size, bool split_boundary, std::size_t max_cells,
         const std::map<std::string, double>& options, double time_limit) {
        return run_mesher(plc, {engine, triangulation, min_angle, radius_edge, min_dihedral, max_size, split_boundary,
                                max_cells, options, time_limit});
      },
      py::arg("plc"), py::arg("engine") = py::none(), py::arg("triangulation") = "constrained",
      py::arg("min_angle") = 0.0, py::arg("radius_edge") = 0.0, py::arg("min_dihedral") = 0.0,
      py::arg("max_size") = 0.0, py::arg("split_boundary") = true,
      py::arg("max_cells") = engines::MeshRequest::kDefaultMaxCells,
      py::arg("options") = std::map<std::string, double>{}, py::arg("time_limit") = 0.0,
      "Meshes a PSLG or PLC with an engine (engines(); default cgal2d in 2D, tetgen in 3D); time_limit in seconds "
      "(0: none, but 60 s for a bound that may keep the engine from ending). Returns (mesh, report).");
  m.def(
      "remesh",
      [](const Mesh& input, std::optional<std::string> engine, double radius_edge, double min_dihedral, double max_size,
         std::size_t max_cells, const std::map<std::string, double>& options, double time_limit, double min_angle) {
        EngineArgs args{engine,   "constrained", min_angle, radius_edge, min_dihedral,
                        max_size, true,          max_cells, options,     time_limit};
        engines::MeshResult result;
        const engines::MeshRequest request = args.request();
        const bool plane = input.dimension == 2 && input.cell_dimension == 2;
        const std::string name = engine.value_or(engines::default_engine(plane ? 2 : 3));
        {
          py::gil_scoped_release release;
          result = engines::remesh(input, request, name, "mesh");
        }
        return std::make_pair(share(std::move(result.mesh)), engine_report_dict(result.report));
      },
      py::arg("mesh"), py::arg("engine") = py::none(), py::arg("radius_edge") = 0.0, py::arg("min_dihedral") = 0.0,
      py::arg("max_size") = 0.0, py::arg("max_cells") = engines::MeshRequest::kDefaultMaxCells,
      py::arg("options") = std::map<std::string, double>{}, py::arg("time_limit") = 0.0, py::arg("min_angle") = 0.0,
      "A new tetrahedral mesh of a volume mesh's hull (regions kept) or of a closed surface; of a triangle mesh in "
      "the plane, a new triangle mesh of its domain (regions and holes kept; default engine cgal2d, min_angle and "
      "max_size as an area). Returns (mesh, report).");
  m.def(
      "engine_info",
      [](const std::string& name) {
        const auto engine = engines::make_engine(name);
        const engines::Capabilities c = engine->capabilities();
        py::dict d;
        d["name"] = engine->name();
        d["description"] = engine->description();
        d["guarantees"] = c.guarantees;
        d["dimension"] = c.dimension;
        py::list options;
        for (const engines::EngineOption& o : c.option_info)
          options.append(py::dict(py::arg("name") = o.name, py::arg("min") = o.min, py::arg("max") = o.max,
                                  py::arg("default") = o.fallback, py::arg("whole") = o.whole,
                                  py::arg("what") = o.what));
        d["options"] = options;
        return d;
      },
      py::arg("engine"),
      "What an engine is and promises, with its own options (name, range, default, meaning), as the studio's "
      "Remesh dialog shows them.");
  m.def(
      "compare_engines",
      [](const py::object& input, std::optional<std::vector<std::string>> names, double radius_edge,
         double min_dihedral, double min_angle, double max_size, std::size_t max_cells,
         const std::map<std::string, std::map<std::string, double>>& options, double time_limit) {
        engines::CompareRequest request;
        if (names) request.engines = *names;
        request.bounds.radius_edge = radius_edge;
        request.bounds.min_dihedral = min_dihedral;
        request.bounds.min_angle = min_angle;
        request.bounds.max_size = max_size;
        request.bounds.max_cells = max_cells;
        request.bounds.time_limit = time_limit;
        request.engine_options = options;
        const Mesh* mesh = nullptr;
        const Plc* plc = nullptr;
        if (py::isinstance<Plc>(input))
          plc = &input.cast<const Plc&>();
        else
          mesh = &input.cast<const Mesh&>();
        std::vector<engines::EngineRow> rows;
        {
          py::gil_scoped_release release;
          rows = engines::compare_engines(mesh, plc, request, "input");
        }
        py::list out;
        for (engines::EngineRow& row : rows) {
          py::dict d;
          d["engine"] = row.engine;
          d["outcome"] = std::string(engines::outcome_name(row.outcome));
          d["why"] = row.why;
          if (row.mesh) {
            d["cells"] = row.cells;
            d["vertices"] = row.vertices;
            d["min_angle"] = row.min_angle;
            d["max_angle"] = row.max_angle;
            d["min_shape"] = row.min_shape;
            py::dict bad;
            for (const ClassCount& c : row.classes) bad[py::str(std::string(class_name(c.cell_class)))] = c.count;
            d["bad_classes"] = bad;
            d["seconds"] = row.seconds;
            d["peak_bytes"] = row.peak_bytes;
            d["report"] = engine_report_dict(row.report);
            d["mesh"] = share(Mesh(*row.mesh));
          }
          out.append(d);
        }
        return out;
      },
      py::arg("input"), py::arg("engines") = py::none(), py::arg("radius_edge") = 0.0, py::arg("min_dihedral") = 0.0,
      py::arg("min_angle") = 0.0, py::arg("max_size") = 0.0,
      py::arg("max_cells") = engines::MeshRequest::kDefaultMaxCells,
      py::arg("options") = std::map<std::string, std::map<std::string, double>>{}, py::arg("time_limit") = 0.0,
      "Meshes a mesh (its hull, as remesh) or a PLC/PSLG (as mesh) with each engine (default: every engine of its "
      "dimension) under the same bounds; options: {engine: {name: value}}. One dict per engine: outcome "
      "('meshed', 'refused', 'failed'), why, cells, vertices, min_angle/max_angle (dihedral in 3D), min_shape, "
      "bad_classes, seconds, peak_bytes (the worker's) and the mesh, as amesh compare-engines prints them.");
}

}  // namespace amesh::python
