// Stages 6-8: the engine, the vertex and triangle colours, the fidelity and the colour classes.
#include "core/numbers.h"
#include "core/image/image_mesher.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>

#include "core/errors.h"
#include "core/image/stage_support.h"
#include "core/parallel.h"

namespace amesh::image {
namespace {

using namespace detail;

// Deterministic k-means of colours (weighted), initialised by farthest-point selection from the
// weighted mean. Returns one class per item, classes numbered 1..k by increasing luminance.
std::vector<Index> colour_classes(const std::vector<std::array<double, 3>>& colours, const std::vector<double>& weights,
                                  int k) {
  const std::size_t n = colours.size();
  std::vector<Index> label(n, 1);
  if (n == 0 || k <= 1) return label;
  auto dist2 = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
  };
  std::array<double, 3> mean{};
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c)
      mean[static_cast<std::size_t>(c)] += weights[i] * colours[i][static_cast<std::size_t>(c)];
    total += weights[i];
  }
  if (total > 0)
    for (auto& v : mean) v /= total;
  std::vector<std::array<double, 3>> centres;
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  std::array<double, 3> next = mean;
  for (int c = 0; c < k; ++c) {
    centres.push_back(next);
    double best = -1;
    for (std::size_t i = 0; i < n; ++i) {
      nearest[i] = std::min(nearest[i], dist2(colours[i], centres.back()));
      if (nearest[i] > best) {
        best = nearest[i];
        next = colours[i];
      }
    }
    if (best <= 0) break;  // fewer distinct colours than classes
  }
  const std::size_t kk = centres.size();
  std::vector<std::size_t> assign(n, 0);
  for (int iteration = 0; iteration < 50; ++iteration) {
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t best = 0;
      double bd = dist2(colours[i], centres[0]);
      for (std::size_t c = 1; c < kk; ++c) {
        const double d = dist2(colours[i], centres[c]);
        if (d < bd) {
          bd = d;
          best = c;
        }
      }
      if (best != assign[i] || iteration == 0) changed = changed || best != assign[i];
      assign[i] = best;
    }
    std::vector<std::array<double, 3>> sum(kk, {0, 0, 0});
    std::vector<double> weight(kk, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c)
        sum[assign[i]][static_cast<std::size_t>(c)] += weights[i] * colours[i][static_cast<std::size_t>(c)];
      weight[assign[i]] += weights[i];
    }
    for (std::size_t c = 0; c < kk; ++c)
      if (weight[c] > 0)
        for (int j = 0; j < 3; ++j)
          centres[c][static_cast<std::size_t>(j)] = sum[c][static_cast<std::size_t>(j)] / weight[c];
    if (!changed && iteration > 0) break;
  }
  std::vector<std::size_t> order(kk);
  for (std::size_t c = 0; c < kk; ++c) order[c] = c;
  auto luminance = [](const std::array<double, 3>& c) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return luminance(centres[a]) < luminance(centres[b]); });
  std::vector<Index> rank(kk);
  for (std::size_t r = 0; r < kk; ++r) rank[order[r]] = static_cast<Index>(r + 1);
  for (std::size_t i = 0; i < n; ++i) label[i] = rank[assign[i]];
  return label;
}

}  // namespace

namespace {

enum class Pending : std::uint8_t { no, yes };  // kept pixels still to compare (not a char type: no aliasing)

}  // namespace

void check_size_bound(const Image& image, const RemeshOptions& opt) {
  if (!(opt.max_area > 0)) return;
  const double estimate = static_cast<double>(image.pixel_count()) / opt.max_area;
  const auto budget = static_cast<double>(engines::MeshRequest::kDefaultMaxCells);
  if (estimate > budget)
    throw InvalidArgumentError(image.source + ": the size bound " + number_text(opt.max_area) +
                               " square pixels asks for about " + number_text(std::round(estimate / 1e4) * 1e4) +
                               " triangles over the " + std::to_string(image.width) + " x " +
                               std::to_string(image.height) + " image, more than the cell budget of " +
                               number_text(budget) + " (choose a larger size bound)");
}

