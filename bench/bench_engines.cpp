// Mesher engine wrappers against the engines themselves, on generated inputs, in the same run:
//   BM_TetgenCli          the tetgen program (output files suppressed: -NEF) on the cube PLC
//   BM_TetgenLibrary      tetrahedralize() called directly (the engine's own time)
//   BM_AmeshTetgen        our tetgen engine doing what the program does (refinement_passes=0):
//                         conversion in, child process, conversion out
//   BM_AmeshTetgenBounds  our tetgen engine as it runs by default: plus the refinement pass that
//                         splits the tetrahedra TetGen's optimisation left above the volume bound
//   BM_CgalDirect         CGAL CDT + Delaunay_mesher_2 on the square PSLG, nothing else
//   BM_AmeshCgal2d        our cgal2d engine on the same request (domain marking, conversion out)
// The cube gets a volume bound giving about 1M tetrahedra, the square an area bound giving about
// 1M triangles. Wrapper overhead = (ours / the engine's own time) - 1.
#include <benchmark/benchmark.h>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#define TETLIBRARY
#include <tetgen.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/engines/mesher.h"
#include "core/io/poly_io.h"

namespace {

constexpr double kCubeVolumeBound = 1.5e-6;  // ~1M tetrahedra in the unit cube
constexpr double kSquareAreaBound = 1.0e-6;  // ~1M triangles in the unit square (via edge bound)

amesh::Plc cube_plc() {
  amesh::Plc plc;
  plc.dimension = 3;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x) plc.points.insert(plc.points.end(), {double(x), double(y), double(z)});
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    amesh::PlcFacet facet;
    facet.polygons.push_back({f[0], f[1], f[2], f[3]});
    plc.facets.push_back(facet);
  }
  return plc;
}

amesh::Plc square_plc() {
  amesh::Plc plc;
  plc.dimension = 2;
  plc.points = {0, 0, 1, 0, 1, 1, 0, 1};
  plc.segments = {0, 1, 1, 2, 2, 3, 3, 0};
  return plc;
}

void BM_TetgenCli(benchmark::State& state) {
  const std::string dir = (std::filesystem::temp_directory_path() / "amesh-bench-tetgen").string();
  std::filesystem::create_directories(dir);
  amesh::io::write_poly(cube_plc(), dir + "/cube.poly");
  char command[512];
  std::snprintf(command, sizeof command, "tetgen -pQNEFa%.17g %s/cube.poly > /dev/null 2>&1", kCubeVolumeBound,
                dir.c_str());
  for (auto _ : state) {
    if (std::system(command) != 0) {
      state.SkipWithError("the tetgen program is not installed (Debian package tetgen)");
      break;
    }
  }
  std::filesystem::remove_all(dir);
}

void BM_TetgenLibrary(benchmark::State& state) {
  const amesh::Plc plc = cube_plc();
  std::int64_t tets = 0;
  for (auto _ : state) {
    tetgenio in, out;
    in.firstnumber = 0;
    in.numberofpoints = 8;
    in.pointlist = new REAL[24];
    std::copy(plc.points.begin(), plc.points.end(), in.pointlist);
    in.numberoffacets = 6;
    in.facetlist = new tetgenio::facet[6];
    for (int f = 0; f < 6; ++f) {
      tetgenio::facet& facet = in.facetlist[f];
      tetgenio::init(&facet);
      facet.numberofpolygons = 1;
      facet.polygonlist = new tetgenio::polygon[1];
      tetgenio::init(&facet.polygonlist[0]);
      facet.polygonlist[0].numberofvertices = 4;
      facet.polygonlist[0].vertexlist = new int[4];
      std::copy(plc.facets[static_cast<std::size_t>(f)].polygons[0].begin(),
                plc.facets[static_cast<std::size_t>(f)].polygons[0].end(), facet.polygonlist[0].vertexlist);
    }
    char switches[64];
    std::snprintf(switches, sizeof switches, "pzQa%.17g", kCubeVolumeBound);
    tetrahedralize(switches, &in, &out);
    tets = out.numberoftetrahedra;
  }
  state.counters["tetrahedra"] = static_cast<double>(tets);
}

void run_amesh_tetgen(benchmark::State& state, bool default_passes) {
  amesh::engines::MeshRequest r;
  r.input = cube_plc();
  r.max_size = kCubeVolumeBound;
  if (!default_passes) r.engine_options["refinement_passes"] = 0;
  const auto engine = amesh::engines::make_engine("tetgen");
  std::size_t tets = 0, warnings = 0;
  for (auto _ : state) {
    const auto result = engine->mesh(r);
    tets = result.mesh.cell_count();
    warnings = result.report.warnings.size();
  }
  state.counters["tetrahedra"] = static_cast<double>(tets);
  state.counters["warnings"] = static_cast<double>(warnings);
}

void BM_AmeshTetgen(benchmark::State& state) { run_amesh_tetgen(state, false); }
void BM_AmeshTetgenBounds(benchmark::State& state) { run_amesh_tetgen(state, true); }

void BM_CgalDirect(benchmark::State& state) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Tds =
      CGAL::Triangulation_data_structure_2<CGAL::Delaunay_mesh_vertex_base_2<K>, CGAL::Delaunay_mesh_face_base_2<K>>;
  using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
  std::size_t faces = 0;
  for (auto _ : state) {
    Cdt cdt;
    const auto a = cdt.insert(K::Point_2(0, 0)), b = cdt.insert(K::Point_2(1, 0)), c = cdt.insert(K::Point_2(1, 1)),
               d = cdt.insert(K::Point_2(0, 1));
    cdt.insert_constraint(a, b);
    cdt.insert_constraint(b, c);
    cdt.insert_constraint(c, d);
    cdt.insert_constraint(d, a);
    CGAL::refine_Delaunay_mesh_2(
        cdt, CGAL::Delaunay_mesh_size_criteria_2<Cdt>(0.125, std::sqrt(4.0 * kSquareAreaBound / std::sqrt(3.0))));
    faces = cdt.number_of_faces();
  }
  state.counters["triangles"] = static_cast<double>(faces);
}

void BM_AmeshCgal2d(benchmark::State& state) {
  amesh::engines::MeshRequest r;
  r.input = square_plc();
  r.min_angle = std::asin(std::sqrt(0.125)) * 180.0 / M_PI;
  r.max_size = kSquareAreaBound;
  const auto engine = amesh::engines::make_engine("cgal2d");
  std::size_t triangles = 0;
  for (auto _ : state) triangles = engine->mesh(r).mesh.cell_count();
  state.counters["triangles"] = static_cast<double>(triangles);
}

}  // namespace

BENCHMARK(BM_TetgenCli)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_TetgenLibrary)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_AmeshTetgen)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_AmeshTetgenBounds)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_CgalDirect)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_AmeshCgal2d)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

BENCHMARK_MAIN();
