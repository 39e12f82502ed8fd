// The error-driven image meshing strategy (greedy insertion, fitted colours, budgets, PSNR
// targets): known answers on generated images, invariants on the shared images.
#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "core/errors.h"
#include "core/image/error_driven.h"
#include "core/image/image_mesher.h"
#include "core/image/raster.h"
#include "core/io/image_io.h"
#include "test_support.h"

using namespace amesh;
using namespace amesh::image;

namespace {

ImageMeshParams budget(std::size_t n) {
  ImageMeshParams p;
  p.strategy = Strategy::Error;
  p.vertices = n;
  return p;
}

ImageMeshParams target(double db) {
  ImageMeshParams p;
  p.strategy = Strategy::Error;
  p.psnr_db = db;
  return p;
}

// Colour linear in x and y (whole numbers at every pixel centre).
Image gradient(int w, int h) {
  Image img = make_image(w, h);
  for (int r = 0; r < h; ++r)
    for (int x = 0; x < w; ++x) set_pixel(img, x, r, {float(2 * x), float(3 * r), float(100 + x + r), 255});
  return img;
}

Image noise(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> level(0, 255);
  Image img = make_image(w, h);
  for (int r = 0; r < h; ++r)
    for (int x = 0; x < w; ++x) set_pixel(img, x, r, {float(level(rng)), float(level(rng)), float(level(rng)), 255});
  return img;
}

// A smooth picture with a sharp disc on it, opaque.
Image scene(int w, int h) {
  Image img = make_image(w, h);
  for (int r = 0; r < h; ++r)
    for (int x = 0; x < w; ++x) {
      const double s = 127.5 + 100 * std::sin(x * 0.11) * std::cos(r * 0.07);
      const bool in = std::hypot(x - w * 0.6, r - h * 0.4) < h * 0.25;
      set_pixel(img, x, r, in ? Rgba{250, 40, 20, 255} : Rgba{float(s), float(255 - s), 90, 255});
    }
  return img;
}

// The PSNR of a mesh's vertex colours against the image, computed here from scratch: every kept
// pixel whose centre some triangle covers, once, with the colour interpolated in that triangle.
double independent_psnr(const Image& img, const PixelDomain& d, const Mesh& m) {
  const Attribute* colour = m.find_vertex_attribute("color");
  if (!colour) return std::nan("");
  std::vector<char> seen(img.pixel_count(), 0);
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    const Index* v = m.cells.data() + 3 * c;
    auto corner = [&](int k) { return RasterPoint{m.points[2 * v[k]], img.height - m.points[2 * v[k] + 1]}; };
    rasterize_triangle(corner(0), corner(1), corner(2), img.width, img.height,
                       [&](int x, int row, double l0, double l1, double l2) {
                         const std::size_t i = static_cast<std::size_t>(row) * img.width + x;
                         if (!d.kept[i] || seen[i]) return;
                         seen[i] = 1;
                         const Rgba p = img.at(x, row);
                         for (int ch = 0; ch < 3; ++ch) {
                           const double value = l0 * colour->values[4 * v[0] + ch] +
                                                l1 * colour->values[4 * v[1] + ch] + l2 * colour->values[4 * v[2] + ch];
                           sum += (value - p[ch]) * (value - p[ch]);
                         }
                         ++n;
                       });
  }
  const double mse = sum / (3.0 * n);
  return mse < kExactMse ? INFINITY : 10 * std::log10(255.0 * 255.0 / mse);
}

}  // namespace

class TestImageError : public QObject {
  Q_OBJECT
 private slots:
  void linear_gradient_needs_only_its_corners() {
    const Image img = gradient(64, 48);
    const ImageMeshResult r = mesh_image(img, budget(500));
    QCOMPARE(r.report.vertices, std::size_t{4});
    QVERIFY(std::isinf(r.report.fidelity.psnr_db));
    QVERIFY(!r.report.warnings.empty());  // the budget was not needed
    QCOMPARE(r.report.strategy, Strategy::Error);
    QCOMPARE(r.report.colours, VertexColours::Fitted);
    // A PSNR target: the corners alone already reach it.
    QCOMPARE(mesh_image(img, target(60)).report.vertices, std::size_t{4});
  }

