// Image meshing on tux-large_garrett_cc0.png (933 x 1139, 1.06 megapixels), default parameters
// (threshold 4 %, fill mode), compared in the same run with the floor the issue names:
//   BM_Decode             OpenImageIO decoding (8-bit files into the byte store)
//   BM_Classify           kept / boundary / contrast per pixel (recomputed when the layers change)
//   BM_SliderMove/K       what a threshold move recomputes: importance mask + K thinning iterations
//   BM_AfterDecoding      classify .. colours and fidelity (everything but decoding)
//   BM_Pipeline           decode to output mesh
//   BM_PlainCdt           CGAL's constrained Delaunay triangulation of the same output points and
//                         boundary segments, nothing else (spatially sorted insertion)
//   BM_Engine             the cgal2d engine on the same request (CDT + domain marking + conversion)
// Target: BM_SliderMove <= 30 ms, BM_Pipeline <= 300 ms, BM_AfterDecoding <= 2 x BM_PlainCdt.
#include <benchmark/benchmark.h>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <filesystem>
#include <string>

#include "core/engines/mesher.h"
#include "core/image/image_mesher.h"
#include "core/io/image_io.h"

namespace {

const std::string kImage = std::string(AMESH_SHARED_DATA) + "/images/tux-large_garrett_cc0.png";

const amesh::image::Image& tux() {
  static const amesh::image::Image image = amesh::io::read_image(kImage);
  return image;
}

void BM_Decode(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(amesh::io::read_image(kImage).pixel_count());
}

void BM_Classify(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(amesh::image::classify_pixels(tux(), {}).kept.data());
}

void BM_SliderMove(benchmark::State& state) {
  const auto domain = amesh::image::classify_pixels(tux(), {});
  const int k = static_cast<int>(state.range(0));
  double t = 4.0;
  std::size_t kept = 0;
  for (auto _ : state) {
    auto mask = amesh::image::important_vertices(domain, t);
    amesh::image::thin(mask, domain.width, domain.height, k);
    kept = amesh::image::count_important(mask);
    t = t == 4.0 ? 4.5 : 4.0;  // a slider step
  }
  state.counters["important"] = static_cast<double>(kept);
}

void BM_AfterDecoding(benchmark::State& state) {
  std::size_t vertices = 0;
  amesh::image::StageTimes times;
  double engine = 0;
  for (auto _ : state) {
    const auto r = amesh::image::mesh_image(tux(), {});
    vertices = r.mesh.vertex_count();
    times = r.report.times;
    engine = r.report.engine.seconds;
  }
  state.counters["vertices"] = static_cast<double>(vertices);
  // The stages of the last run, in milliseconds.
  state.counters["classify_ms"] = 1e3 * times.classify;
  state.counters["mask_ms"] = 1e3 * (times.importance + times.thinning);
  state.counters["request_ms"] = 1e3 * (times.remesh - engine);
  state.counters["engine_ms"] = 1e3 * engine;
  state.counters["colour_ms"] = 1e3 * times.colour;
}

void BM_Pipeline(benchmark::State& state) {
  for (auto _ : state) {
    const auto r = amesh::image::mesh_image(amesh::io::read_image(kImage), {});
    benchmark::DoNotOptimize(r.mesh.cells.data());
  }
}

amesh::engines::MeshRequest tux_request() {
  const amesh::image::ImageMeshParams params;
  const auto domain = amesh::image::classify_pixels(tux(), params.layers);
  const auto mask = amesh::image::important_vertices(domain, params.threshold_percent);
  return amesh::image::remesh_request(tux(), domain, mask, params);
}

// The cgal2d engine alone on the request the image mesher builds: the plain CDT plus the domain
// marking and the conversion to a Mesh.
void BM_Engine(benchmark::State& state) {
  const amesh::engines::MeshRequest request = tux_request();
  const auto engine = amesh::engines::make_engine("cgal2d");
  std::size_t cells = 0;
  for (auto _ : state) cells = engine->mesh(request, nullptr).mesh.cell_count();
  state.counters["cells"] = static_cast<double>(cells);
}

void BM_PlainCdt(benchmark::State& state) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, CGAL::Default, CGAL::Exact_predicates_tag>;
  const amesh::Plc plc = tux_request().input;
  std::vector<K::Point_2> points;
  for (std::size_t i = 0; i < plc.point_count(); ++i) points.emplace_back(plc.points[2 * i], plc.points[2 * i + 1]);
  std::vector<std::pair<std::size_t, std::size_t>> segments;
  for (std::size_t s = 0; s + 1 < plc.segments.size(); s += 2)
    segments.emplace_back(static_cast<std::size_t>(plc.segments[s]), static_cast<std::size_t>(plc.segments[s + 1]));
  std::size_t faces = 0;
  for (auto _ : state) {
    Cdt cdt;
    cdt.insert_constraints(points.begin(), points.end(), segments.begin(), segments.end());
    faces = cdt.number_of_faces();
  }
  state.counters["points"] = static_cast<double>(points.size());
  state.counters["faces"] = static_cast<double>(faces);
}

}  // namespace

BENCHMARK(BM_Decode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Classify)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SliderMove)->Arg(0)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlainCdt)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Engine)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AfterDecoding)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pipeline)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  if (!std::filesystem::exists(kImage)) {
    std::fprintf(stderr, "bench_image: %s is missing (../shared/data)\n", kImage.c_str());
    return 1;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