namespace {

void check_remesh_inputs(const Image& image, const PixelDomain& d, const std::vector<std::uint8_t>& important,
                         const RemeshOptions& opt) {
  if (image.width < 2 || image.height < 2) {
    throw InvalidArgumentError(image.source + ": the image is " + std::to_string(image.width) + " x " +
                               std::to_string(image.height) +
                               " pixels; a mesh over its pixel centres needs at least 2 x 2 pixels");
  }
  if (!(opt.min_angle >= 0) || !(opt.max_area >= 0))
    throw InvalidArgumentError("minimum angle and maximum area must be >= 0");
  if (opt.classes < 0 || opt.classes > 256) throw InvalidArgumentError("colour classes must lie in 0..256");
  check_size_bound(image, opt);
  if (important.size() != d.kept.size()) throw InvalidArgumentError("importance mask does not match the image");
  if (d.width != image.width || d.height != image.height)
    throw InvalidArgumentError("pixel domain does not match the image");
  if (d.kept_count == 0)
    throw InvalidArgumentError(image.source + ": every pixel is ignored: there is nothing to mesh");
  if (opt.mode == FillMode::Holes && d.raw_triangles == 0)
    throw InvalidArgumentError(image.source +
                               ": no 2x2 block of kept pixels: the non-ignored area is empty (try mode fill)");
}

// What the report knows before the engine runs.
ImageMeshReport report_header(const Image& image, const PixelDomain& d, const std::vector<std::uint8_t>& important,
                              const ImageMeshParams& params) {
  ImageMeshReport rep;
  rep.width = image.width;
  rep.height = image.height;
  rep.pixels = image.pixel_count();
  rep.kept_pixels = d.kept_count;
  rep.raw_triangles = d.raw_triangles;
  rep.boundary_vertices = d.boundary_count;
  rep.important_after = count_important(important);
  rep.background = d.background;
  rep.strategy = params.strategy;
  const VertexColours c = params.remesh.colours;
  const bool fitted = c == VertexColours::Fitted || (c == VertexColours::Auto && params.strategy == Strategy::Error);
  rep.colours = fitted ? VertexColours::Fitted : VertexColours::Sampled;
  return rep;
}

struct Engined {
  Mesh mesh;
  std::vector<double> input;         // the engine's input points
  std::vector<double> input_colour;  // their colours, 4 per point
  std::vector<Pending> todo;         // per pixel
};

// Stage 6: the engine input and the engine. While the engine runs (on this thread), a second
// thread samples the colours of the input points and marks the kept pixels still to compare;
// neither depends on the triangles.
Engined run_engine(const Image& image, const PixelDomain& d, const std::vector<std::uint8_t>& important,
                   const ImageMeshParams& params, const engines::CancelFlag* cancel, Progress* progress,
                   ImageMeshReport& rep) {
  const RemeshOptions& opt = params.remesh;
  progress_stage(progress, "building the engine input");
  const auto start = Clock::now();
  engines::MeshRequest request = remesh_request(image, d, important, params);
  rep.input_points = request.input.point_count();
  rep.constraints = request.input.segments.size() / 2;
  const double prepare = seconds_since(start);
  auto engine = engines::make_engine(opt.engine);
  if (engine->capabilities().dimension != 2)
    throw InvalidArgumentError("engine '" + opt.engine + "' does not mesh 2D input");
  Engined out;
  const std::vector<double>& input = request.input.points;
  out.input_colour.resize(2 * input.size());
  out.todo.resize(d.kept.size());
  {
    std::thread helper([&] {
      for (std::size_t v = 0; 2 * v < input.size(); ++v) {
        const Rgba c = sample(image, input[2 * v], input[2 * v + 1]);
        std::copy(c.begin(), c.end(), out.input_colour.begin() + static_cast<std::ptrdiff_t>(4 * v));
      }
      for (std::size_t i = 0; i < out.todo.size(); ++i) out.todo[i] = d.kept[i] ? Pending::yes : Pending::no;
    });
    struct Join {
      std::thread& t;
      ~Join() { t.join(); }
    } join{helper};
    progress_set(progress, 0.05);
    if (progress) progress->stage_of_unknown_length("triangulating with " + opt.engine);
    engines::MeshResult meshed = engine->mesh(request, cancel);
    rep.engine = meshed.report;
    rep.warnings = meshed.report.warnings;
    out.mesh = std::move(meshed.mesh);
  }
  out.input = std::move(request.input.points);
  rep.times.remesh = prepare + rep.engine.seconds;
  return out;
}

// Vertices sample the image (exact at pixel centres). The engine puts the input points it uses
// first, in input order: they are matched by position (a colour depends on the position only),
// the rest (Steiner points) sampled.
std::vector<double> sampled_vertex_colours(const Image& image, const Mesh& mesh, const Engined& e) {
  const std::size_t nv = mesh.vertex_count();
  std::vector<double> colours(4 * nv);
  std::size_t next = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    const double x = mesh.points[2 * v], y = mesh.points[2 * v + 1];
    while (2 * next < e.input.size() && !(e.input[2 * next] == x && e.input[2 * next + 1] == y)) ++next;
    double* out = colours.data() + 4 * v;
    if (2 * next < e.input.size()) {
      std::copy_n(e.input_colour.begin() + static_cast<std::ptrdiff_t>(4 * next), 4, out);
      ++next;
    } else {
      const Rgba c = sample(image, x, y);
      std::copy(c.begin(), c.end(), out);
    }
  }
  return colours;
}

