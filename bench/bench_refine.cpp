// Quality refinement side by side with its peer in the same run (issue 10's table):
//   tetgen -rYq1.4/15O9/7o/135 (the Debian tetgen program, on the same .node/.ele files)
//   amesh refine (core/refine) with the boundary kept: the default target (shape 0.3) and a
//   stricter one (shape 0.5), each the default strategy (auto: the better of local improvement
//   alone and after TetGen's pass)
// on the shared elephant.1, sphere.1 and sphere_cgal meshes and the 1M-tet generated box; in 2D the
// mesh of the Tux logo (amesh image, fill, 4 %) against CGAL's Delaunay refinement at its 20.7
// degree bound; issue 30's house and slanted prism (flat facets at oblique angles) under shape and
// keep. Prints a Markdown table: dihedral (angle) range, min shape, cells, seconds and, for the
// large box, the peak memory beyond the input per input cell (/proc/self/status' VmHWM, reset first).
// Usage: bench_refine [SHARED_DATA_DIR] [--no-box]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "core/engines/mesher.h"
#include "core/evaluation.h"
#include "core/image/image_mesher.h"
#include "core/io/image_io.h"
#include "core/io/mesh_io.h"
#include "core/refine/refine.h"
#include "core/sample_meshes.h"

namespace {

using namespace amesh;
using Clock = std::chrono::steady_clock;

struct Row {
  std::string mesh, tool;
  double lo = 0, hi = 0, shape = 0, seconds = 0;
  std::size_t cells = 0;
  double bytes_per_cell = -1;  // refinement's memory beyond its input, per input cell (< 0: not measured)
};

// The process's resident set now and its peak since the last reset_peak() (/proc/self/status).
std::size_t status_bytes(const char* field) {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return 0;
  char line[256];
  std::size_t kb = 0;
  const std::size_t n = std::strlen(field);
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, field, n) == 0) kb = std::strtoull(line + n, nullptr, 10);
  std::fclose(f);
  return kb * 1024;
}
void reset_peak() {
  if (std::FILE* f = std::fopen("/proc/self/clear_refs", "w")) {
    std::fputs("5", f);
    std::fclose(f);
  }
}

Row measure(const std::string& mesh, const std::string& tool, const Mesh& m, double seconds) {
  const CellEvaluation e = evaluate_cells(m);
  Row r{mesh, tool};
  r.lo = *std::min_element(e.min_angle.begin(), e.min_angle.end());
  r.hi = *std::max_element(e.max_angle.begin(), e.max_angle.end());
  r.shape = *std::min_element(e.shape.begin(), e.shape.end());
  r.cells = m.cell_count();
  r.seconds = seconds;
  return r;
}

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The tetgen program on a copy of the mesh; nullopt when it is not installed or fails.
std::optional<Row> run_tetgen(const std::string& name, const Mesh& m, const std::filesystem::path& dir) {
  if (std::system("command -v tetgen > /dev/null 2>&1") != 0) return std::nullopt;
  const std::filesystem::path base = dir / "in.1";
  io::write_mesh(m, base.string() + ".node", io::MeshFormat::TetGen);
  const std::string command = "cd '" + dir.string() + "' && tetgen -rYq1.4/15O9/7o/135 -Q in.1 > tetgen.log 2>&1";
  const auto t0 = Clock::now();
  if (std::system(command.c_str()) != 0) return std::nullopt;
  const double seconds = since(t0);
  const Mesh out = io::read_mesh((dir / "in.2.node").string());
  return measure(name, "TetGen `-rYq1.4/15O9/7o/135`", out, seconds);
}

Row run_ours(const std::string& name, const Mesh& m, double threshold, bool angle = false,
             refine::BoundaryPolicy policy = refine::BoundaryPolicy::Keep,
             const std::vector<refine::Bound>& also = {}) {
  refine::RefineParams p;
  p.max_iterations = 100;
  if (angle) p.target.measure = QualityMeasure::MinAngle;
  p.target.threshold = threshold;
  p.target.also = also;
  p.boundary = policy;
  reset_peak();
  const std::size_t base = status_bytes("VmRSS:");
  const auto t0 = Clock::now();
  const refine::RefineResult r = refine::refine(m, p);
  const double seconds = since(t0);
  const std::size_t peak = status_bytes("VmHWM:");
  std::string tool = "amesh refine, " + std::string(refine::boundary_policy_name(policy)) + ", ";
  tool += angle ? (m.dimension == 3 ? "min dihedral " : "min angle ") : "shape ";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", threshold);
  tool += buffer;
  for (const refine::Bound& b : also) {
    std::snprintf(buffer, sizeof buffer, "%g", b.threshold);
    tool += std::string(", ") +
            (b.measure == QualityMeasure::MaxAngle ? "max dihedral " : std::string(measure_name(b.measure)) + " ") +
            buffer;
  }
  tool += " (" + std::string(refine::strategy_name(r.strategy_used)) + ")";
  Row row = measure(name, tool, r.mesh, seconds);
  // (Below 100k cells the allocator's reserves swamp the figure.)
  if (peak > base && m.cell_count() >= 100000)
    row.bytes_per_cell = static_cast<double>(peak - base) / static_cast<double>(m.cell_count());
  return row;
}

