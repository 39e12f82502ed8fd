// Image meshing (DOMAIN.md section 7) on generated images with known answers, and the shared
// real images end to end.
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <queue>
#include <random>

#include <QProcess>

#include "core/errors.h"
#include "core/geometry.h"
#include "core/image/image_mesher.h"
#include "core/image/raster.h"
#include "core/image/render.h"
#include "core/io/image_io.h"
#include "test_support.h"

using namespace amesh;
using namespace amesh::image;

namespace {

const Rgba kRed{200, 30, 30, 255}, kBlue{30, 30, 200, 255}, kWhite{255, 255, 255, 255}, kBlack{0, 0, 0, 255},
    kClear{0, 0, 0, 0};

Image two_colours(int w, int h, int split) {
  Image img = make_image(w, h, kRed);
  for (int r = 0; r < h; ++r)
    for (int x = split; x < w; ++x) set_pixel(img, x, r, kBlue);
  return img;
}

Image disc(int size, double radius, Rgba inside, Rgba outside) {
  Image img = make_image(size, size, outside);
  const double c = size / 2.0;
  for (int r = 0; r < size; ++r)
    for (int x = 0; x < size; ++x)
      if (std::hypot(x + 0.5 - c, r + 0.5 - c) <= radius) set_pixel(img, x, r, inside);
  return img;
}

bool same(const Image& img, int x0, int r0, int x1, int r1) { return img.at(x0, r0) == img.at(x1, r1); }

// The expected importance without ignored pixels: image border, or a raw-mesh neighbour (left,
// right, up, down, up-left, down-right) of another colour.
std::vector<std::uint8_t> expected_importance(const Image& img) {
  std::vector<std::uint8_t> out(img.pixel_count(), 0);
  const int nb[6][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}};
  for (int r = 0; r < img.height; ++r) {
    for (int x = 0; x < img.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(r * img.width + x);
      if (x == 0 || r == 0 || x == img.width - 1 || r == img.height - 1) {
        out[i] = 2;
        continue;
      }
      for (const auto& d : nb)
        if (!same(img, x, r, x + d[0], r + d[1])) out[i] = 1;
    }
  }
  return out;
}

double mesh_area(const Mesh& m) {
  double a = 0;
  for (std::size_t c = 0; c < m.cell_count(); ++c) a += cell_measure(m, c);
  return a;
}

// Number of 8-connected components of the non-zero pixels.
int components(const std::vector<std::uint8_t>& m, int w, int h) {
  std::vector<int> label(m.size(), 0);
  int count = 0;
  for (std::size_t s = 0; s < m.size(); ++s) {
    if (!m[s] || label[s]) continue;
    ++count;
    std::vector<std::size_t> stack{s};
    label[s] = count;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      const int x = static_cast<int>(i % static_cast<std::size_t>(w)),
                r = static_cast<int>(i / static_cast<std::size_t>(w));
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = r + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const std::size_t j = static_cast<std::size_t>(ny * w + nx);
          if (m[j] && !label[j]) {
            label[j] = count;
            stack.push_back(j);
          }
        }
    }
  }
  return count;
}

ImageMeshParams plain(double threshold = 4.0, int thin = 0) {
  ImageMeshParams p;
  p.threshold_percent = threshold;
  p.thinning_iterations = thin;
  return p;
}

void require_positive(const Mesh& m) {
  for (std::size_t c = 0; c < m.cell_count(); ++c)
    QVERIFY2(cell_measure(m, c) > 0, qPrintable("triangle " + QString::number(c) + " is not positively oriented"));
}

}  // namespace