// The triangles sorted into bands of rows small enough that a band's pixels stay in cache while its
// triangles are drawn; a triangle in several bands is listed in each.
struct Bands {
  static constexpr int kRows = 64;
  int count = 0;
  std::vector<std::pair<int, int>> extent;  // per triangle: the rows whose centres it may cover (clamped)
  std::vector<std::size_t> start;           // CSR: the band's triangles are triangles[start[b] .. start[b + 1])
  std::vector<std::uint32_t> triangles;
  double largest_cos = -1.0;  // of the triangles' smallest angles, for the report
};

Bands triangle_bands(const Mesh& mesh, int h) {
  const std::size_t nt = mesh.cell_count();
  Bands b;
  b.count = (h + Bands::kRows - 1) / Bands::kRows;
  b.extent.resize(nt);
  std::mutex chunk_mutex;
  parallel_for_chunks(
      nt,
      [&](std::size_t first, std::size_t last) {
        double most = -1.0;
        for (std::size_t c = first; c < last; ++c) {
          const Index* v = mesh.cells.data() + 3 * c;
          const double* p[3] = {mesh.points.data() + 2 * static_cast<std::size_t>(v[0]),
                                mesh.points.data() + 2 * static_cast<std::size_t>(v[1]),
                                mesh.points.data() + 2 * static_cast<std::size_t>(v[2])};
          // Raster rows run downwards: y_raster = h - y.
          const double ylo = h - std::max({p[0][1], p[1][1], p[2][1]}), yhi = h - std::min({p[0][1], p[1][1], p[2][1]});
          b.extent[c] = {std::clamp(static_cast<int>(std::ceil(ylo - 0.5)) - 1, 0, h - 1),
                         std::clamp(static_cast<int>(std::floor(yhi - 0.5)) + 1, 0, h - 1)};
          // The cosine of the smallest angle, the one opposite the shortest edge.
          double e[3];  // squared length of the edge opposite corner k
          for (int k = 0; k < 3; ++k) {
            const double* a = p[(k + 1) % 3];
            const double* q = p[(k + 2) % 3];
            e[k] = (a[0] - q[0]) * (a[0] - q[0]) + (a[1] - q[1]) * (a[1] - q[1]);
          }
          const int k = e[0] <= e[1] ? (e[0] <= e[2] ? 0 : 2) : (e[1] <= e[2] ? 1 : 2);
          const double u = e[(k + 1) % 3], w2 = e[(k + 2) % 3];
          most = std::max(most,
                          u > 0 && w2 > 0 ? std::clamp((u + w2 - e[k]) / (2.0 * std::sqrt(u * w2)), -1.0, 1.0) : 1.0);
        }
        const std::lock_guard lock(chunk_mutex);
        b.largest_cos = std::max(b.largest_cos, most);
      },
      4096);
  // Each band's triangles, in order of their top row (a stable counting sort into a CSR list).
  std::vector<std::size_t> order(nt), first_at(static_cast<std::size_t>(h) + 1, 0);
  for (std::size_t c = 0; c < nt; ++c) ++first_at[static_cast<std::size_t>(b.extent[c].first) + 1];
  for (std::size_t r = 1; r < first_at.size(); ++r) first_at[r] += first_at[r - 1];
  for (std::size_t c = 0; c < nt; ++c) order[first_at[static_cast<std::size_t>(b.extent[c].first)]++] = c;
  b.start.assign(static_cast<std::size_t>(b.count) + 1, 0);
  for (std::size_t c = 0; c < nt; ++c)
    for (int k = b.extent[c].first / Bands::kRows; k <= b.extent[c].second / Bands::kRows; ++k)
      ++b.start[static_cast<std::size_t>(k) + 1];
  for (std::size_t k = 1; k < b.start.size(); ++k) b.start[k] += b.start[k - 1];
  b.triangles.resize(b.start.back());
  std::vector<std::size_t> fill(b.start.begin(), b.start.end() - 1);
  for (const std::size_t c : order)
    for (int k = b.extent[c].first / Bands::kRows; k <= b.extent[c].second / Bands::kRows; ++k)
      b.triangles[fill[static_cast<std::size_t>(k)]++] = static_cast<std::uint32_t>(c);
  return b;
}