void print(const Row& r, bool angles) {
  char memory[32] = "";
  if (r.bytes_per_cell >= 0) std::snprintf(memory, sizeof memory, "%.0f B", r.bytes_per_cell);
  std::printf("| %s | %s | %.2f..%.2f | %.3f | %zu | %.2f s | %s |\n", r.mesh.c_str(), r.tool.c_str(), r.lo, r.hi,
              r.shape, r.cells, r.seconds, memory);
  (void)angles;
  std::fflush(stdout);
}

struct Input {
  std::string name;
  Mesh mesh;
};

// The shared tetrahedral meshes and (with_box) the generated box of 998k tetrahedra.
std::vector<Input> tet_inputs(const std::string& data, bool with_box) {
  std::vector<Input> inputs;
  for (const char* f : {"meshes/tet/elephant.1.node", "meshes/tet/sphere.1.node", "meshes/tet/sphere_cgal.mesh"}) {
    const std::string path = data + "/" + f;
    if (std::filesystem::exists(path))
      inputs.push_back({std::filesystem::path(f).filename().string(), io::read_mesh(path)});
  }
  if (with_box) {
    BoxSampleParams b;
    b.nx = b.ny = b.nz = 55;
    b.bad_fraction = 0.05;
    b.two_regions = false;
    inputs.push_back({"box 998k tets (generate box --n 55 --bad-fraction 0.05 --one-region)", box_tetrahedra(b)});
  }
  return inputs;
}

void bench_tets(const std::vector<Input>& inputs, const std::filesystem::path& dir) {
  for (const Input& in : inputs) {
    print(measure(in.name, "input", in.mesh, 0.0), true);
    if (auto t = run_tetgen(in.name, in.mesh, dir)) print(*t, true);
    print(run_ours(in.name, in.mesh, 0.3), true);
    print(run_ours(in.name, in.mesh, 0.5), true);
    if (in.mesh.cell_count() >= 100000)  // (issue 30's goal: 30 degrees under shape in 60 s, 200 B per tetrahedron)
      print(run_ours(in.name, in.mesh, 30.0, true, refine::BoundaryPolicy::Shape), true);
    if (in.mesh.cell_count() < 100000) {
      print(run_ours(in.name, in.mesh, 30.0, true), true);
      // Issue 10's goal for the elephant, all at once (further bounds).
      print(run_ours(in.name, in.mesh, 30.0, true, refine::BoundaryPolicy::Keep,
                     {{QualityMeasure::MaxAngle, 140.0}, {QualityMeasure::Shape, 0.3}}),
            true);
      // Issue 30's: 35 degrees with the same bounds, in 20 s.
      print(run_ours(in.name, in.mesh, 35.0, true, refine::BoundaryPolicy::Keep,
                     {{QualityMeasure::MaxAngle, 140.0}, {QualityMeasure::Shape, 0.3}}),
            true);
    }
  }
}

// Flat facets under shape: the goal of 38 degrees (Stellar: 37.4 on its own example). One region:
// only the box's six flat sides; two: the generator's jittered interface too, which shape keeps as
// it is (it is not flat).
void bench_flat_facets(const std::filesystem::path& dir) {
  for (const bool two : {false, true}) {
    BoxSampleParams b;
    b.nx = b.ny = b.nz = 12;
    b.bad_fraction = 0.05;
    b.two_regions = two;
    const Mesh box12 = box_tetrahedra(b);
    const std::string name = two ? "box 10,368 tets, two regions (generate box --n 12 --bad-fraction 0.05)"
                                 : "box 10,368 tets, one region (generate box --n 12 --bad-fraction 0.05 --one-region)";
    print(measure(name, "input", box12, 0.0), true);
    if (auto t = run_tetgen(name, box12, dir)) print(*t, true);
    print(run_ours(name, box12, 38.0, true, refine::BoundaryPolicy::Shape), true);
    if (!two) print(run_ours(name, box12, 40.0, true, refine::BoundaryPolicy::Shape), true);
  }
  // Issue 30's case class: flat facets that are not axis planes, meeting at oblique angles: a
  // house (walls, a gabled roof) and a prism with slanted sides, TetGen's meshes without quality
  // bounds (the same PLCs as tests/test_refine.cpp).
  const Plc house = house_plc();
  const Plc prism = slanted_prism_plc();
  for (const auto& [what, domain, size] :
       {std::tuple{"house", house, 0.005}, std::tuple{"slanted prism", prism, 0.003}}) {
    engines::MeshRequest request;
    request.input = domain;
    request.max_size = size;
    const Mesh m = engines::make_engine("tetgen")->mesh(request).mesh;
    char name[96];
    std::snprintf(name, sizeof name, "%s, TetGen -pa%g (%zu tets)", what, size, m.cell_count());
    print(measure(name, "input", m, 0.0), true);
    if (auto t = run_tetgen(name, m, dir)) print(*t, true);
    for (const double angle : {38.0, 40.0}) print(run_ours(name, m, angle, true, refine::BoundaryPolicy::Shape), true);
    print(run_ours(name, m, 38.0, true, refine::BoundaryPolicy::Keep), true);
  }
}