class TestImage : public QObject {
  Q_OBJECT
 private slots:
  void scan_conversion_is_exact() {
    // Corners on the 1/256 pixel lattice (which the rasteriser snaps to): the spans must hold
    // exactly the pixel centres inside the closed triangle, decided here in integers.
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> coord(-3 * 256, 23 * 256);
    std::uniform_int_distribution<int> pick(0, 3);
    const int w = 20, h = 17;
    for (int t = 0; t < 400; ++t) {
      std::array<long long, 6> c{};
      for (long long& v : c) v = coord(rng);
      if (pick(rng) == 0) c[3] = c[1];                             // a horizontal edge
      if (pick(rng) == 0) c[4] = c[0];                             // a vertical edge
      if (t % 7 == 0) c[0] = 256 * 5 + 128, c[1] = 256 * 4 + 128;  // a corner on a pixel centre
      std::vector<int> covered(static_cast<std::size_t>(w * h), 0);
      amesh::image::rasterize_triangle({c[0] / 256.0, c[1] / 256.0}, {c[2] / 256.0, c[3] / 256.0},
                                       {c[4] / 256.0, c[5] / 256.0}, w, h,
                                       [&](int x, int row, double l0, double l1, double l2) {
                                         QVERIFY(l0 > -1e-9 && l1 > -1e-9 && l2 > -1e-9);
                                         ++covered[static_cast<std::size_t>(row * w + x)];
                                       });
      const long long area = (c[2] - c[0]) * (c[5] - c[1]) - (c[3] - c[1]) * (c[4] - c[0]);
      for (int row = 0; row < h; ++row) {
        for (int x = 0; x < w; ++x) {
          const long long px = 256LL * x + 128, py = 256LL * row + 128;
          auto edge = [&](int i, int j) {
            return (c[2 * j] - c[2 * i]) * (py - c[2 * i + 1]) - (c[2 * j + 1] - c[2 * i + 1]) * (px - c[2 * i]);
          };
          const long long e0 = edge(0, 1), e1 = edge(1, 2), e2 = edge(2, 0);
          const bool inside =
              area != 0 && (area > 0 ? (e0 >= 0 && e1 >= 0 && e2 >= 0) : (e0 <= 0 && e1 <= 0 && e2 <= 0));
          QVERIFY2(covered[static_cast<std::size_t>(row * w + x)] == (inside ? 1 : 0),
                   qPrintable(QString("triangle %1, pixel (%2, %3): covered %4, inside %5")
                                  .arg(t)
                                  .arg(x)
                                  .arg(row)
                                  .arg(covered[static_cast<std::size_t>(row * w + x)])
                                  .arg(inside)));
        }
      }
    }
  }

  void two_colour_split_marks_the_two_columns() {
    const Image img = two_colours(20, 10, 10);
    const PixelDomain d = classify_pixels(img, {});
    const auto m = important_vertices(d, 4.0);
    QCOMPARE(m, expected_importance(img));
    for (int r = 1; r < 9; ++r)
      for (int x = 1; x < 19; ++x) QCOMPARE(m[static_cast<std::size_t>(r * 20 + x)] != 0, x == 9 || x == 10);
  }

  void disc_marks_its_rim() {
    const Image img = disc(41, 13.3, kWhite, kBlack);
    const PixelDomain d = classify_pixels(img, {});
    QCOMPARE(important_vertices(d, 4.0), expected_importance(img));
  }

  void gradient_below_and_above_the_threshold() {
    // Steps of 10 stay below 4 % (10.24); steps of 11 exceed it everywhere.
    for (const int step : {10, 11}) {
      Image img = make_image(24, 8);
      for (int r = 0; r < 8; ++r)
        for (int x = 0; x < 24; ++x) set_pixel(img, x, r, {static_cast<float>(step * x), 0, 0, 255});
      const auto m = important_vertices(classify_pixels(img, {}), 4.0);
      std::size_t interior = 0;
      for (int r = 1; r < 7; ++r)
        for (int x = 1; x < 23; ++x) interior += m[static_cast<std::size_t>(r * 24 + x)] != 0;
      QCOMPARE(interior, step == 10 ? std::size_t{0} : std::size_t{6 * 22});
    }
  }

