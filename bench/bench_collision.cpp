// Collision tests side by side with their peers in the same run (issue targets in docs/performance.md):
//   BM_VtkStaticCellLocator_FindCell   the peer: VTK's locator, 1M random points in the 998k-tet box,
//                                      single-threaded (FindCell is not documented thread-safe)
//   BM_Amesh_Locate                     the same points one by one through the collision tree
//                                      (exact predicates), both cores
//   BM_Amesh_LocateAll                  the same points as one batch: Morton order, each search
//                                      walking from the previous point's cell, both cores
//   BM_VtkStaticCellLocator_Build / BM_Amesh_TreeBuild   building either structure
//   BM_ThesisBruteForce_PerVertex       the thesis' brute force (every cell of B for one vertex of
//                                      A), 100k-cell B: its time per vertex, times 100k vertices,
//                                      estimates the full run
//   BM_Amesh_VertexMode_100k            the whole vertex-mode test of A's 100k vertices against
//                                      the same B
//   BM_Amesh_AnimationStep              one step of a path (B moved, A's tagged cells found from
//                                      last step's answers), A and B 100k tetrahedra each
#include <benchmark/benchmark.h>

#include <chrono>
#include <random>

#include <vtkGenericCell.h>
#include <vtkNew.h>
#include <vtkStaticCellLocator.h>
#include <vtkUnstructuredGrid.h>

#include "core/collision/collision.h"
#include "core/io/vtk_grid.h"
#include "core/parallel.h"
#include "core/sample_meshes.h"

namespace {

using namespace amesh;

Mesh box(int n, double size, std::uint64_t seed) {
  BoxSampleParams p;
  p.nx = p.ny = p.nz = n;
  p.size = size;
  p.seed = seed;
  p.bad_fraction = 0.02;
  return box_tetrahedra(p);
}

const Mesh& big() {
  static const Mesh m = box(55, 1.0, 1);  // 998,250 tetrahedra
  return m;
}

const std::vector<double>& random_points() {
  static const std::vector<double> pts = [] {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> p(3 * 1000000);
    for (double& x : p) x = u(rng);
    return p;
  }();
  return pts;
}

vtkUnstructuredGrid* big_grid() {
  static vtkSmartPointer<vtkUnstructuredGrid> g = io::mesh_to_grid(big());
  return g;
}

void BM_VtkStaticCellLocator_Build(benchmark::State& state) {
  for (auto _ : state) {
    vtkNew<vtkStaticCellLocator> locator;
    locator->SetDataSet(big_grid());
    locator->BuildLocator();
    benchmark::DoNotOptimize(locator.GetPointer());
  }
}

void BM_VtkStaticCellLocator_FindCell(benchmark::State& state) {
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(big_grid());
  locator->BuildLocator();
  const auto& pts = random_points();
  vtkNew<vtkGenericCell> cell;
  double pcoords[3], weights[4];
  std::size_t found = 0;
  for (auto _ : state) {
    found = 0;
    for (std::size_t i = 0; i < pts.size() / 3; ++i) {
      double p[3] = {pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]};
      found += locator->FindCell(p, 0.0, cell, pcoords, weights) >= 0;
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(pts.size() / 3));
  state.counters["found"] = static_cast<double>(found);
}

void BM_Amesh_TreeBuild(benchmark::State& state) {
  for (auto _ : state) {
    collision::Collider c(big(), big(), {collision::Mode::Vertex, false});
    benchmark::DoNotOptimize(&c);
    state.counters["tree_MB"] = static_cast<double>(c.tree().memory_bytes()) / 1e6;
  }
}

void BM_Amesh_Locate(benchmark::State& state) {
  collision::Collider c(big(), big(), {collision::Mode::Vertex, false});
  const auto& pts = random_points();
  const std::size_t n = pts.size() / 3;
  std::vector<Index> where(n);
  for (auto _ : state) {
    parallel_for_chunks(
        n,
        [&](std::size_t b, std::size_t e) {
          for (std::size_t i = b; i < e; ++i) where[i] = c.locate(pts.data() + 3 * i);
        },
        8192);
  }
  std::size_t found = 0;
  for (Index w : where) found += w >= 0;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(n));
  state.counters["found"] = static_cast<double>(found);
}

// 100k-cell B (box 26: 105,456 tetrahedra) and A with ~100k vertices (box 46: 97,336 vertices).
const Mesh& b100k() {
  static const Mesh m = box(26, 0.6, 7);
  return m;
}
const Mesh& a100k_vertices() {
  static const Mesh m = box(45, 1.0, 3);
  return m;
}