struct Pass {
  std::vector<double> cell_colours;  // 4 per triangle: the mean of the pixels it covers
  std::vector<double> covered;       // pixels per triangle (at least 1)
  double error = 0.0;                // squared RGB differences over the compared pixels
  std::size_t compared = 0;
};

// A triangle's pixel sums from a band it does not lie in entirely (added after the parallel pass).
struct Partial {
  std::size_t triangle;
  double sum[4];
  std::size_t count;
};

// One band of the pass: every triangle of the band drawn over the band's rows.
template <class T>
void pass_band(const T* px, const Mesh& mesh, const std::vector<double>& vcol, const Bands& b, std::size_t band, int w,
               int h, std::vector<Pending>& todo, Pass& out, std::vector<Partial>& partials, double& error,
               std::size_t& compared) {
  const int r0 = static_cast<int>(band) * Bands::kRows, r1 = std::min(h, r0 + Bands::kRows);
  {
    // Stream the band's pixels into cache first: the triangles visit them out of order.
    const char* p = reinterpret_cast<const char*>(px + 4 * static_cast<std::size_t>(r0) * static_cast<std::size_t>(w));
    const char* end =
        reinterpret_cast<const char*>(px + 4 * static_cast<std::size_t>(r1) * static_cast<std::size_t>(w));
    for (; p < end; p += 64) __builtin_prefetch(p);
  }
  for (std::size_t e = b.start[band]; e < b.start[band + 1]; ++e) {
    const std::size_t c = b.triangles[e];
    const Index* v = mesh.cells.data() + 3 * c;
    double c0[3], c1[3], c2[3];
    for (int k = 0; k < 3; ++k) {
      c0[k] = vcol[4 * static_cast<std::size_t>(v[0]) + static_cast<std::size_t>(k)];
      c1[k] = vcol[4 * static_cast<std::size_t>(v[1]) + static_cast<std::size_t>(k)];
      c2[k] = vcol[4 * static_cast<std::size_t>(v[2]) + static_cast<std::size_t>(k)];
    }
    // Running sums in locals, so that they stay in registers along a span.
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0, err = 0;
    std::size_t n_cov = 0, n_cmp = 0;
    rasterize_spans(
        to_raster(mesh, v[0], h), to_raster(mesh, v[1], h), to_raster(mesh, v[2], h), w, h,
        [&](int row, int x0, int x1, double l0, double l1, double d0, double d1) {
          const std::size_t base = static_cast<std::size_t>(row) * static_cast<std::size_t>(w);
          const T* pix = px + 4 * base;
          Pending* pending = todo.data() + base;
          // The interpolated colour is linear along the span: its value at x0 and its step.
          const double l2 = 1.0 - l0 - l1;
          double i0 = l0 * c0[0] + l1 * c1[0] + l2 * c2[0];
          double i1 = l0 * c0[1] + l1 * c1[1] + l2 * c2[1];
          double i2 = l0 * c0[2] + l1 * c1[2] + l2 * c2[2];
          const double g0 = d0 * (c0[0] - c2[0]) + d1 * (c1[0] - c2[0]);
          const double g1 = d0 * (c0[1] - c2[1]) + d1 * (c1[1] - c2[1]);
          const double g2 = d0 * (c0[2] - c2[2]) + d1 * (c1[2] - c2[2]);
          n_cov += static_cast<std::size_t>(x1 - x0 + 1);
          for (int x = x0; x <= x1; ++x, i0 += g0, i1 += g1, i2 += g2) {
            const T* p = pix + 4 * x;
            s0 += p[0];
            s1 += p[1];
            s2 += p[2];
            s3 += p[3];
            if (pending[x] == Pending::no) continue;
            pending[x] = Pending::no;
            const double e0 = i0 - p[0], e1 = i1 - p[1], e2 = i2 - p[2];
            err += e0 * e0 + e1 * e1 + e2 * e2;
            ++n_cmp;
          }
        },
        r0, r1);
    error += err;
    compared += n_cmp;
    if (b.extent[c].first >= r0 && b.extent[c].second < r1) {
      // Entirely in this band: no other band touches this triangle.
      double* out_colour = out.cell_colours.data() + 4 * c;
      out_colour[0] = s0, out_colour[1] = s1, out_colour[2] = s2, out_colour[3] = s3;
      out.covered[c] = static_cast<double>(n_cov);
    } else if (n_cov) {
      partials.push_back({c, {s0, s1, s2, s3}, n_cov});
    }
  }
}

