// Quality throughput on a generated ~1M-tetrahedron mesh, side by side with VTK's vtkMeshQuality
// computing one measure (tetrahedron shape) on the same mesh in the same run.
//   BM_VtkMeshQuality_Shape   the peer
//   BM_Amesh_Shape            cell_quality(Shape): the measure alone (all cores)
//   BM_Amesh_FullEvaluation   evaluate_cells: shape + min/max dihedral + class and degree
// Counters: items_per_second = tetrahedra per second; bytes_per_tet = the core mesh plus its
// quality arrays, divided by the number of tetrahedra.
#include <benchmark/benchmark.h>

#include <vtkCellData.h>
#include <vtkMeshQuality.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>

#include "core/evaluation.h"
#include "core/io/vtk_grid.h"
#include "core/quality.h"
#include "core/sample_meshes.h"

namespace {

const amesh::Mesh& mesh() {
  static const amesh::Mesh m = [] {
    amesh::BoxSampleParams p;
    p.nx = p.ny = p.nz = 55;  // 6 * 55^3 = 998,250 tetrahedra
    p.bad_fraction = 0.02;
    return amesh::box_tetrahedra(p);
  }();
  return m;
}

vtkUnstructuredGrid* grid() {
  static vtkSmartPointer<vtkUnstructuredGrid> g = amesh::io::mesh_to_grid(mesh());
  return g;
}

double mesh_bytes(const amesh::Mesh& m) {
  return static_cast<double>(m.points.size() * sizeof(double) + m.cells.size() * sizeof(amesh::Index) +
                             m.regions.size() * sizeof(amesh::Index));
}

void BM_VtkMeshQuality_Shape(benchmark::State& state) {
  vtkUnstructuredGrid* g = grid();
  for (auto _ : state) {
    vtkNew<vtkMeshQuality> q;
    q->SetInputData(g);
    q->SetTetQualityMeasureToShape();
    q->SaveCellQualityOn();
    q->Update();
    benchmark::DoNotOptimize(q->GetOutput());
  }
  state.SetItemsProcessed(state.iterations() * g->GetNumberOfCells());
}

void BM_Amesh_Shape(benchmark::State& state) {
  const amesh::Mesh& m = mesh();
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto q = amesh::cell_quality(m, amesh::QualityMeasure::Shape);
    bytes = q.size() * sizeof(double);
    benchmark::DoNotOptimize(q.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(m.cell_count()));
  state.counters["bytes_per_tet"] = (mesh_bytes(m) + static_cast<double>(bytes)) / static_cast<double>(m.cell_count());
}

void BM_Amesh_FullEvaluation(benchmark::State& state) {
  const amesh::Mesh& m = mesh();
  double bytes = 0;
  for (auto _ : state) {
    auto e = amesh::evaluate_cells(m);
    bytes = static_cast<double>(e.shape.size() * sizeof(double) * 3 + e.classification.classes.size() +
                                e.classification.degrees.size() * sizeof(float) + e.classification.degenerate.size());
    benchmark::DoNotOptimize(e.shape.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(m.cell_count()));
  state.counters["bytes_per_tet"] = (mesh_bytes(m) + bytes) / static_cast<double>(m.cell_count());
}

}  // namespace

BENCHMARK(BM_VtkMeshQuality_Shape)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_Amesh_Shape)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_Amesh_FullEvaluation)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

BENCHMARK_MAIN();