  void checkerboard_is_all_important() {
    Image img = make_image(16, 12);
    for (int r = 0; r < 12; ++r)
      for (int x = 0; x < 16; ++x) set_pixel(img, x, r, (x + r) % 2 ? kWhite : kBlack);
    const auto m = important_vertices(classify_pixels(img, {}), 50.0);
    QCOMPARE(count_important(m), img.pixel_count());
  }

  void one_pixel_line_survives_thinning() {
    Image img = make_image(30, 20, kWhite);
    for (int r = 0; r < 20; ++r) set_pixel(img, 15, r, kBlack);
    const PixelDomain d = classify_pixels(img, {});
    auto m = important_vertices(d, 4.0);
    for (int r = 1; r < 19; ++r)
      for (int x = 1; x < 29; ++x) QCOMPARE(m[static_cast<std::size_t>(r * 30 + x)] != 0, x >= 14 && x <= 16);
    thin(m, 30, 20, 10);
    // A single line remains on every interior row, and the important set stays connected.
    for (int r = 1; r < 19; ++r) {
      int in_row = 0;
      for (int x = 1; x < 29; ++x) in_row += m[static_cast<std::size_t>(r * 30 + x)] != 0;
      QCOMPARE(in_row, 1);
    }
    QCOMPARE(components(m, 30, 20), 1);
  }

  void nine_wide_band_becomes_a_line_in_four_iterations() {
    const int w = 40, h = 30;
    std::vector<std::uint8_t> m(static_cast<std::size_t>(w * h), 0);
    for (int r = 0; r < h; ++r)
      for (int x = 0; x < w; ++x) {
        const bool border = x == 0 || r == 0 || x == w - 1 || r == h - 1;
        m[static_cast<std::size_t>(r * w + x)] = border ? 2 : (x >= 10 && x <= 18 ? 1 : 0);
      }
    auto three = m;
    thin(three, w, h, 3);
    thin(m, w, h, 4);
    for (int r = 4; r < h - 4; ++r) {
      int width3 = 0;
      std::vector<int> left;
      for (int x = 1; x < w - 1; ++x) {
        width3 += three[static_cast<std::size_t>(r * w + x)] != 0;
        if (m[static_cast<std::size_t>(r * w + x)]) left.push_back(x);
      }
      QCOMPARE(width3, 3);
      QCOMPARE(left.size(), std::size_t{1});
      QCOMPARE(left[0], 14);  // the middle of the band
    }
    QCOMPARE(components(m, w, h), 1);
  }

  void thinning_never_breaks_connectivity() {
    // Random blobs: thinning keeps the number of 8-connected components of the important set.
    std::mt19937 rng(7);
    for (int trial = 0; trial < 20; ++trial) {
      const int w = 48, h = 40;
      std::vector<std::uint8_t> m(static_cast<std::size_t>(w * h), 0);
      for (int b = 0; b < 6; ++b) {
        const int cx = 4 + static_cast<int>(rng() % 40), cy = 4 + static_cast<int>(rng() % 32),
                  rad = 1 + static_cast<int>(rng() % 6);
        for (int r = 1; r < h - 1; ++r)
          for (int x = 1; x < w - 1; ++x)
            if ((x - cx) * (x - cx) + (r - cy) * (r - cy) <= rad * rad) m[static_cast<std::size_t>(r * w + x)] = 1;
      }
      const int before = components(m, w, h);
      auto t = m;
      thin(t, w, h, 20);
      QCOMPARE(components(t, w, h), before);
      // Only removes, and never touches a pixel that was not important.
      for (std::size_t i = 0; i < m.size(); ++i) QVERIFY(t[i] <= m[i]);
      // A 2x2 square survives as something.
      std::vector<std::uint8_t> square(static_cast<std::size_t>(w * h), 0);
      for (int r = 10; r < 12; ++r)
        for (int x = 10; x < 12; ++x) square[static_cast<std::size_t>(r * w + x)] = 1;
      thin(square, w, h, 5);
      QVERIFY(count_important(square) >= 1);
    }
  }

