// The netgen engine against nglib called directly, in the same run: the same surface (the shared
// elephant, its points in the order its triangles use them, as the engine hands them on) and the
// same parameters (nglib's defaults with maxh, fineness 0.5, grading 0.3, 3 volume optimisation
// steps, the overlapping-boundary check), so both give the same mesh. Ours: the engine through
// the worker (kept from the warm-up call: the request packed, the surface checked and turned
// outward, the mesh packed back and validated). Each side is called once before it is timed.
#include <benchmark/benchmark.h>

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/engines/mesher.h"
#include "core/io/mesh_io.h"

namespace nglib {
#include <nglib.h>
}

namespace {

struct Surface {
  std::vector<double> points;
  std::vector<int> triangles;  // 0-based
  amesh::engines::MeshRequest request;
};

// The elephant with its points in first-use order (what the engine's surface check makes of it).
const Surface& elephant() {
  static const Surface s = [] {
    Surface out;
    const amesh::Mesh m = amesh::io::read_mesh(std::string(AMESH_SHARED_DATA) + "/meshes/surface/elephant.off");
    std::vector<int> renumber(m.vertex_count(), -1);
    for (const amesh::Index v : m.cells) {
      const auto old = static_cast<std::size_t>(v);
      if (renumber[old] < 0) {
        renumber[old] = static_cast<int>(out.points.size() / 3);
        out.points.insert(out.points.end(), m.points.begin() + static_cast<std::ptrdiff_t>(3 * old),
                          m.points.begin() + static_cast<std::ptrdiff_t>(3 * old + 3));
      }
      out.triangles.push_back(renumber[old]);
    }
    out.request.input = amesh::plc_from_surface(m);
    return out;
  }();
  return s;
}

// Sizes: the edges of regular tetrahedra of volume 1e-6 and 1e-7 (the Python bench's cases).
double size_of(std::int64_t exponent) { return std::cbrt(6.0 * std::sqrt(2.0) * std::pow(10.0, -double(exponent))); }

// Netgen prints its progress to standard output; the engine sends it to /dev/null, and so does
// the direct call (printing it costs time).
struct QuietStdout {
  int saved = ::dup(STDOUT_FILENO);
  QuietStdout() {
    std::fflush(stdout);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    ::close(null);
  }
  ~QuietStdout() {
    std::fflush(stdout);
    ::dup2(saved, STDOUT_FILENO);
    ::close(saved);
  }
};

int nglib_volume_mesh(const Surface& s, double maxh) {
  const QuietStdout quiet;
  nglib::Ng_Init();
  nglib::Ng_Mesh* mesh = nglib::Ng_NewMesh();
  for (std::size_t p = 0; p < s.points.size() / 3; ++p) {
    double x[3] = {s.points[3 * p], s.points[3 * p + 1], s.points[3 * p + 2]};
    nglib::Ng_AddPoint(mesh, x);
  }
  for (std::size_t t = 0; t < s.triangles.size() / 3; ++t) {
    int pi[3] = {s.triangles[3 * t] + 1, s.triangles[3 * t + 1] + 1, s.triangles[3 * t + 2] + 1};
    nglib::Ng_AddSurfaceElement(mesh, nglib::NG_TRIG, pi);
  }
  nglib::Ng_Meshing_Parameters mp;
  mp.maxh = maxh;
  mp.minh = 0;
  mp.fineness = 0.5;
  mp.grading = 0.3;
  mp.optsteps_3d = 3;
  mp.optvolmeshenable = 1;
  mp.check_overlapping_boundary = 1;
  const bool ok = nglib::Ng_GenerateVolumeMesh(mesh, &mp) == nglib::NG_OK;
  const int cells = ok ? nglib::Ng_GetNE(mesh) : -1;
  nglib::Ng_DeleteMesh(mesh);
  nglib::Ng_Exit();
  return cells;
}

void BM_NglibDirect(benchmark::State& state) {
  const Surface& s = elephant();
  const double h = size_of(state.range(0));
  int cells = nglib_volume_mesh(s, h);  // (warm-up)
  for (auto _ : state) cells = nglib_volume_mesh(s, h);
  if (cells < 0) state.SkipWithError("Ng_GenerateVolumeMesh failed");
  state.counters["tetrahedra"] = cells;
}

void BM_AmeshNetgen(benchmark::State& state) {
  amesh::engines::MeshRequest r = elephant().request;
  r.engine_options["maxh"] = size_of(state.range(0));
  const auto engine = amesh::engines::make_engine("netgen");
  std::size_t cells = engine->mesh(r).mesh.cell_count();  // (warm-up: the worker started, the plugin open)
  for (auto _ : state) cells = engine->mesh(r).mesh.cell_count();
  state.counters["tetrahedra"] = static_cast<double>(cells);
}

}  // namespace

// Interleaved by size: the library and ours at 1e-6, then both at 1e-7.
BENCHMARK(BM_NglibDirect)->Arg(6)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_AmeshNetgen)->Arg(6)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_NglibDirect)->Arg(7)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_AmeshNetgen)->Arg(7)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

BENCHMARK_MAIN();