// 2D: the Tux logo's image mesh, against CGAL's Delaunay refinement and by strategy under shape.
void bench_tux(const std::string& data) {
  const std::string tux = data + "/images/tux_lewing_logo.png";
  if (!std::filesystem::exists(tux)) return;
  const std::string name = "tux_lewing_logo.png, fill, 4 %";
  std::printf(
      "\n| mesh | tool | angles (deg) | min shape | triangles | time | memory |\n|---|---|---|---|---|---|---|\n");
  const image::Image picture = io::read_image(tux);
  image::ImageMeshParams params;
  params.threshold_percent = 4;
  const Mesh m = image::mesh_image(picture, params).mesh;
  print(measure(name, "input (amesh image)", m, 0.0), true);
  image::ImageMeshParams cgal = params;
  cgal.remesh.min_angle = 20.7;
  auto t0 = Clock::now();
  const Mesh refined = image::mesh_image(picture, cgal).mesh;
  print(measure(name, "CGAL Delaunay refinement, 20.7 deg (adds boundary points)", refined, since(t0)), true);
  print(run_ours(name, m, 30.0, true), true);
  // Under shape the boundary's geometry stays exactly while its edges may be split: auto (improve
  // alone, and CGAL's Delaunay refinement of the mesh then improve), and the engine's pass alone,
  // at 30 and at 33 degrees.
  for (const refine::Strategy strategy :
       {refine::Strategy::Auto, refine::Strategy::Improve, refine::Strategy::Engine}) {
    for (const double angle : {30.0, 33.0}) {
      if (strategy == refine::Strategy::Improve && angle > 30) continue;
      refine::RefineParams shape;
      shape.target.measure = QualityMeasure::MinAngle;
      shape.target.threshold = angle;
      shape.boundary = refine::BoundaryPolicy::Shape;
      shape.strategy = strategy;
      shape.max_iterations = 100;
      t0 = Clock::now();
      const refine::RefineResult r = refine::refine(m, shape);
      const double seconds = since(t0);
      char tool[160];
      std::snprintf(tool, sizeof tool, "amesh refine, shape, min angle %g, --strategy %s%s", angle,
                    std::string(refine::strategy_name(strategy)).c_str(),
                    strategy == refine::Strategy::Auto
                        ? (r.strategy_used == refine::Strategy::Combined ? " (result: combined)" : " (result: improve)")
                        : "");
      print(measure(name, tool, r.mesh, seconds), true);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = "../shared/data";
  bool with_box = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf(
          "usage: bench_refine [SHARED_DATA_DIR] [--no-box]\n"
          "  Quality refinement beside TetGen's -r pass (and 2D beside CGAL) on the shared meshes,\n"
          "  the generated boxes, the house and the slanted prism; a Markdown table on stdout.\n"
          "  SHARED_DATA_DIR  default ../shared/data\n"
          "  --no-box         without the 1M-tetrahedron box (about a minute of the run)\n");
      return 0;
    }
    if (a == "--no-box") {
      with_box = false;
    } else if (a.starts_with("-")) {
      std::fprintf(stderr, "bench_refine: unknown option %s (see --help)\n", a.c_str());
      return 2;
    } else if (!std::filesystem::is_directory(a)) {
      std::fprintf(stderr, "bench_refine: %s is not a directory (the shared data; see --help)\n", a.c_str());
      return 2;
    } else {
      data = a;
    }
  }
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("amesh-bench-refine-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::printf(
      "| mesh | tool | dihedral (deg) | min shape | cells | time | memory beyond the input, per input cell |\n"
      "|---|---|---|---|---|---|---|\n");
  try {
    bench_tets(tet_inputs(data, with_box), dir);
    bench_flat_facets(dir);
    bench_tux(data);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_refine: %s\n", e.what());
    std::filesystem::remove_all(dir);
    return 1;
  }
  std::filesystem::remove_all(dir);
  return 0;
}
