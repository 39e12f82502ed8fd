#include "cli/mesh_commands.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include "cli/args.h"
#include "cli/json.h"
#include "cli/progress_line.h"
#include "cli/report.h"
#include "core/numbers.h"
#include "core/engines/mesher.h"
#include "core/engines/remesh.h"
#include "core/evaluation.h"
#include "core/geometry.h"
#include "core/hull.h"
#include "core/io/mesh_io.h"
#include "core/io/poly_io.h"
#include "core/io/text_reader.h"
#include "core/quality.h"
#include "core/topology.h"

namespace amesh::cli {

const char* const kMeshHelp =
    "usage: amesh mesh IN.poly -o OUT [--engine E] [--min-angle DEG] [--max-area A] [--radius-edge R]\n"
    "                  [--max-volume V] [--min-dihedral DEG] [--conforming | --delaunay] [--no-boundary-split] "
    "[--time-limit S] [--json]\n"
    "  Meshes a 2D PSLG or a 3D PLC (.poly). Engines: cgal2d (2D, default), netgen2d and gmsh2d (2D,\n"
    "  the same domain, holes and regions; no angle bound), tetgen (3D, default), cgal3d, netgen and\n"
    "  gmsh (3D; they keep the input triangles as they are and fill every region, hole seeds and\n"
    "  polygon facets as tetgen reads them, one piece of space at a time).\n"
    "  --min-angle     2D minimum angle in degrees (guaranteed up to 20.7)\n"
    "  --max-area      2D maximum triangle area;   --max-volume  3D maximum tetrahedron volume\n"
    "  --radius-edge   3D maximum circumradius / shortest edge (>= 1.0);  --min-dihedral  3D, degrees\n"
    "  --conforming    conforming Delaunay;  --delaunay  plain Delaunay of the points\n"
    "  --no-boundary-split  no Steiner points on input segments / facets (tetgen)\n"
    "  --option NAME=VALUE  an engine's own setting (repeatable), e.g. cgal3d's facet_distance=0.002\n"
    "  --max-cells N   the cell budget (default 50000000, 0: none): a size bound asking for more\n"
    "                  cells is refused at once, an engine passing it stops with an error\n"
    "  --time-limit S  stop the engine after S seconds (default: none, but 60 s for a TetGen bound\n"
    "                  past what ends in practice: min dihedral above 20, radius-edge below 1.1)\n"
    "  Prints the engine report and the quality summary of the result.\n";

const char* const kRemeshHelp =
    "usage: amesh remesh IN -o OUT [--engine tetgen|cgal3d|netgen|gmsh] [--radius-edge R] [--max-volume V] "
    "[--min-dihedral DEG]\n"
    "                    [--no-boundary-split] [--option NAME=VALUE]... [--max-cells N] [--time-limit S] [--json]\n"
    "       amesh remesh IN2D -o OUT [--engine cgal2d|netgen2d|gmsh2d] [--min-angle DEG] [--max-area A] ...\n"
    "  Builds a new tetrahedral mesh from the hull of a volume mesh (keeping its regions: the region\n"
    "  interfaces become internal facets and every region gets a seed) or from a closed surface; of a\n"
    "  triangle mesh in the plane, a new triangle mesh of its domain (boundary and region interfaces\n"
    "  as segments, regions and holes kept; default engine cgal2d).\n"
    "  cgal3d options: facet_angle, facet_size, facet_distance (lengths), lloyd, odt, perturb, exude (0/1).\n"
    "  netgen options: maxh, minh (lengths), fineness, grading (0..1), optsteps (0..100), optimise (0/1),\n"
    "  remesh_surface (0/1: the surface meshed anew by Netgen's STL mesher, feature edges by angle).\n"
    "  gmsh options: algorithm (1 Delaunay, 10 HXT), threads (0: Gmsh's choice), size_max (a length),\n"
    "  optimise (0/1). netgen and gmsh fill each region on its own (its boundary triangles kept);\n"
    "  netgen2d: as netgen (optsteps: 2D steps); gmsh2d: algorithm (1 MeshAdapt, 2 Automatic, 5 Delaunay,\n"
    "  6 Frontal-Delaunay), size_max, smoothing (steps). For these four --max-volume (--max-area)\n"
    "  becomes an edge length: that of a regular tetrahedron (equilateral triangle) of that size.\n";

namespace {

struct EngineOptions {
  engines::MeshRequest request;
  std::string engine;
};

EngineOptions parse_engine_options(const Args& args, int dimension) {
  EngineOptions o;
  o.engine = args.value("--engine").value_or(engines::default_engine(dimension));
  engines::MeshRequest& r = o.request;
  r.min_angle = args.real("--min-angle", 0.0, 0.0, 60.0);
  r.radius_edge = args.real("--radius-edge", 0.0, 1.0, 1e9);  // (no bound: leave it out)
  r.min_dihedral = args.real("--min-dihedral", 0.0, 0.0, 70.0);
  r.max_cells = static_cast<std::size_t>(args.whole(
      "--max-cells", static_cast<std::int64_t>(engines::MeshRequest::kDefaultMaxCells), 0, 1'000'000'000'000));
  const double area = args.real("--max-area", 0.0, 0.0, 1e300);
  const double volume = args.real("--max-volume", 0.0, 0.0, 1e300);
  if (area > 0 && dimension == 3) throw UsageError("--max-area is for 2D input (use --max-volume)");
  if (volume > 0 && dimension == 2) throw UsageError("--max-volume is for 3D input (use --max-area)");
  r.max_size = dimension == 2 ? area : volume;
  if (args.flag("--conforming") && args.flag("--delaunay"))
    throw UsageError("--conforming and --delaunay exclude each other");
  if (args.flag("--conforming")) r.triangulation = engines::Triangulation::Conforming;
  if (args.flag("--delaunay")) r.triangulation = engines::Triangulation::Delaunay;
  r.split_boundary = !args.flag("--no-boundary-split");
  r.time_limit = args.real("--time-limit", 0.0, 0.0, 1e9);
  for (const std::string& kv : args.values("--option")) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw UsageError("--option needs NAME=VALUE, not '" + kv + "'");
    try {
      r.engine_options[kv.substr(0, eq)] = parse_real(kv.substr(eq + 1), "--option " + kv.substr(0, eq));
    } catch (const InvalidArgumentError& e) {
      throw UsageError(e.what());
    }
  }
  return o;
}

int run_engine(const Args& args, EngineOptions options, const std::string& input, std::ostream& out,
               const std::optional<engines::RemeshPlan>& plan = std::nullopt) {
  const auto output = args.value("-o");
  if (!output) throw UsageError("missing -o OUT");
  std::unique_ptr<engines::Mesher> engine;
  try {
    engine = engines::make_engine(options.engine);
  } catch (const InvalidArgumentError& e) {
    throw UsageError(e);
  }
  try {
    engines::check_options(*engine, options.request);
  } catch (const InvalidArgumentError& e) {
    throw UsageError(e);  // an option the engine does not take is a usage error
  }
  engines::check_input(*engine, options.request);  // an input the engine cannot take: an input error (exit 2)
  progress_stage(progress_line(), "meshing with " + options.engine);
  engines::MeshResult result;
  result = engines::naming_input(input, [&] { return engine->mesh(options.request); });  // (errors name the file)
  if (plan) engines::finish_remesh(result, *plan);
  io::write_mesh(result.mesh, *output, format_option(args, "--to"));
  const engines::MeshReport& rep = result.report;
  const CellEvaluation e = evaluate_cells(result.mesh, progress_line());
  const QualitySummary q = quality_summary(e.shape, QualityMeasure::Shape);
  const QualitySummary lo = quality_summary(e.min_angle, QualityMeasure::MinAngle);
  std::map<Index, std::size_t> regions;
  for (Index r : result.mesh.regions) ++regions[r];
  if (args.flag("--json")) {
    Json j;
    j.begin_object().key("input").value(input).key("output").value(*output);
    j.key("engine").value(rep.engine).key("options").value(rep.options);
    j.key("input_points").value(static_cast<unsigned long long>(rep.input_points));
    j.key("vertices").value(static_cast<unsigned long long>(rep.vertices));
    j.key("cells").value(static_cast<unsigned long long>(rep.cells));
    j.key("steiner_points").value(static_cast<unsigned long long>(rep.steiner_points));
    j.key("seconds").value(rep.seconds);
    j.key("warnings").begin_array();
    for (const auto& w : rep.warnings) j.value(w);
    j.end_array();
    j.key("measure").value(total_measure(result.mesh));
    j.key("shape_min")
        .value(q.min)
        .key("shape_mean")
        .value(q.mean)
        .key("worst_cell")
        .value(static_cast<unsigned long long>(q.worst_cell));
    j.key("min_angle").value(lo.min);
    j.key("regions").begin_object();
    for (const auto& [r, n] : regions) j.key(std::to_string(r)).value(static_cast<unsigned long long>(n));
    j.end_object();
    classes_json(j, e.classification);
    j.end_object();
    out << j.str() << '\n';
    return 0;
  }
  out << input << " -> " << *output << '\n';
  out << "  engine     " << rep.engine << ": " << rep.options << '\n';
  out << "  result     " << rep.cells << ' ' << plural_cells(result.mesh) << ", " << rep.vertices << " vertices ("
      << rep.input_points << " input points, " << rep.steiner_points << " Steiner points), " << fixed(rep.seconds, 3)
      << " s\n";
  out << "  " << (result.mesh.cell_dimension == 3 ? "volume" : "area") << "     " << total_measure(result.mesh) << '\n';
  if (!regions.empty()) {
    out << "  regions   ";
    for (const auto& [r, n] : regions) out << ' ' << r << " (" << n << ")";
    out << '\n';
  }
  for (const auto& w : rep.warnings) out << "  warning: " << w << '\n';
  out << "  quality    shape min " << fixed(q.min, 4) << " (cell " << q.min_cell << "), mean " << fixed(q.mean, 4)
      << "; " << (result.mesh.cell_dimension == 3 ? "min dihedral " : "min angle ") << fixed(lo.min, 2) << " deg\n";
  out << "\nclassification\n";
  print_classes(out, e.classification);
  return 0;
}

const std::set<std::string> kFlags{"--conforming", "--delaunay", "--no-boundary-split", "--json"};
const std::set<std::string> kValued{"-o",           "--engine",    "--min-angle",    "--max-area", "--radius-edge",
                                    "--max-volume", "--max-cells", "--min-dihedral", "--to",       "--option",
                                    "--format",     "--time-limit"};

}  // namespace