  void two_colour_split_needs_its_edge() {
    Image img = make_image(50, 30, {200, 30, 30, 255});
    for (int r = 0; r < 30; ++r)
      for (int x = 20; x < 50; ++x) set_pixel(img, x, r, {30, 30, 200, 255});
    const ImageMeshResult r = mesh_image(img, budget(1000));
    QVERIFY2(std::isinf(r.report.fidelity.psnr_db), std::to_string(r.report.fidelity.psnr_db).c_str());
    // Only the corners and the two columns beside the edge (Delaunay's diagonals zigzag across the
    // edge, so greedy insertion fills both columns rather than stopping at their ends: 38 vertices).
    QVERIFY(r.report.vertices <= 4 + 2 * 30);
    for (std::size_t v = 0; v < r.mesh.vertex_count(); ++v) {
      const double x = r.mesh.points[2 * v], y = r.mesh.points[2 * v + 1];
      const bool corner_column = x == 0.5 || x == 49.5, edge_column = x == 19.5 || x == 20.5;
      QVERIFY(corner_column || edge_column);
      if (corner_column) QVERIFY(y == 0.5 || y == 29.5);
    }
  }

  void budget_is_met_exactly() {
    const Image img = scene(120, 90);
    ImagePipeline pipeline(img);
    for (const std::size_t n : {4u, 5u, 50u, 333u, 2000u, 7000u}) {
      const ImageMeshResult r = pipeline.run(budget(n));
      QCOMPARE(r.report.vertices, n);
      QCOMPARE(r.mesh.vertex_count(), n);
      QCOMPARE(r.report.steiner_points, std::size_t{0});
      QCOMPARE(r.report.budget, n);
      QCOMPARE(r.report.important_before, n);
    }
    // Fewer vertices than the boundary needs: refused, saying how many it needs.
    Image clear = make_image(40, 40, {0, 0, 0, 0});
    for (int r = 10; r < 30; ++r)
      for (int x = 5; x < 25 + r % 3; ++x) set_pixel(clear, x, r, {90, 90, 90, 255});
    ImageMeshParams few = budget(5);
    few.remesh.mode = FillMode::Holes;
    try {
      mesh_image(clear, few);
      QFAIL("a budget below the boundary's vertices was accepted");
    } catch (const InvalidArgumentError& e) {
      QVERIFY2(std::string(e.what()).find("the boundary needs") != std::string::npos, e.what());
    }
    ImageMeshParams both = budget(100);
    both.psnr_db = 30;
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, mesh_image(img, both));
  }

  void psnr_target_reached_without_spare_vertices() {
    const Image img = scene(160, 120);
    ImagePipeline pipeline(img);
    for (const double db : {28.0, 35.0, 42.0}) {
      const ImageMeshResult r = pipeline.run(target(db));
      QVERIFY2(r.report.fidelity.psnr_db >= db, std::to_string(r.report.fidelity.psnr_db).c_str());
      QCOMPARE(r.report.psnr_target, db);
      QVERIFY(r.report.search_meshes >= 2);
      // The prefix that many vertices shorter than the documented tolerance misses the target.
      const std::size_t n = r.report.vertices;
      const std::size_t spare = std::max<std::size_t>(8, static_cast<std::size_t>(kPsnrSearchTolerance * n)) + 1;
      QVERIFY(n > spare);
      const ImageMeshResult fewer = pipeline.run(budget(n - spare));
      QVERIFY2(fewer.report.fidelity.psnr_db < db,
               (std::to_string(n) + " vertices: " + std::to_string(fewer.report.fidelity.psnr_db)).c_str());
    }
    // An unreachable target ends with a warning, not a loop.
    Image tiny = noise(12, 10, 3);
    const ImageMeshResult all = mesh_image(tiny, target(199));
    QVERIFY(std::isinf(all.report.fidelity.psnr_db) || !all.report.warnings.empty());
  }

  void pipeline_agrees_with_fresh_runs_and_slices_insertion() {
    const Image img = scene(160, 120);
    // A PSNR target after a larger budget (the cached inserter holds longer prefixes) gives the
    // fresh run's mesh.
    ImagePipeline pipeline(img);
    pipeline.run(budget(6000));
    const ImageMeshResult cached = pipeline.run(target(36)), fresh = mesh_image(img, target(36));
    QCOMPARE(cached.report.vertices, fresh.report.vertices);
    QVERIFY(cached.mesh.cells == fresh.mesh.cells);
    // With a time limit the overlay's insertion goes in slices: each call returns the prefix reached
    // and says whether more is pending; repeated calls get to the budget.
    ImagePipeline sliced(img);
    sliced.set_insertion_time_limit(1e-9);  // stops at the first look at the clock (256 insertions)
    const ImageMeshParams p = budget(3000);
    std::size_t calls = 0, shown = 0;
    do {
      const std::vector<std::uint8_t>& mask = sliced.important(p);
      std::size_t now = 0;
      for (const std::uint8_t m : mask) now += (m == 1 || m == kMaskBoundaryPoint);
      QVERIFY(now >= shown);
      shown = now;
      QVERIFY(++calls < 1000);
    } while (sliced.insertion_pending());
    QVERIFY(calls > 2);
    QCOMPARE(sliced.greedy(p).vertex_count(), std::size_t{3000});
    QVERIFY(sliced.important(p) == ImagePipeline(img).important(p));
    // Neither a budget nor a target: refused, saying so.
    try {
      mesh_image(img, budget(0));
      QFAIL("neither a budget nor a target was accepted");
    } catch (const InvalidArgumentError& e) {
      QVERIFY2(std::string(e.what()).find("needs a vertex budget") != std::string::npos, e.what());
    }
  }

  void psnr_recomputed_independently() {
    const Image img = scene(150, 100);
    const PixelDomain d = classify_pixels(img, {});
    for (const VertexColours colours : {VertexColours::Sampled, VertexColours::Fitted}) {
      ImageMeshParams p = budget(900);
      p.remesh.colours = colours;
      const ImageMeshResult r = mesh_image(img, p);
      QCOMPARE(r.report.colours, colours);
      const double mine = independent_psnr(img, d, r.mesh);
      QVERIFY2(std::fabs(mine - r.report.fidelity.psnr_db) < 1e-9,
               (std::to_string(mine) + " vs " + std::to_string(r.report.fidelity.psnr_db)).c_str());
    }
    // The running PSNR of the greedy insertion (sampled colours) is the mesh's own.
    GreedyInserter greedy(img, d, budget(900));
    greedy.insert_until_count(900);
    ImageMeshParams sampled = budget(900);
    sampled.remesh.colours = VertexColours::Sampled;
    sampled.flips = false;  // the engine's Delaunay triangulation of the same pixels: the greedy one
    const ImageMeshResult r = mesh_image(img, sampled);
    QVERIFY2(std::fabs(greedy.running_psnr() - r.report.fidelity.psnr_db) < 0.05,
             (std::to_string(greedy.running_psnr()) + " vs " + std::to_string(r.report.fidelity.psnr_db)).c_str());
    // Data-dependent flips only lower the error (same pixels, same colours).
    sampled.flips = true;
    const ImageMeshResult flipped = mesh_image(img, sampled);
    QCOMPARE(flipped.report.vertices, r.report.vertices);
    QVERIFY2(flipped.report.fidelity.psnr_db > r.report.fidelity.psnr_db,
             std::to_string(flipped.report.fidelity.psnr_db).c_str());
    QVERIFY(flipped.report.engine.options.find("data-dependent edge flips") != std::string::npos);
  }

  void fitted_colours_beat_sampled() {
    const Image img = scene(150, 100);
    for (const std::size_t n : {100u, 600u, 3000u}) {
      ImageMeshParams s = budget(n), f = budget(n);
      s.remesh.colours = VertexColours::Sampled;
      f.remesh.colours = VertexColours::Fitted;
      const double ps = mesh_image(img, s).report.fidelity.psnr_db, pf = mesh_image(img, f).report.fidelity.psnr_db;
      QVERIFY2(pf >= ps, (std::to_string(pf) + " < " + std::to_string(ps)).c_str());
    }
    // The threshold strategy keeps sampled colours unless asked (the thesis' Table 5.1).
    ImageMeshParams t;
    QCOMPARE(mesh_image(img, t).report.colours, VertexColours::Sampled);
    t.remesh.colours = VertexColours::Fitted;
    QCOMPARE(mesh_image(img, t).report.colours, VertexColours::Fitted);
  }

  void data_dependent_flips_end_on_exact_regions() {
    // Regression: on the sample picture at 1,200 vertices, flat regions reproduced exactly gave the
    // flip pass two faces whose errors were rounding noise (1e-28, depending on the corners' order),
    // and it flipped an edge back and forth for ever. Every budget ends, each mesh valid and exact
    // where the picture is flat.
    const Image img = sample_picture();
    ImagePipeline pipeline(img);
    double previous = 0;
    for (const std::size_t n : {600u, 1200u, 1500u, 2400u}) {
      const ImageMeshResult r = pipeline.run(budget(n));
      QCOMPARE(r.report.vertices, n);
      validate(r.mesh);
      QVERIFY(r.report.fidelity.psnr_db > previous);
      previous = r.report.fidelity.psnr_db;
    }
  }

  void identical_output_twice() {
    const Image img = scene(100, 80);
    const ImageMeshResult a = mesh_image(img, budget(1500)), b = mesh_image(img, budget(1500));
    QVERIFY(a.mesh.points == b.mesh.points);
    QVERIFY(a.mesh.cells == b.mesh.cells);
    QVERIFY(a.mesh.find_vertex_attribute("color")->values == b.mesh.find_vertex_attribute("color")->values);
    // A pipeline that inserted further first gives the same prefix mesh.
    ImagePipeline pipeline(img);
    pipeline.run(budget(4000));
    const ImageMeshResult c = pipeline.run(budget(1500));
    QVERIFY(a.mesh.points == c.mesh.points);
    QVERIFY(a.mesh.cells == c.mesh.cells);
  }

  void holes_layers_and_minimum_angle() {
    // A disc on a transparent background: holes mode keeps the threshold method's outline.
    Image img = make_image(80, 80, {0, 0, 0, 0});
    for (int r = 0; r < 80; ++r)
      for (int x = 0; x < 80; ++x)
        if (std::hypot(x - 40, r - 40) < 30)
          set_pixel(img, x, r, {float(120 + 100 * std::sin(0.3 * x)), float(2 * r), float((x * r) % 256), 255});
    ImageMeshParams p = budget(400);
    p.remesh.mode = FillMode::Holes;
    const ImageMeshResult e = mesh_image(img, p);
    ImageMeshParams t;
    t.remesh.mode = FillMode::Holes;
    const ImageMeshResult th = mesh_image(img, t);
    auto area = [](const Mesh& m) {
      double a = 0;
      for (std::size_t c = 0; c < m.cell_count(); ++c) {
        const Index* v = m.cells.data() + 3 * c;
        const double* A = &m.points[2 * v[0]];
        const double* B = &m.points[2 * v[1]];
        const double* C = &m.points[2 * v[2]];
        const double s = (B[0] - A[0]) * (C[1] - A[1]) - (B[1] - A[1]) * (C[0] - A[0]);
        if (s <= 0) return -1.0;  // inverted or flat
        a += s / 2;
      }
      return a;
    };
    QVERIFY(area(e.mesh) > 0);
    QCOMPARE(area(e.mesh), area(th.mesh));
    QCOMPARE(e.report.vertices, std::size_t{400});
    QCOMPARE(e.report.fidelity.uncovered_pixels, th.report.fidelity.uncovered_pixels);
    // Every vertex is the centre of a kept pixel.
    for (std::size_t v = 0; v < e.mesh.vertex_count(); ++v) {
      const int x = static_cast<int>(e.mesh.points[2 * v]), row = static_cast<int>(80 - e.mesh.points[2 * v + 1]);
      QCOMPARE(img.at(x, row)[3], 255.0f);
    }
    // A minimum angle: met, Steiner points within the budget, colours still fitted.
    ImageMeshParams q = budget(400);
    q.remesh.min_angle = 20;
    const ImageMeshResult qr = mesh_image(scene(120, 90), q);
    QVERIFY2(qr.report.min_angle >= 20.0 - 1e-9, std::to_string(qr.report.min_angle).c_str());
    QVERIFY(qr.report.vertices <= 400);
    QVERIFY(qr.report.steiner_points > 0);
    QCOMPARE(qr.report.colours, VertexColours::Fitted);
  }

  void minimum_angle_judged_on_the_quality_mesh() {
    // Under a minimum angle the pixels are chosen on the quality mesh itself: the budget counts the
    // Steiner points and is nearly filled, the bound holds, the PSNR is the mesh's own, and it beats
    // refining the plain greedy choice afterwards at no more vertices.
    const Image img = scene(160, 120);
    ImageMeshParams q = budget(900);
    q.remesh.min_angle = 20;
    const ImageMeshResult r = mesh_image(img, q);
    QVERIFY(r.report.quality_insertion);
    QVERIFY2(r.report.vertices <= 900 && r.report.vertices >= 880, std::to_string(r.report.vertices).c_str());
    QVERIFY2(r.report.min_angle >= 20.0 - 1e-9, std::to_string(r.report.min_angle).c_str());
    const PixelDomain d = classify_pixels(img, q.layers);
    QVERIFY(std::abs(independent_psnr(img, d, r.mesh) - r.report.fidelity.psnr_db) < 1e-6);
    GreedyInserter greedy(img, d, q);
    greedy.insert_until_count(900);
    std::size_t lo = greedy.initial_count(), hi = 900;
    ImageMeshResult plain = remesh_image(img, d, greedy.mask(lo), q);
    while (hi > lo + 1) {
      const std::size_t mid = lo + (hi - lo) / 2;
      ImageMeshResult m = remesh_image(img, d, greedy.mask(mid), q);
      if (m.report.vertices <= r.report.vertices) {
        lo = mid;
        plain = std::move(m);
      } else {
        hi = mid;
      }
    }
    QVERIFY(plain.report.vertices <= r.report.vertices);
    QVERIFY2(
        r.report.fidelity.psnr_db > plain.report.fidelity.psnr_db + 1.0,
        (std::to_string(r.report.fidelity.psnr_db) + " vs " + std::to_string(plain.report.fidelity.psnr_db)).c_str());
    // The same output twice.
    const ImageMeshResult again = mesh_image(img, q);
    QCOMPARE(again.mesh.points, r.mesh.points);
    QCOMPARE(again.mesh.cells, r.mesh.cells);
    // A PSNR target under the bound: reached, the bound kept, without many more vertices than the
    // budget that gave that PSNR.
    ImageMeshParams t = target(r.report.fidelity.psnr_db);
    t.remesh.min_angle = 20;
    const ImageMeshResult rt = mesh_image(img, t);
    QVERIFY(rt.report.fidelity.psnr_db >= t.psnr_db);
    QVERIFY(rt.report.min_angle >= 20.0 - 1e-9);
    QVERIFY2(rt.report.vertices <= 1.2 * 900, std::to_string(rt.report.vertices).c_str());
    // Fill mode with an ignored (transparent) part: its outline is a constraint of the engine's
    // input, and the flips keep it: every segment is still a chain of mesh edges.
    {
      Image disc = scene(90, 70);
      for (int row = 0; row < 70; ++row)
        for (int x = 0; x < 90; ++x)
          if (std::hypot(x - 30, row - 35) < 18) set_pixel(disc, x, row, {0, 0, 0, 0});
      ImageMeshParams f = budget(700);
      f.remesh.min_angle = 20;
      ImagePipeline pipeline(disc);
      const ImageMeshResult fr = pipeline.run(f);
      QVERIFY(fr.report.quality_insertion);
      QVERIFY(fr.report.engine.options.find("flips") != std::string::npos);
      const engines::MeshRequest request = remesh_request(disc, pipeline.domain(f.layers), pipeline.last_mask(), f);
      std::set<std::pair<Index, Index>> edges;
      for (std::size_t c = 0; c < fr.mesh.cell_count(); ++c)
        for (int k = 0; k < 3; ++k) {
          const Index a = fr.mesh.cells[3 * c + k], b = fr.mesh.cells[3 * c + (k + 1) % 3];
          edges.insert({std::min(a, b), std::max(a, b)});
        }
      const auto& pts = request.input.points;
      std::size_t interior_segments = 0;
      for (std::size_t s = 0; s + 1 < request.input.segments.size(); s += 2) {
        const double* a = &pts[2 * request.input.segments[s]];
        const double* b = &pts[2 * request.input.segments[s + 1]];
        // The mesh's vertices on the segment, in order along it; consecutive ones must be edges.
        std::vector<std::pair<double, Index>> along;
        const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
        for (std::size_t v = 0; v < fr.mesh.vertex_count(); ++v) {
          const double x = fr.mesh.points[2 * v], y = fr.mesh.points[2 * v + 1];
          const double cross = dx * (y - a[1]) - dy * (x - a[0]), along_t = dx * (x - a[0]) + dy * (y - a[1]);
          if (std::fabs(cross) <= 1e-9 * l2 && along_t >= -1e-9 * l2 && along_t <= l2 * (1 + 1e-9))
            along.push_back({along_t, static_cast<Index>(v)});
        }
        std::sort(along.begin(), along.end());
        QVERIFY(along.size() >= 2);
        for (std::size_t k = 0; k + 1 < along.size(); ++k)
          QVERIFY(edges.count(
              {std::min(along[k].second, along[k + 1].second), std::max(along[k].second, along[k + 1].second)}));
        const bool on_rectangle =
            (a[0] == b[0] && (a[0] == 0.5 || a[0] == 89.5)) || (a[1] == b[1] && (a[1] == 0.5 || a[1] == 69.5));
        if (!on_rectangle) ++interior_segments;
      }
      QVERIFY(interior_segments > 10);  // (the disc's outline)
    }
    // An image the bound reproduces exactly: the budget is not needed, and said so.
    ImageMeshParams g = budget(5000);
    g.remesh.min_angle = 20;
    const ImageMeshResult exact = mesh_image(gradient(60, 40), g);
    QVERIFY(std::isinf(exact.report.fidelity.psnr_db));
    QVERIFY(exact.report.vertices < 5000);
  }

  void vertex_positions_optimised_within_the_bounds() {
    // The polish under bounds (vertex positions, flips, colours again) changes no vertex count,
    // keeps every angle and area bound and the domain, and beats the engine's mesh of the same
    // chosen pixels (`flips` off) by a real amount.
    const Image img = scene(160, 120);
    ImageMeshParams q = budget(900);
    q.remesh.min_angle = 20;
    q.remesh.max_area = 40;
    const ImageMeshResult r = mesh_image(img, q);
    ImageMeshParams plain = q;
    plain.flips = false;
    const ImageMeshResult e = mesh_image(img, plain);
    QCOMPARE(r.report.vertices, e.report.vertices);
    QVERIFY(r.report.engine.options.find("vertex positions optimised") != std::string::npos);
    QVERIFY2(r.report.fidelity.psnr_db > e.report.fidelity.psnr_db + 0.5,
             (std::to_string(r.report.fidelity.psnr_db) + " vs " + std::to_string(e.report.fidelity.psnr_db)).c_str());
    const PixelDomain d = classify_pixels(img, q.layers);
    QVERIFY(std::abs(independent_psnr(img, d, r.mesh) - r.report.fidelity.psnr_db) < 1e-6);
    auto total_area = [](const Mesh& m, double* smallest_angle, double* largest_area) {
      double sum = 0.0;
      for (std::size_t c = 0; c < m.cell_count(); ++c) {
        const double* p[3];
        for (int k = 0; k < 3; ++k) p[k] = &m.points[2 * static_cast<std::size_t>(m.cells[3 * c + k])];
        const double area =
            0.5 * ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
        sum += area;
        *largest_area = std::max(*largest_area, area);
        double a[3];
        for (int k = 0; k < 3; ++k)
          a[k] = std::hypot(p[(k + 1) % 3][0] - p[(k + 2) % 3][0], p[(k + 1) % 3][1] - p[(k + 2) % 3][1]);
        for (int k = 0; k < 3; ++k) {  // the angle opposite side k, by the law of cosines
          const double b = a[(k + 1) % 3], c2 = a[(k + 2) % 3];
          *smallest_angle =
              std::min(*smallest_angle,
                       std::acos(std::clamp((b * b + c2 * c2 - a[k] * a[k]) / (2 * b * c2), -1.0, 1.0)) * 180.0 / M_PI);
        }
        if (!(area > 0)) *smallest_angle = -1;
      }
      return sum;
    };
    double angle_r = 180, area_r = 0, angle_e = 180, area_e = 0;
    const double domain_r = total_area(r.mesh, &angle_r, &area_r), domain_e = total_area(e.mesh, &angle_e, &area_e);
    QVERIFY2(angle_r >= 20.0 - 1e-9, std::to_string(angle_r).c_str());
    QVERIFY2(area_r <= 40.0 * (1 + 1e-12), std::to_string(area_r).c_str());
    QVERIFY(std::abs(domain_r - domain_e) <= 1e-9 * domain_e);
    // Vertices did move: some interior vertex of the result is at no position of the engine's mesh.
    std::set<std::pair<double, double>> before;
    for (std::size_t v = 0; v < e.mesh.vertex_count(); ++v)
      before.insert({e.mesh.points[2 * v], e.mesh.points[2 * v + 1]});
    std::size_t moved = 0;
    for (std::size_t v = 0; v < r.mesh.vertex_count(); ++v)
      moved += !before.count({r.mesh.points[2 * v], r.mesh.points[2 * v + 1]});
    QVERIFY2(moved > r.mesh.vertex_count() / 4, std::to_string(moved).c_str());
  }

  void shared_images_beat_the_greedy_anchor() {
    // The anchor (plain greedy insertion, sampled colours) at the threshold method's vertex
    // counts: at least 1 dB more on the opaque MRI slices, at least as much on the logo.
    struct Row {
      const char* file;
      std::size_t vertices;
      double anchor;
      double margin;
    };
    for (const Row row :
         {Row{"BrainT1Slice.png", 11652, 38.12, 1.0}, Row{"BrainProtonDensitySlice.png", 12714, 34.91, 1.0},
          Row{"tux_lewing_logo.png", 12739, 44.29, 0.0}}) {
      if (!test::have_shared_data()) QSKIP("../shared/data is absent");
      const std::string path = test::shared_file(std::string("images/") + row.file);
      const Image img = io::read_image(path);
      const ImageMeshResult r = mesh_image(img, budget(row.vertices));
      QCOMPARE(r.report.vertices, row.vertices);
      QVERIFY2(r.report.fidelity.psnr_db >= row.anchor + row.margin,
               (std::string(row.file) + ": " + std::to_string(r.report.fidelity.psnr_db)).c_str());
      // With a 20-degree minimum angle at no more vertices in all: at least the anchor's plain
      // PSNR (the goal; the logo reaches it with the polish, 45.39 against 44.29 dB).
      {
        ImageMeshParams q = budget(row.vertices);
        q.remesh.min_angle = 20;
        const ImageMeshResult a = mesh_image(img, q);
        QVERIFY(a.report.vertices <= row.vertices);
        QVERIFY(a.report.min_angle >= 20.0 - 1e-9);
        QVERIFY2(a.report.fidelity.psnr_db >= row.anchor,
                 (std::string(row.file) + ", 20 degrees: " + std::to_string(a.report.fidelity.psnr_db)).c_str());
      }
    }
  }
};

QTEST_APPLESS_MAIN(TestImageError)
#include "test_image_error.moc"
