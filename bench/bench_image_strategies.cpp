// Both image meshing strategies side by side in one run, on the shared images at the threshold
// method's vertex counts (issue 13's table): the threshold method, greedy insertion with sampled
// colours and the engine's Delaunay triangulation (our reproduction of the greedy anchor),
// with fitted colours, with data-dependent flips too (the default), and with a 20-degree minimum
// angle at the same total (pixels chosen on the quality mesh, Steiner points counted). Then the speed row: the
// 1-megapixel Tux redraw to 28,322 vertices after decoding, against the threshold pipeline on the same image, medians
// of five runs. Last, a dithered image (Floyd-Steinberg to 2 levels per channel of the BrainT1 slice): the worst case
// of the threshold method, which keeps half its pixels.
//
//   bench_image_strategies [SHARED_DATA]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/image/image_mesher.h"
#include "core/io/image_io.h"

using namespace amesh;
using namespace amesh::image;

namespace {

using Clock = std::chrono::steady_clock;

struct Row {
  const char* file;
  double threshold;
  std::size_t vertices;  // the threshold method's vertex count there (the table)
  double anchor;         // the greedy-insertion prototype at that count (dB)
};

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

ImageMeshParams error_params(std::size_t vertices, VertexColours colours = VertexColours::Auto, double min_angle = 0,
                             bool flips = true) {
  ImageMeshParams p;
  p.strategy = Strategy::Error;
  p.vertices = vertices;
  p.flips = flips;
  p.remesh.colours = colours;
  p.remesh.min_angle = min_angle;
  return p;
}

Image dithered(const Image& source) {
  Image out = as_float(source);
  std::vector<float> err(out.rgba);
  const int w = out.width, h = out.height;
  for (int r = 0; r < h; ++r)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        const std::size_t i = out.index(x, r) + static_cast<std::size_t>(c);
        const float old = err[i], value = old < 127.5f ? 0.0f : 255.0f, e = old - value;
        out.rgba[i] = value;
        auto spread = [&](int dx, int dr, float weight) {
          if (x + dx < 0 || x + dx >= w || r + dr >= h) return;
          err[out.index(x + dx, r + dr) + static_cast<std::size_t>(c)] += e * weight;
        };
        spread(1, 0, 7.0f / 16);
        spread(-1, 1, 3.0f / 16);
        spread(0, 1, 5.0f / 16);
        spread(1, 1, 1.0f / 16);
      }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string data = argc > 1 ? argv[1] : "../shared/data";
  const Row rows[] = {{"BrainT1Slice.png", 8, 11652, 38.12},
                      {"BrainT1Slice.png", 4, 20767, 43.44},
                      {"BrainProtonDensitySlice.png", 8, 12714, 34.91},
                      {"tux_lewing_logo.png", 8, 12739, 44.29},
                      {"tux-large_garrett_cc0.png", 4, 28322, 55.57}};
  std::printf(
      "| image | vertices | threshold method | greedy anchor (issue) | greedy, sampled colours | + fitted colours | + "
      "data-dependent flips (default) | min angle 20 (same total) | time |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  try {
    for (const Row& row : rows) {
      const Image image = io::read_image(data + "/images/" + row.file);
      ImagePipeline pipeline(image);
      ImageMeshParams t;
      t.threshold_percent = row.threshold;
      const ImageMeshResult th = pipeline.run(t);
      const ImageMeshResult sampled = pipeline.run(error_params(row.vertices, VertexColours::Sampled, 0, false));
      const ImageMeshResult fitted_only = pipeline.run(error_params(row.vertices, VertexColours::Fitted, 0, false));
      ImagePipeline fresh(image);
      const auto start = Clock::now();
      const ImageMeshResult fitted = fresh.run(error_params(row.vertices));
      const double took = seconds_since(start);
      // Under the 20-degree bound the budget counts the Steiner points too (at most that many).
      const auto angle_start = Clock::now();
      const ImageMeshResult angle = pipeline.run(error_params(row.vertices, VertexColours::Auto, 20));
      const double angle_took = seconds_since(angle_start);
      std::printf(
          "| %s, %g %% | %zu | %.2f dB (%zu vertices) | %.2f dB | %.2f dB | %.2f dB | %.2f dB | %.2f dB (%zu vertices, "
          "%zu Steiner, min angle %.1f, %.1f s) | %.3f s |\n",
          row.file, row.threshold, row.vertices, th.report.fidelity.psnr_db, th.report.vertices, row.anchor,
          sampled.report.fidelity.psnr_db, fitted_only.report.fidelity.psnr_db, fitted.report.fidelity.psnr_db,
          angle.report.fidelity.psnr_db, angle.report.vertices, angle.report.steiner_points, angle.report.min_angle,
          angle_took, took);
      std::fflush(stdout);
    }
    // Speed: after decoding, fresh pipelines (nothing cached), medians of five.
    const Image tux = io::read_image(data + "/images/tux-large_garrett_cc0.png");
    std::vector<double> threshold_times, error_times, insertion_times;
    for (int k = 0; k < 5; ++k) {
      auto start = Clock::now();
      const ImageMeshResult a = mesh_image(tux, ImageMeshParams{});
      threshold_times.push_back(seconds_since(start));
      start = Clock::now();
      const ImageMeshResult b = mesh_image(tux, error_params(28322));
      error_times.push_back(seconds_since(start));
      insertion_times.push_back(b.report.times.importance);
    }
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    std::printf("\nspeed, tux-large_garrett_cc0.png (%d x %d), after decoding, median of 5:\n", tux.width, tux.height);
    std::printf("  threshold 4 %%:                 %.3f s\n", median(threshold_times));
    std::printf("  error-driven, 28,322 vertices:  %.3f s (greedy insertion %.3f s)\n", median(error_times),
                median(insertion_times));

    const Image dither = dithered(io::read_image(data + "/images/BrainT1Slice.png"));
    const ImageMeshResult dt = mesh_image(dither, ImageMeshParams{});
    const ImageMeshResult de = mesh_image(dither, error_params(dt.report.vertices));
    const ImageMeshResult dh = mesh_image(dither, error_params(dt.report.vertices / 4));
    std::printf("\ndithered BrainT1Slice (2 levels per channel, %zu pixels):\n", dither.pixel_count());
    std::printf("  threshold 4 %%:        %zu vertices, %.2f dB\n", dt.report.vertices, dt.report.fidelity.psnr_db);
    std::printf("  error-driven, same:   %zu vertices, %.2f dB\n", de.report.vertices, de.report.fidelity.psnr_db);
    std::printf("  error-driven, 1/4:    %zu vertices, %.2f dB\n", dh.report.vertices, dh.report.fidelity.psnr_db);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_image_strategies: %s\n", e.what());
    return 1;
  }
  return 0;
}