int run_mesh(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, kFlags, kValued);
  args.require_positional(1, "IN.poly");
  const std::string& path = args.positional()[0];
  refuse_overwrites({{"IN", path}}, given_files(args, {"-o"}));
  // A mesh file is not a PLC: its boundary is what remesh meshes.
  const std::string ext = io::lower(std::filesystem::path(path).extension().string());
  if (ext != ".poly" && ext != ".node" && !ext.empty()) {
    io::MeshFormat format{};
    try {
      format = io::format_for_path(path);
    } catch (const InvalidArgumentError&) {
      format = io::MeshFormat::Poly;  // (an unknown extension: read as a .poly file)
    }
    if (format != io::MeshFormat::Poly)
      throw UsageError("amesh mesh reads a piecewise linear complex (.poly); " + path + " is a mesh: amesh remesh " +
                       path + " -o OUT meshes its boundary again");
  }
  Plc plc = io::read_poly(path);
  EngineOptions options = parse_engine_options(args, plc.dimension);
  options.request.input = std::move(plc);
  return run_engine(args, std::move(options), path, out);
}

int run_remesh(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, kFlags, kValued);
  args.require_positional(1, "IN");
  const std::string& path = args.positional()[0];
  refuse_overwrites({{"IN", path}}, given_files(args, {"-o"}));
  const Mesh input = io::read_mesh(path, format_option(args, "--format"), progress_line());
  const bool plane = input.dimension == 2 && input.cell_dimension == 2;
  EngineOptions options = parse_engine_options(args, plane ? 2 : 3);
  if (options.request.triangulation == engines::Triangulation::Delaunay)
    throw UsageError("remesh builds a constrained mesh; --delaunay does not apply");
  engines::RemeshPlan plan = engines::plan_remesh(input, options.request, path);
  try {
    engines::fit_plan(plan, *engines::make_engine(options.engine));
  } catch (const InvalidArgumentError& e) {
    throw UsageError(e);  // unknown engine
  }
  options.request = plan.request;
  return run_engine(args, std::move(options), path, out, plan);
}

}  // namespace amesh::cli