  // Issue 12: images one pixel wide or high crashed the cgal2d engine; now a clear error.
  void one_pixel_images_are_refused_with_the_reason() {
    for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {2, 1}, {1, 2}, {1, 40}}) {
      for (const Rgba colour : {Rgba{128, 128, 128, 255}, Rgba{10, 20, 30, 128}}) {
        Image img = make_image(w, h, colour);
        img.source = "thin.png";
        for (FillMode mode : {FillMode::Fill, FillMode::Holes}) {
          ImageMeshParams p = plain();
          p.remesh.mode = mode;
          try {
            mesh_image(img, p);
            QFAIL("a one-pixel image was meshed");
          } catch (const InvalidArgumentError& e) {
            QVERIFY2(std::string(e.what()).find("thin.png") != std::string::npos, e.what());
          }
        }
      }
    }
  }

  void entirely_ignored_image_is_an_error() {
    const Image img = make_image(10, 10, kClear);
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, mesh_image(img, plain()));
    ImageMeshParams p = plain();
    p.layers.ignore.push_back(parse_ignore_layer("#C81E1E~1%"));
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, mesh_image(make_image(8, 8, kRed), p));
  }

  void ignore_layers_and_auto_background() {
    const Image img = disc(30, 9.0, kRed, kWhite);
    ImageMeshParams p = plain();
    p.layers.auto_background = true;
    const PixelDomain d = classify_pixels(img, p.layers);
    QVERIFY(d.background.has_value());
    QCOMPARE((*d.background)[0], 255.0f);
    std::size_t red = 0;
    for (int r = 0; r < 30; ++r)
      for (int x = 0; x < 30; ++x) red += img.at(x, r) == kRed;
    QCOMPARE(d.kept_count, red);
    // Not uniform: no automatic background.
    Image mixed = img;
    set_pixel(mixed, 0, 5, kBlue);
    QVERIFY(!classify_pixels(mixed, p.layers).background.has_value());
    // Parsing.
    const IgnoreLayer l = parse_ignore_layer("#FF8000~2.5%");
    QCOMPARE(l.colour[1], 128.0f);
    QVERIFY(!l.has_alpha);
    QCOMPARE(l.tolerance_percent, 2.5);
    QVERIFY(parse_ignore_layer("#00000000").has_alpha);
    for (const char* bad : {"red", "#12345", "#GG0000", "#FF0000~", "#FF0000~abc", "#FF0000~150%"})
      QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, parse_ignore_layer(bad));
  }

  void holes_mode_covers_exactly_the_kept_area() {
    // A red ring on a transparent background: the mesh covers the complete 2x2 blocks of kept
    // pixels and nothing else; fill mode covers the whole rectangle of pixel centres.
    Image img = make_image(40, 36, kClear);
    for (int r = 0; r < 36; ++r)
      for (int x = 0; x < 40; ++x) {
        const double d = std::hypot(x + 0.5 - 20, r + 0.5 - 18);
        if (d <= 15 && d >= 6) set_pixel(img, x, r, x < 20 ? kRed : kBlue);
      }
    ImageMeshParams p = plain(4.0, 2);
    p.remesh.mode = FillMode::Holes;
    const PixelDomain d = classify_pixels(img, p.layers);
    const ImageMeshResult holes = mesh_image(img, p);
    require_positive(holes.mesh);
    // One seed, in the ring's middle: the transparent outside is open to the border and needs none
    // (a seed there was reported as "lies outside the domain: it removes nothing").
    QCOMPARE(remesh_request(img, d, important_vertices(d, 4.0), p).input.holes.size(), std::size_t{2});
    QCOMPARE(holes.report.warnings.size(), std::size_t{0});
    QCOMPARE(mesh_area(holes.mesh), static_cast<double>(d.raw_triangles) / 2.0);
    for (std::size_t c = 0; c < holes.mesh.cell_count(); ++c) {
      double cx = 0, cy = 0;
      for (int k = 0; k < 3; ++k) {
        cx +=
            holes.mesh.points[2 * static_cast<std::size_t>(holes.mesh.cells[3 * c + static_cast<std::size_t>(k)])] / 3;
        cy +=
            holes.mesh.points[2 * static_cast<std::size_t>(holes.mesh.cells[3 * c + static_cast<std::size_t>(k)]) + 1] /
            3;
      }
      const int bx = static_cast<int>(std::floor(cx - 0.5)), row = static_cast<int>(std::floor(36 - cy - 0.5));
      QVERIFY(d.blocks[d.block_index(bx, row)]);
    }
    p.remesh.mode = FillMode::Fill;
    const ImageMeshResult fill = mesh_image(img, p);
    require_positive(fill.mesh);
    QCOMPARE(mesh_area(fill.mesh), 39.0 * 35.0);
    QVERIFY(fill.report.fidelity.uncovered_pixels == 0);
    // Colours: the pixel-centre vertices carry their pixel's colour exactly.
    const Attribute* colour = fill.mesh.find_vertex_attribute("color");
    QVERIFY(colour && colour->components == 4);
    for (std::size_t v = 0; v < fill.mesh.vertex_count(); ++v) {
      const int x = static_cast<int>(fill.mesh.points[2 * v]),
                row = 36 - 1 - static_cast<int>(fill.mesh.points[2 * v + 1]);
      const Rgba c = img.at(x, row);
      for (int k = 0; k < 4; ++k)
        QCOMPARE(colour->values[4 * v + static_cast<std::size_t>(k)],
                 static_cast<double>(c[static_cast<std::size_t>(k)]));
    }
    QVERIFY(fill.mesh.find_cell_attribute("color"));
    // Issue 27: the triangles filling the ignored areas are flagged (exactly those outside the
    // complete blocks: their area is the rectangle's minus the holes mesh's), and pictures leave
    // them background instead of smearing the ring's colours to the corners.
    const Attribute* ignored = fill.mesh.find_cell_attribute(kIgnoredAttribute);
    QVERIFY(ignored && ignored->components == 1 && ignored->values.size() == fill.mesh.cell_count());
    double kept_area = 0;
    std::size_t flagged = 0;
    for (std::size_t c = 0; c < fill.mesh.cell_count(); ++c) {
      if (ignored->values[c] != 0) {
        ++flagged;
        continue;
      }
      const Index* v = fill.mesh.cells.data() + 3 * c;
      const double* a = fill.mesh.points.data() + 2 * static_cast<std::size_t>(v[0]);
      const double* b = fill.mesh.points.data() + 2 * static_cast<std::size_t>(v[1]);
      const double* e = fill.mesh.points.data() + 2 * static_cast<std::size_t>(v[2]);
      kept_area += 0.5 * std::fabs((b[0] - a[0]) * (e[1] - a[1]) - (e[0] - a[0]) * (b[1] - a[1]));
    }
    QCOMPARE(kept_area, static_cast<double>(d.raw_triangles) / 2.0);
    QCOMPARE(fill.report.ignored_triangles, flagged);
    QVERIFY(flagged > 0);
    QVERIFY(!holes.mesh.find_cell_attribute(kIgnoredAttribute));
    RenderOptions o;
    o.size = 400;  // about 10 picture pixels per image pixel
    const Image pic = render_mesh(fill.mesh, o);
    for (const auto& [x, row] : {std::pair{20, 18}, std::pair{2, 2}, std::pair{37, 33}, std::pair{20, 34}})
      QCOMPARE(pic.at(10 * x + 5, 10 * row + 5), kWhite);  // the centre and the corners: ignored
    QCOMPARE(pic.at(10 * 8 + 5, 10 * 18 + 5), kRed);       // on the ring
  }

  void flat_image_is_two_triangles_and_exact() {
    const ImageMeshResult r = mesh_image(make_image(50, 30, kBlue), plain());
    QCOMPARE(r.mesh.vertex_count(), std::size_t{4});
    QCOMPARE(r.mesh.cell_count(), std::size_t{2});
    QVERIFY(r.report.fidelity.psnr_db > 100.0);  // exact up to rounding of the interpolation
    QCOMPARE(r.report.fidelity.compared_pixels, std::size_t{1500});
  }

  void classes_become_regions() {
    ImageMeshParams p = plain();
    p.remesh.classes = 2;
    const ImageMeshResult r = mesh_image(two_colours(30, 20, 15), p);
    QVERIFY(r.mesh.has_regions());
    // The red half is darker (class 1) than the blue half?  Luminance: red 0.2126*200+.. = 69.8,
    // blue 41.6: blue is class 1.
    const Attribute* colour = r.mesh.find_cell_attribute("color");
    for (std::size_t c = 0; c < r.mesh.cell_count(); ++c) {
      const double red = colour->values[4 * c], blue = colour->values[4 * c + 2];
      if (red > 190 && blue < 40) QCOMPARE(r.mesh.regions[c], Index{2});
      if (blue > 190 && red < 40) QCOMPARE(r.mesh.regions[c], Index{1});
    }
  }

  void identical_when_run_twice_and_cache_reuses_stages() {
    const Image img = disc(64, 20, kRed, kWhite);
    ImageMeshParams p;
    p.remesh.min_angle = 20;
    const ImageMeshResult a = mesh_image(img, p), b = mesh_image(img, p);
    QCOMPARE(a.mesh.points, b.mesh.points);
    QCOMPARE(a.mesh.cells, b.mesh.cells);
    QVERIFY(a.report.min_angle >= 20.0 - 1e-9);
    require_positive(a.mesh);
    ImagePipeline pipeline(img);
    pipeline.run(p);
    p.threshold_percent = 8;
    const ImageMeshResult c = pipeline.run(p);
    QCOMPARE(c.report.times.classify, 0.0);  // the pixel classification was reused
    QVERIFY(c.report.times.importance > 0.0);
  }

  void sixteen_bit_equals_eight_bit() {
    test::TempDir dir;
    const int w = 37, h = 29;
    std::vector<std::uint8_t> p8;
    std::vector<std::uint16_t> p16;
    for (int r = 0; r < h; ++r)
      for (int x = 0; x < w; ++x) {
        const int v = std::hypot(x - 18, r - 14) < 9 ? 40 + 5 * x : 250 - 3 * r;
        for (int c = 0; c < 3; ++c) {
          p8.push_back(static_cast<std::uint8_t>((v + 60 * c) % 256));
          p16.push_back(static_cast<std::uint16_t>(257 * ((v + 60 * c) % 256)));
        }
      }
    io::write_image(dir.file("a8.png"), w, h, 3, p8);
    io::write_image(dir.file("a16.png"), w, h, 3, p16);
    const Image i8 = io::read_image(dir.file("a8.png")), i16 = io::read_image(dir.file("a16.png"));
    QCOMPARE(i16.source_bits, 16);
    QCOMPARE(i8.source_bits, 8);
    const ImageMeshResult a = mesh_image(i8, plain(6.0, 2)), b = mesh_image(i16, plain(6.0, 2));
    QCOMPARE(a.mesh.points, b.mesh.points);
    QCOMPARE(a.mesh.cells, b.mesh.cells);
  }

  void bad_input_gives_clear_errors() {
    test::TempDir dir;
    {
      std::ofstream f(dir.file("corrupt.png"), std::ios::binary);
      f << "\x89PNG\r\n\x1a\n" << std::string(40, 'x');
    }
    try {
      io::read_image(dir.file("corrupt.png"));
      QFAIL("corrupt PNG accepted");
    } catch (const ParseError& e) {
      QVERIFY(std::string(e.what()).find("corrupt.png") != std::string::npos);
    }
    QVERIFY_THROWS_EXCEPTION(FileError, io::read_image(dir.file("missing.png")));
    Image empty;
    empty.source = "empty";
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, classify_pixels(empty, {}));
    const PixelDomain d = classify_pixels(make_image(4, 4), {});
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, important_vertices(d, -1));
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, important_vertices(d, 150));
    ImageMeshParams p = plain();
    p.remesh.engine = "tetgen";
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, mesh_image(disc(20, 5, kRed, kWhite), p));
  }

  // Issue 28.5: a small PNG declaring a huge image (or a valid huge one) is refused from its
  // header, before any pixel is stored; a size bound asking for more triangles than the cell
  // budget is refused before any stage runs; a truncated PNG's decoder lines do not reach the
  // terminal (the message says it once).
  void images_beyond_the_budgets_are_refused_up_front() {
    test::TempDir dir;
    const std::string small = dir.file("small.png"), huge = dir.file("huge.png");
    io::write_image(small, make_image(16, 16));
    std::string bytes = test::file_bytes(small);
    // IHDR: length (4), "IHDR" (4), width, height (4 each, big-endian), ..., CRC over type and data.
    QCOMPARE(bytes.substr(12, 4), std::string("IHDR"));
    auto put32 = [&](std::size_t at, std::uint32_t v) {
      for (int k = 0; k < 4; ++k) bytes[at + static_cast<std::size_t>(k)] = static_cast<char>(v >> (24 - 8 * k));
    };
    put32(16, 30000);
    put32(20, 30000);
    std::uint32_t crc = 0xffffffffu;
    for (std::size_t i = 12; i < 12 + 4 + 13; ++i) {
      crc ^= static_cast<std::uint8_t>(bytes[i]);
      for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    put32(29, ~crc);
    std::ofstream(huge, std::ios::binary) << bytes;
    try {
      io::read_image(huge);
      QFAIL("a 900-megapixel image was decoded");
    } catch (const ParseError& e) {
      QVERIFY2(QString(e.what()).contains("900 megapixels") && QString(e.what()).contains("at most 250"), e.what());
    }
    ImageMeshParams p = plain();
    p.remesh.max_area = 1e-6;  // 1e8 triangles over 100 pixels
    try {
      mesh_image(make_image(10, 10), p);
      QFAIL("a size bound over the cell budget was meshed");
    } catch (const InvalidArgumentError& e) {
      QVERIFY2(QString(e.what()).contains("cell budget of 50000000"), e.what());
    }
    const std::string cut = dir.file("cut.png");
    io::write_image(dir.file("whole.png"), disc(400, 150, kRed, kWhite));
    {
      std::ifstream in(dir.file("whole.png"), std::ios::binary);
      std::string whole((std::istreambuf_iterator<char>(in)), {});
      std::ofstream(cut, std::ios::binary) << whole.substr(0, whole.size() / 2);
    }
    QProcess cli;
    cli.start(AMESH_BINARY, {"image", QString::fromStdString(cut), "-o", QString::fromStdString(dir.file("c.vtu"))});
    QVERIFY(cli.waitForFinished(60000));
    QCOMPARE(cli.exitCode(), 2);
    const QString err = QString::fromUtf8(cli.readAllStandardError()).trimmed();
    QVERIFY2(!err.contains("libpng") && !err.contains('\n') && err.contains("cut.png"), qPrintable(err));
  }

  void render_draws_the_colours() {
    const ImageMeshResult r = mesh_image(two_colours(40, 20, 20), plain());
    RenderOptions o;
    o.size = 200;
    const Image pic = render_mesh(r.mesh, o);
    QCOMPARE(pic.width, 200);
    QCOMPARE(pic.height, 98);  // 19 * 200 / 39, rounded up
    QCOMPARE(pic.at(20, 50), kRed);
    QCOMPARE(pic.at(180, 50), kBlue);
    QVERIFY_THROWS_EXCEPTION(InvalidArgumentError, render_mesh(test::regular_tetrahedron()));
    // Regions 10 and 20 in two colours, the studio's (the k-th id present gets colour k); they
    // were one colour while the palette was indexed by the id itself.
    Mesh two = r.mesh;
    two.regions.assign(two.cell_count(), 10);
    for (std::size_t c = 0; c < two.cell_count(); ++c)
      if (cell_barycentre(two, c)[0] > 20) two.regions[c] = 20;
    o.colouring = Colouring::Region;
    const Image regions = render_mesh(two, o);
    QCOMPARE(regions.at(20, 50), region_palette(0));
    QCOMPARE(regions.at(180, 50), region_palette(1));
  }

  void real_images_end_to_end() {
    AMESH_REQUIRE_SHARED_DATA();
    for (const char* name :
         {"tux_lewing_logo.gif", "tux_lewing_logo.png", "tux-large_garrett_cc0.png", "BrainProtonDensitySlice.png",
          "BrainT1Slice.png", "logo_debian_nuskool_openclipart.png"}) {
      const Image img = io::read_image(test::shared_file(std::string("images/") + name));
      ImagePipeline pipeline(img);
      std::size_t previous = std::numeric_limits<std::size_t>::max();
      for (const double t : {4.0, 6.0, 8.0, 10.0}) {
        ImageMeshParams p;
        p.threshold_percent = t;
        p.remesh.mode = FillMode::Holes;
        const ImageMeshResult r = pipeline.run(p);
        QVERIFY2(r.mesh.vertex_count() <= previous, name);
        previous = r.mesh.vertex_count();
        QVERIFY(r.mesh.vertex_count() < img.pixel_count() * 3 / 4);
        QVERIFY2(r.report.fidelity.psnr_db > 12.0, name);
        QCOMPARE(r.report.steiner_points, std::size_t{0});
        require_positive(r.mesh);
      }
    }
  }

  // Issue 12.9: 8-bit files are decoded into the byte store (4 bytes per pixel, not 16), and every
  // stage gives on it exactly what it gives on the same pixels as floats: the same important
  // vertices, mesh, colours and fidelity, in fill and holes mode, with ignored layers and the
  // automatic background.
  void byte_store_equals_float_store() {
    AMESH_REQUIRE_SHARED_DATA();
    for (const char* name : {"tux_lewing_logo.png", "BrainT1Slice.png", "logo_debian_nuskool_openclipart.png"}) {
      const Image bytes = io::read_image(test::shared_file(std::string("images/") + name));
      QVERIFY2(bytes.eight_bit() && bytes.rgba.empty() && bytes.rgba8.size() == 4 * bytes.pixel_count(), name);
      const Image floats = as_float(bytes);
      QVERIFY(!floats.eight_bit() && floats.consistent());
      for (const FillMode mode : {FillMode::Fill, FillMode::Holes}) {
        ImageMeshParams p;
        p.threshold_percent = 5.0;
        p.remesh.mode = mode;
        p.layers.auto_background = true;
        p.layers.ignore.push_back(parse_ignore_layer("#000000~3%"));
        const PixelDomain da = classify_pixels(bytes, p.layers), db = classify_pixels(floats, p.layers);
        QVERIFY2(da.contrast8.size() == da.kept.size() && da.contrast.empty(), name);  // one byte per pixel
        for (std::size_t i = 0; i < da.kept.size(); ++i) {
          if (da.contrast_at(i) != db.contrast_at(i))
            QFAIL(qPrintable(QString("%1: contrast of pixel %2 differs").arg(name).arg(i)));
        }
        QVERIFY(std::equal(da.kept.begin(), da.kept.end(), db.kept.begin(), db.kept.end()));
        const ImageMeshResult a = mesh_image(bytes, p), b = mesh_image(floats, p);
        QCOMPARE(a.mesh.points, b.mesh.points);
        QCOMPARE(a.mesh.cells, b.mesh.cells);
        QCOMPARE(a.mesh.find_vertex_attribute("color")->values, b.mesh.find_vertex_attribute("color")->values);
        QCOMPARE(a.mesh.find_cell_attribute("color")->values, b.mesh.find_cell_attribute("color")->values);
        QCOMPARE(a.report.fidelity.psnr_db, b.report.fidelity.psnr_db);
      }
    }
  }
};

QTEST_APPLESS_MAIN(TestImage)
#include "test_image.moc"
