#include <algorithm>
#include <sstream>
#include <iomanip>
#include <optional>
#include <cmath>

#include "core/numbers.h"
#include "core/engines/engine_factories.h"
#include "core/engines/mesher.h"

namespace amesh::engines {

std::vector<std::string> engine_names() {
  return {"cgal2d", "tetgen", "cgal3d", "netgen", "gmsh", "netgen2d", "gmsh2d"};
}

std::unique_ptr<Mesher> make_engine(const std::string& name) {
  if (name == "cgal2d") return make_cgal2d_engine();
  if (name == "tetgen") return make_tetgen_engine();
  if (name == "cgal3d") return make_cgal3d_engine();
  if (name == "netgen") return make_netgen_engine();
  if (name == "gmsh") return make_gmsh_engine();
  if (name == "netgen2d") return make_netgen2d_engine();
  if (name == "gmsh2d") return make_gmsh2d_engine();
  std::string known;
  for (const auto& n : engine_names()) known += (known.empty() ? "" : ", ") + n;
  throw InvalidArgumentError("unknown engine '" + name + "' (available: " + known + ")");
}

MeshResult Mesher::refine_mesh(const Mesh&, const MeshRequest&, const CancelFlag*) const {
  throw InvalidArgumentError("engine " + name() + " cannot refine an existing mesh");
}

MeshResult Mesher::mesh_volume(const volume::Volume&, const MeshRequest&, const CancelFlag*) const {
  throw InvalidArgumentError("engine " + name() + " cannot mesh 3D images");
}

MeshResult begin_result(const Mesher& engine, const MeshRequest& request) {
  MeshResult result;
  result.report.engine = engine.name();
  result.report.input_points = request.input.point_count();
  return result;
}

namespace {

// The bounding box of a PLC's points: lo[k], hi[k] for k < dimension (the PLC has points).
void plc_box(const Plc& plc, double* lo, double* hi) {
  const auto d = static_cast<std::size_t>(plc.dimension);
  for (std::size_t k = 0; k < d; ++k) {
    lo[k] = hi[k] = plc.points[k];
    for (std::size_t v = 1; v < plc.point_count(); ++v) {
      lo[k] = std::min(lo[k], plc.points[d * v + k]);
      hi[k] = std::max(hi[k], plc.points[d * v + k]);
    }
  }
}

}  // namespace

void finish_report(MeshResult& result, const MeshRequest& request, std::chrono::steady_clock::time_point start) {
  MeshReport& report = result.report;
  report.vertices = result.mesh.vertex_count();
  report.cells = result.mesh.cell_count();
  const std::size_t given =
      request.input.point_count() + request.extra_points.size() / static_cast<std::size_t>(request.input.dimension);
  report.steiner_points = report.vertices > given ? report.vertices - given : 0;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (request.max_cells > 0 && report.cells > request.max_cells) {
    throw EngineError(report.engine + ": the mesh has " + std::to_string(report.cells) +
                          " cells, more than the cell budget of " + std::to_string(request.max_cells),
                      Remedy::RaiseCellBudget);
  }
  // A hole seed beyond the input's bounding box removes nothing: say so (in 2D cgal2d tells
  // exactly whether a seed lies outside the domain).
  const Plc& plc = request.input;
  const auto d = static_cast<std::size_t>(plc.dimension);
  if (d == 3 && plc.point_count() > 0) {
    double lo[3], hi[3];
    plc_box(plc, lo, hi);
    for (std::size_t h = 0; h + 3 <= plc.holes.size(); h += 3) {
      const double* p = plc.holes.data() + h;
      bool outside = false;
      for (std::size_t k = 0; k < 3; ++k) outside |= p[k] < lo[k] || p[k] > hi[k];
      if (outside) {
        report.warnings.push_back("hole " + std::to_string(h / 3 + 1) + " at (" + std::to_string(p[0]) + ", " +
                                  std::to_string(p[1]) + ", " + std::to_string(p[2]) +
                                  ") lies outside the input's bounding box: it removes nothing");
      }
    }
  }
}

std::string default_engine(int dimension) { return dimension == 2 ? "cgal2d" : "tetgen"; }

namespace {

// What the input itself asks of the engine and it cannot do (its dimension, points, regions,
// holes), or nothing.
std::optional<std::string> input_problem(const Mesher& engine, const MeshRequest& request) {
  const Capabilities c = engine.capabilities();
  const std::string who = "engine " + engine.name() + " cannot ";
  if (request.input.dimension != c.dimension) {
    std::string others;
    for (const std::string& n : engine_names())
      if (make_engine(n)->capabilities().dimension == request.input.dimension)
        others += (others.empty() ? "" : ", ") + n;
    return who + "mesh a " + std::to_string(request.input.dimension) + "D input (it meshes " +
           std::to_string(c.dimension) + "D input" +
           (others.empty() ? std::string() : "; " + std::to_string(request.input.dimension) + "D engines: " + others) +
           ")";
  }
  if (request.input.point_count() == 0) return std::string("the input has no points");
  if (!request.input.regions.empty() && !c.regions)
    return who + "keep regions (the input has " + std::to_string(request.input.regions.size()) + ")";
  if (!request.input.holes.empty() && !c.holes) {
    return who + "cut holes (the input has " +
           std::to_string(request.input.holes.size() / static_cast<std::size_t>(request.input.dimension)) + ")";
  }
  return std::nullopt;
}

}  // namespace

void check_input(const Mesher& engine, const MeshRequest& request) {
  if (auto problem = input_problem(engine, request)) throw InvalidMeshError(*problem);
}

void check_options(const Mesher& engine, const MeshRequest& request) {
  const Capabilities c = engine.capabilities();
  const std::string who = "engine " + engine.name();
  auto refuse = [&who](const std::string& what) { throw InvalidArgumentError(who + " cannot " + what); };
  if (request.triangulation == Triangulation::Delaunay && !c.delaunay) refuse("build a plain Delaunay triangulation");
  if (request.triangulation == Triangulation::Conforming && !c.conforming) refuse("build a conforming Delaunay mesh");
  if (request.triangulation == Triangulation::Constrained && !c.constrained)
    refuse("build a constrained Delaunay mesh");
  auto bad_number = [](double x) { return !std::isfinite(x) || x < 0.0; };
  if (bad_number(request.min_angle) || bad_number(request.radius_edge) || bad_number(request.min_dihedral) ||
      bad_number(request.max_size)) {
    throw InvalidArgumentError("quality and size bounds must be finite and not negative");
  }
  // The front ends' ranges (the CLI's options, Python's arguments): past them a bound means
  // nothing (no tetrahedron has all dihedral angles above 70.53 degrees, no triangle all angles
  // above 60) or nothing more (radius-edge ratios of a billion).
  auto above = [](double x, double most, const char* what, const char* range) {
    if (x > most)
      throw InvalidArgumentError(std::string(what) + " " + number_text(x) + " is out of range (" + range + ")");
  };
  above(request.min_angle, 60.0, "the minimum angle", "0 to 60 degrees");
  above(request.min_dihedral, 70.0, "the minimum dihedral angle", "0 to 70 degrees");
  above(request.radius_edge, 1e9, "the radius-edge ratio", "1 to 1e9");
  above(request.max_size, 1e300, "the size bound", "at most 1e300");
  above(request.time_limit, 1e9, "the time limit", "0 to 1e9 s");
  if (bad_number(request.time_limit) || bad_number(request.guard_time_limit))
    throw InvalidArgumentError("time limits must be finite and not negative (0: none)");
  if (request.min_angle > 0 && !c.min_angle)
    refuse("bound the minimum angle (it is a " + std::to_string(c.dimension) + "D engine)");
  if (request.radius_edge > 0 && !c.radius_edge) refuse("bound the radius-edge ratio");
  if (request.min_dihedral > 0 && !c.min_dihedral) refuse("bound the minimum dihedral angle");
  if (request.max_size > 0 && !c.max_size) refuse("bound the cell size");
  if (!request.split_boundary && !c.keep_boundary) refuse("keep the boundary free of Steiner points");
  if (!request.extra_points.empty() && !c.extra_points) refuse("insert extra points");
  if (request.input.dimension > 0 &&
      request.extra_points.size() % static_cast<std::size_t>(request.input.dimension) != 0) {
    throw InvalidArgumentError("extra points must have " + std::to_string(request.input.dimension) +
                               " coordinates each");
  }
  for (const auto& [option, value] : request.engine_options) {
    if (std::find(c.options.begin(), c.options.end(), option) == c.options.end()) {
      std::string known;
      for (const auto& o : c.options) known += (known.empty() ? "" : ", ") + o;
      refuse("take the option '" + option + "' (it takes: " + (known.empty() ? std::string("none") : known) + ")");
    }
    if (!std::isfinite(value)) throw InvalidArgumentError("option " + option + " must be finite");
    for (const EngineOption& o : c.option_info) {
      if (o.name != option) continue;
      const std::string what = engine.name() + ": " + option;
      o.open_min ? check_above(value, o.min, o.max, what) : check_range(value, o.min, o.max, what);
      if (o.whole && value != std::floor(value))
        throw InvalidArgumentError(what + " is a whole number" + (o.min == 0 && o.max == 1 ? " (0 or 1)" : ""));
    }
  }
  if (request.triangulation == Triangulation::Delaunay &&
      (request.min_angle > 0 || request.radius_edge > 0 || request.max_size > 0)) {
    throw InvalidArgumentError(
        "a plain Delaunay triangulation takes no quality or size bounds (ask for a constrained mesh)");
  }
  if (request.max_cells > 0 && request.max_size > 0) {
    const double estimate = estimated_cells(request);
    if (estimate > static_cast<double>(request.max_cells)) {
      std::ostringstream why;
      why << "the size bound " << number_text(request.max_size) << " asks for "
          << (std::isfinite(estimate) && estimate < 1e300 ? "about " + number_text(std::round(estimate)) : "countless")
          << " cells (the input's bounding box over the bound), more than the cell budget of " << request.max_cells;
      throw InvalidArgumentError(why.str(), Remedy::RaiseCellBudget);
    }
  }
  engine.check_settings(request);
}

MeshResult run_guarded(const MeshRequest& request, const std::string& engine, const std::string& risk,
                       const std::string& remedy, const std::function<MeshResult(const MeshRequest&)>& job) {
  if (risk.empty() || request.time_limit > 0 || request.guard_time_limit <= 0) return job(request);
  MeshRequest limited = request;
  limited.time_limit = request.guard_time_limit;
  const std::string limit = number_text(request.guard_time_limit) + " s";
  try {
    MeshResult result = job(limited);
    result.report.warnings.push_back(risk + " may keep " + engine + " from ending: it ran under a time limit of " +
                                     limit);
    return result;
  } catch (const TimeLimitError&) {
    throw TimeLimitError(engine + " did not end within " + limit + ": it need not end for " + risk + "; " + remedy +
                         ", or give a time limit of your own");
  }
}

double estimated_cells(const MeshRequest& request) {
  const Plc& plc = request.input;
  const auto d = static_cast<std::size_t>(plc.dimension);
  if (!(request.max_size > 0) || plc.point_count() == 0 || d < 2) return 0.0;
  double lo[3], hi[3];
  plc_box(plc, lo, hi);
  double measure = 1.0;
  for (std::size_t k = 0; k < d; ++k) measure *= hi[k] - lo[k];
  return measure / request.max_size;
}

void check_request(const Mesher& engine, const MeshRequest& request) {
  if (auto problem = input_problem(engine, request)) throw InvalidArgumentError(*problem);
  check_options(engine, request);
}

}  // namespace amesh::engines