// Stage 7: one pass over the covered pixels gives the triangles' mean colours (the colour at the
// centroid for a triangle covering no centre) and the fidelity (the interpolated vertex colours
// against the image; each kept pixel counted once, by the first triangle that covers it). The bands
// run in parallel; within a band triangles go in order and the bands' sums are added in order, so
// the result does not depend on the schedule.
Pass colour_and_fidelity(const Image& image, const Mesh& mesh, const std::vector<double>& vcol, const Bands& b,
                         std::vector<Pending>& todo) {
  const int w = image.width, h = image.height;
  const std::size_t nt = mesh.cell_count();
  Pass out;
  out.cell_colours.assign(4 * nt, 0.0);
  out.covered.assign(nt, 0.0);
  std::vector<std::vector<Partial>> partials(static_cast<std::size_t>(b.count));
  std::vector<double> band_error(static_cast<std::size_t>(b.count), 0.0);
  std::vector<std::size_t> band_compared(static_cast<std::size_t>(b.count), 0);
  image.for_pixels([&](const auto* px) {  // the image's own store, bytes or floats
    parallel_for_chunks(
        static_cast<std::size_t>(b.count),
        [&](std::size_t first, std::size_t last) {
          for (std::size_t band = first; band < last; ++band)
            pass_band(px, mesh, vcol, b, band, w, h, todo, out, partials[band], band_error[band], band_compared[band]);
        },
        1);
  });
  for (int band = 0; band < b.count; ++band) {
    for (const Partial& part : partials[static_cast<std::size_t>(band)]) {
      for (int k = 0; k < 4; ++k) out.cell_colours[4 * part.triangle + static_cast<std::size_t>(k)] += part.sum[k];
      out.covered[part.triangle] += static_cast<double>(part.count);
    }
    out.error += band_error[static_cast<std::size_t>(band)];
    out.compared += band_compared[static_cast<std::size_t>(band)];
  }
  for (std::size_t c = 0; c < nt; ++c) {
    double* colour = out.cell_colours.data() + 4 * c;
    if (out.covered[c] == 0) {
      const Index* v = mesh.cells.data() + 3 * c;
      double centroid[2] = {0, 0};
      for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 2; ++j)
          centroid[j] += mesh.points[2 * static_cast<std::size_t>(v[k]) + static_cast<std::size_t>(j)] / 3;
      const Rgba s = sample(image, centroid[0], centroid[1]);
      for (int k = 0; k < 4; ++k) colour[k] = s[static_cast<std::size_t>(k)];
    } else {
      for (int k = 0; k < 4; ++k) colour[k] /= out.covered[c];
    }
    out.covered[c] = std::max(out.covered[c], 1.0);
  }
  return out;
}