void BM_ThesisBruteForce_PerVertex(benchmark::State& state) {
  // The brute force over a sample of A's vertices (a 1-cell A per vertex would change the work):
  // every 500th vertex of A against every cell of B.
  const Mesh& a = a100k_vertices();
  const Mesh& b = b100k();
  Mesh sample;
  sample.dimension = 3;
  sample.cell_dimension = 3;
  for (std::size_t v = 0; v + 4 <= a.vertex_count(); v += 500 * 4) {
    for (std::size_t k = 0; k < 4; ++k)
      for (std::size_t x = 0; x < 3; ++x) sample.points.push_back(a.points[3 * (v + 500 * k) % a.points.size() + x]);
    const auto base = static_cast<Index>(sample.vertex_count() - 4);
    for (Index k = 0; k < 4; ++k) sample.cells.push_back(base + k);
  }
  const Transform place = Transform::translation(0.2, 0.2, 0.2);
  double seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = collision::brute_force(sample, b, {collision::Mode::Vertex, false}, place);
    benchmark::DoNotOptimize(r.tagged_count);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const double per_vertex =
      seconds / static_cast<double>(state.iterations()) / static_cast<double>(sample.vertex_count());
  state.counters["sample_vertices"] = static_cast<double>(sample.vertex_count());
  state.counters["est_full_s"] = per_vertex * static_cast<double>(a.vertex_count());
}

void BM_Amesh_VertexMode_100k(benchmark::State& state) {
  const Mesh& a = a100k_vertices();
  const Mesh& b = b100k();
  collision::Collider c(a, b, {collision::Mode::Vertex, false});
  const Transform place = Transform::translation(0.2, 0.2, 0.2);
  std::size_t tagged = 0;
  std::uint64_t k = 0;
  for (auto _ : state) {
    // A fresh collider state each time: no hints from the previous iteration.
    state.PauseTiming();
    collision::Collider fresh(a, b, {collision::Mode::Vertex, false});
    state.ResumeTiming();
    tagged = fresh.run(place).tagged_count;
    ++k;
  }
  state.counters["vertices_of_A"] = static_cast<double>(a.vertex_count());
  state.counters["cells_of_B"] = static_cast<double>(b.cell_count());
  state.counters["tagged"] = static_cast<double>(tagged);
  benchmark::DoNotOptimize(c.options());
}

void BM_Amesh_AnimationStep(benchmark::State& state) {
  static const Mesh a = box(26, 1.0, 5);  // 105,456 tetrahedra
  const Mesh& b = b100k();
  const collision::Mode mode = state.range(0) ? collision::Mode::Overlap : collision::Mode::Vertex;
  collision::Collider c(a, b, {mode, false});
  collision::Path path;
  path.move = {0.8, 0.5, 0.4};
  path.degrees = 60;
  path.pivot = {0.3, 0.3, 0.3};
  path.steps = 60;
  const Transform start = Transform::translation(-0.3, -0.1, 0.0);
  int k = 0;
  std::size_t tagged = 0;
  for (auto _ : state) {
    tagged += c.run(path.at_step(k, start)).tagged_count;
    k = (k + 1) % (path.steps + 1);
  }
  state.counters["tagged_per_step"] = static_cast<double>(tagged) / static_cast<double>(state.iterations());
  state.SetLabel(std::string(collision::mode_name(mode)));
}

}  // namespace

BENCHMARK(BM_VtkStaticCellLocator_Build)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_Amesh_TreeBuild)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_VtkStaticCellLocator_FindCell)->Unit(benchmark::kMillisecond)->Iterations(1);
void BM_Amesh_LocateAll(benchmark::State& state) {
  collision::Collider c(big(), big(), {collision::Mode::Vertex, false});
  const auto& pts = random_points();
  const std::size_t n = pts.size() / 3;
  std::vector<Index> where;
  for (auto _ : state) where = c.locate_all(pts.data(), n);
  std::size_t found = 0;
  for (Index w : where) found += w >= 0;
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(n));
  state.counters["found"] = static_cast<double>(found);
}

BENCHMARK(BM_Amesh_LocateAll)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
BENCHMARK(BM_Amesh_Locate)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
BENCHMARK(BM_ThesisBruteForce_PerVertex)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_Amesh_VertexMode_100k)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();
BENCHMARK(BM_Amesh_AnimationStep)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(61)->UseRealTime();
BENCHMARK_MAIN();
