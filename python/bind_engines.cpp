// The mesher engines: mesh (a PSLG or PLC) and remesh (a mesh's hull), with the engine's report.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "core/engines/mesher.h"
#include "core/engines/remesh.h"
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
         std::size_t max_cells, const std::map<std::string, double>& options, double time_limit) {
        EngineArgs args{engine,   "constrained", 0.0,       radius_edge, min_dihedral,
                        max_size, true,          max_cells, options,     time_limit};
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
      py::arg("options") = std::map<std::string, double>{}, py::arg("time_limit") = 0.0,
      "A new tetrahedral mesh of a volume mesh's hull (regions kept) or of a closed surface. Returns (mesh, report).");
}

}  // namespace amesh::python