// Fill mode: which triangles lie over ignored pixels. The kept area is the union of the complete
// 2x2 blocks and its outline is constrained, so each triangle lies wholly inside or outside it; its
// centroid tells which. A centroid on a line between blocks (pixel centres put it there often) lies
// inside the triangle, so the blocks on both sides of the line meet the triangle's inside and are
// alike: the one floor() picks answers.
std::vector<double> ignored_triangles(const Image& image, const PixelDomain& d, const Mesh& mesh) {
  const std::size_t nt = mesh.cell_count();
  std::vector<double> flags(nt, 0.0);
  const int bw = d.width - 1, bh = d.height - 1;
  parallel_for_chunks(
      nt,
      [&](std::size_t first, std::size_t last) {
        for (std::size_t c = first; c < last; ++c) {
          const Index* v = mesh.cells.data() + 3 * c;
          double x = 0, y = 0;
          for (int k = 0; k < 3; ++k) {
            x += mesh.points[2 * static_cast<std::size_t>(v[k])] / 3.0;
            y += mesh.points[2 * static_cast<std::size_t>(v[k]) + 1] / 3.0;
          }
          // Block coordinates (rows run down); the image's blocks span [0, bw] x [0, bh].
          const int bx = std::clamp(static_cast<int>(std::floor(x - 0.5)), 0, bw - 1);
          const int br = std::clamp(static_cast<int>(std::floor(image.height - 0.5 - y)), 0, bh - 1);
          if (!d.blocks[d.block_index(bx, br)]) flags[c] = 1.0;
        }
      },
      4096);
  return flags;
}

}  // namespace

namespace {

// Stages 7-8 on the triangulated result: vertex colours (sampled or fitted), the colour and
// fidelity pass, colour classes, the report's counts.
ImageMeshResult finish(const Image& image, const PixelDomain& d, const ImageMeshParams& params, ImageMeshReport header,
                       Engined engined, const engines::CancelFlag* cancel, Progress* progress) {
  const RemeshOptions& opt = params.remesh;
  ImageMeshResult result;
  ImageMeshReport& rep = result.report;
  rep = std::move(header);
  engines::check_cancel(cancel);
  progress_set(progress, 0.7);
  progress_stage(progress, "colours and fidelity");
  const auto start = Clock::now();
  Mesh& mesh = result.mesh;
  mesh = std::move(engined.mesh);
  const std::size_t nv = mesh.vertex_count(), nt = mesh.cell_count();
  Attribute vcol{"color", 4, sampled_vertex_colours(image, mesh, engined)};
  if (rep.colours == VertexColours::Fitted) vcol.values = fit_vertex_colours(image, d, mesh, vcol.values);
  const Bands bands = triangle_bands(mesh, image.height);
  Pass pass = colour_and_fidelity(image, mesh, vcol.values, bands, engined.todo);
  rep.fidelity.compared_pixels = pass.compared;
  rep.fidelity.uncovered_pixels = d.kept_count - pass.compared;
  rep.fidelity.mse = pass.compared ? pass.error / (3.0 * static_cast<double>(pass.compared)) : 0.0;
  // An error below kExactMse (fitted colours of an exact mesh leave rounding noise) counts as none.
  if (rep.fidelity.mse < kExactMse) rep.fidelity.mse = 0.0;
  rep.fidelity.psnr_db = rep.fidelity.mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / rep.fidelity.mse)
                                              : std::numeric_limits<double>::infinity();
  progress_set(progress, 0.9);
  if (opt.classes > 0) {
    progress_stage(progress, "colour classes");
    std::vector<std::array<double, 3>> colours(nt);
    for (std::size_t c = 0; c < nt; ++c)
      colours[c] = {pass.cell_colours[4 * c], pass.cell_colours[4 * c + 1], pass.cell_colours[4 * c + 2]};
    mesh.regions = colour_classes(colours, pass.covered, opt.classes);
  } else {
    mesh.regions.clear();
  }
  mesh.set_vertex_attribute(std::move(vcol));
  mesh.set_cell_attribute(Attribute{"color", 4, std::move(pass.cell_colours)});
  if (opt.mode == FillMode::Fill && d.kept_count < d.kept.size()) {
    std::vector<double> ignored = ignored_triangles(image, d, mesh);
    rep.ignored_triangles = static_cast<std::size_t>(std::count(ignored.begin(), ignored.end(), 1.0));
    if (rep.ignored_triangles > 0) mesh.set_cell_attribute(Attribute{kIgnoredAttribute, 1, std::move(ignored)});
  }
  rep.times.colour = seconds_since(start);

  rep.vertices = nv;
  rep.triangles = nt;
  rep.steiner_points = rep.engine.steiner_points;
  rep.compression = nv ? static_cast<double>(rep.pixels) / static_cast<double>(nv) : 0.0;
  rep.min_angle = nt ? to_degrees(std::acos(bands.largest_cos)) : 0.0;
  rep.quality = quality_summary(cell_quality(mesh, QualityMeasure::Shape), QualityMeasure::Shape);
  return result;
}

}  // namespace

ImageMeshResult remesh_image(const Image& image, const PixelDomain& d, const std::vector<std::uint8_t>& important,
                             const ImageMeshParams& params, const engines::CancelFlag* cancel, Progress* progress) {
  if (!cancel && progress) cancel = progress->cancel_flag();
  check_remesh_inputs(image, d, important, params.remesh);
  ImageMeshReport rep = report_header(image, d, important, params);
  Engined engined = run_engine(image, d, important, params, cancel, progress, rep);
  return finish(image, d, params, std::move(rep), std::move(engined), cancel, progress);
}

ImageMeshResult colour_image_mesh(const Image& image, const PixelDomain& d, const std::vector<std::uint8_t>& important,
                                  const ImageMeshParams& params, Mesh mesh, const engines::MeshReport& made,
                                  const engines::CancelFlag* cancel, Progress* progress) {
  if (!cancel && progress) cancel = progress->cancel_flag();
  check_remesh_inputs(image, d, important, params.remesh);
  if (mesh.dimension != 2 || mesh.vertices_per_cell() != 3)
    throw InvalidArgumentError("colour_image_mesh: a 2D triangle mesh expected");
  ImageMeshReport rep = report_header(image, d, important, params);
  rep.engine = made;
  rep.warnings = made.warnings;
  rep.input_points = mesh.vertex_count();
  rep.times.remesh = made.seconds;
  Engined engined;
  engined.input = mesh.points;
  engined.input_colour.resize(2 * mesh.points.size());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const Rgba c = sample(image, mesh.points[2 * v], mesh.points[2 * v + 1]);
    std::copy(c.begin(), c.end(), engined.input_colour.begin() + static_cast<std::ptrdiff_t>(4 * v));
  }
  engined.todo.resize(d.kept.size());
  for (std::size_t i = 0; i < d.kept.size(); ++i) engined.todo[i] = d.kept[i] ? Pending::yes : Pending::no;
  engined.mesh = std::move(mesh);
  return finish(image, d, params, std::move(rep), std::move(engined), cancel, progress);
}

}  // namespace amesh::image
