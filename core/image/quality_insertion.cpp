// The error strategy under quality bounds (a minimum angle, a largest area). Greedy insertion on
// a plain triangulation chooses pixels for triangles the bounds do not allow: long thin ones along
// sharp colour edges. Refining such a set afterwards breaks what made it exact (circumcentres land
// inside the transitions and the Delaunay triangulation reconnects across them), and the PSNR it
// reaches stays far below the plain greedy's. Here the mesh that is judged is the quality mesh
// itself: rounds of (mesh the chosen pixels with the bounds through the engine; every triangle's
// worst pixel against the mesh's own vertex colours; the worst triangles' pixels added). The
// pixels chosen form one order, so the result is a prefix of it, found by bisection between the
// last two rounds: one whose mesh (Steiner points included) stays within the vertex budget and
// whose next prefix does not (the count is not quite monotone in the prefix), or the smallest
// (within kPsnrSearchTolerance) whose mesh reaches the PSNR target.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "core/errors.h"
#include "core/image/error_driven.h"
#include "core/image/image_mesher.h"
#include "core/image/stage_support.h"
#include "core/topology.h"

namespace amesh::image {
namespace {

using detail::to_raster;

// Smaller rounds choose better and cost more meshes (measured on the two Tux logos at 20 degrees:
// rounds of 1/8, 1/16, 1/32, 1/64 of the vertices gave 42.7, 43.0, 43.2, 43.2 dB on the small one
// and 49.4, 52.0, 53.2, 53.8 dB on the large one, in 0.6 to 6 s).
constexpr std::size_t kRoundGrowth = 32;
// Flip passes, each followed by the colours fitted again: a second one gained 0.01 dB on the Tux
// logo for 60 % more time, so one.
constexpr int kFlipRounds = 1;

struct Worst {
  double error = 0.0;          // squared RGB error, channel units
  std::uint32_t pixel = 0;     // row * width + x
};

// Every triangle's worst kept pixel that is not chosen yet (`mask` 1 or kMaskBoundaryPoint),
// against the linear interpolation of the mesh's vertex colours (the ones its fidelity was
// computed with; fitted colours need not match the image at the vertices).
std::vector<Worst> worst_pixels(const Image& image, const PixelDomain& d, const Mesh& mesh, const std::vector<std::uint8_t>& mask) {
  const Attribute* colour = mesh.find_vertex_attribute("color");
  std::vector<Worst> out(mesh.cell_count());
  if (!colour || colour->components != 4) return out;
  const int w = image.width, h = image.height;
  const std::vector<double>& vc = colour->values;
  image.for_pixels([&](const auto* px) {
    for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
      const Index* v = mesh.cells.data() + 3 * c;
      const double* c0 = vc.data() + 4 * static_cast<std::size_t>(v[0]);
      const double* c1 = vc.data() + 4 * static_cast<std::size_t>(v[1]);
      const double* c2 = vc.data() + 4 * static_cast<std::size_t>(v[2]);
      Worst& worst = out[c];
      rasterize_triangle(to_raster(mesh, v[0], h), to_raster(mesh, v[1], h), to_raster(mesh, v[2], h), w, h,
                         [&](int x, int row, double l0, double l1, double l2) {
                           const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
                           if (!d.kept[i] || mask[i] == 1 || mask[i] == kMaskBoundaryPoint) return;
                           const auto* p = px + 4 * i;
                           double e = 0.0;
                           for (int k = 0; k < 3; ++k) {
                             const double diff = l0 * c0[k] + l1 * c1[k] + l2 * c2[k] - static_cast<double>(p[k]);
                             e += diff * diff;
                           }
                           if (e > worst.error) worst = {e, static_cast<std::uint32_t>(i)};
                         });
    }
  });
  return out;
}

// Squared RGB error of the kept pixels in triangle (a, b, c) of `mesh` against its vertex colours.
template <class T>
double triangle_error(const T* px, const Image& image, const PixelDomain& d, const Mesh& mesh, const std::vector<double>& vc, Index a, Index b,
                      Index c) {
  const int w = image.width, h = image.height;
  const double* c0 = vc.data() + 4 * static_cast<std::size_t>(a);
  const double* c1 = vc.data() + 4 * static_cast<std::size_t>(b);
  const double* c2 = vc.data() + 4 * static_cast<std::size_t>(c);
  double sum = 0.0;
  rasterize_triangle(to_raster(mesh, a, h), to_raster(mesh, b, h), to_raster(mesh, c, h), w, h, [&](int x, int row, double l0, double l1, double l2) {
    const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
    if (!d.kept[i]) return;
    const T* p = px + 4 * i;
    for (int k = 0; k < 3; ++k) {
      const double diff = l0 * c0[k] + l1 * c1[k] + l2 * c2[k] - static_cast<double>(p[k]);
      sum += diff * diff;
    }
  });
  return sum;
}

// Whether triangle (a, b, c) is positively oriented with every angle at least `min_angle` degrees
// and an area of at most `max_area` (0: none).
bool keeps_bounds(const Mesh& mesh, Index a, Index b, Index c, double min_angle, double max_area) {
  const double* p[3] = {&mesh.points[2 * static_cast<std::size_t>(a)], &mesh.points[2 * static_cast<std::size_t>(b)],
                        &mesh.points[2 * static_cast<std::size_t>(c)]};
  const double cross = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
  if (!(cross > 0)) return false;
  if (max_area > 0 && 0.5 * cross > max_area) return false;
  const double limit = std::cos(min_angle * M_PI / 180.0);
  for (int k = 0; k < 3; ++k) {
    const double* o = p[k];
    const double* u = p[(k + 1) % 3];
    const double* v = p[(k + 2) % 3];
    const double ux = u[0] - o[0], uy = u[1] - o[1], vx = v[0] - o[0], vy = v[1] - o[1];
    const double cosine = (ux * vx + uy * vy) / std::sqrt((ux * ux + uy * uy) * (vx * vx + vy * vy));
    if (cosine > limit) return false;  // an angle below the bound
  }
  return true;
}

std::uint64_t edge_key(Index a, Index b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
  return lo << 32 | hi;
}

// The mesh's edges that lie on the engine input's segments (the outline of the kept pixels in
// fill mode, the rectangle; pieces of segments that refinement split included): flips must keep
// them. A vertex lies on a segment when it is collinear with it (to rounding) and between its
// ends; an edge whose two vertices lie on one segment is a piece of it.
std::unordered_set<std::uint64_t> constrained_edges(const Mesh& mesh, const engines::MeshRequest& request) {
  const std::vector<double>& p = request.input.points;
  const std::vector<Index>& seg = request.input.segments;
  const std::size_t ns = seg.size() / 2;
  // Segments by grid cell (8 pixels) of their bounding boxes.
  constexpr double kCell = 8.0;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  auto cell_key = [](long x, long y) { return static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32 | static_cast<std::uint32_t>(y); };
  for (std::size_t s = 0; s < ns; ++s) {
    const double* a = &p[2 * static_cast<std::size_t>(seg[2 * s])];
    const double* b = &p[2 * static_cast<std::size_t>(seg[2 * s + 1])];
    const long x0 = static_cast<long>(std::floor(std::min(a[0], b[0]) / kCell)), x1 = static_cast<long>(std::floor(std::max(a[0], b[0]) / kCell));
    const long y0 = static_cast<long>(std::floor(std::min(a[1], b[1]) / kCell)), y1 = static_cast<long>(std::floor(std::max(a[1], b[1]) / kCell));
    for (long x = x0; x <= x1; ++x)
      for (long y = y0; y <= y1; ++y) grid[cell_key(x, y)].push_back(static_cast<std::uint32_t>(s));
  }
  std::vector<std::vector<std::uint32_t>> on(mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const double x = mesh.points[2 * v], y = mesh.points[2 * v + 1];
    const auto it = grid.find(cell_key(static_cast<long>(std::floor(x / kCell)), static_cast<long>(std::floor(y / kCell))));
    if (it == grid.end()) continue;
    for (const std::uint32_t s : it->second) {
      const double* a = &p[2 * static_cast<std::size_t>(seg[2 * s])];
      const double* b = &p[2 * static_cast<std::size_t>(seg[2 * s + 1])];
      const double dx = b[0] - a[0], dy = b[1] - a[1], length2 = dx * dx + dy * dy;
      const double cross = dx * (y - a[1]) - dy * (x - a[0]);
      const double along = dx * (x - a[0]) + dy * (y - a[1]);
      if (std::fabs(cross) <= 1e-9 * length2 && along >= -1e-9 * length2 && along <= length2 * (1 + 1e-9)) on[v].push_back(s);
    }
  }
  std::unordered_set<std::uint64_t> out;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c)
    for (int k = 0; k < 3; ++k) {
      const Index a = mesh.cells[3 * c + static_cast<std::size_t>(k)], b = mesh.cells[3 * c + static_cast<std::size_t>((k + 1) % 3)];
      for (const std::uint32_t s : on[static_cast<std::size_t>(a)])
        if (std::find(on[static_cast<std::size_t>(b)].begin(), on[static_cast<std::size_t>(b)].end(), s) != on[static_cast<std::size_t>(b)].end()) {
          out.insert(edge_key(a, b));
          break;
        }
    }
  return out;
}

// Data-dependent edge flips that keep the quality bounds: an interior edge (not on a constraint)
// is flipped when the
// other diagonal of its two triangles lowers the squared error of their pixels by a real amount
// (kMinGain, as the plain strategy's flips) and both new triangles keep the minimum angle and the
// largest area. Passes over the cells in order until none flips (at most 8); a cell flipped in a
// pass waits for the next. Returns the number of flips.
std::size_t quality_flips(const Image& image, const PixelDomain& d, Mesh& mesh, double min_angle, double max_area,
                          const std::unordered_set<std::uint64_t>& constrained, const engines::CancelFlag* cancel) {
  constexpr double kMinGain = 1e-6;
  const Attribute* colour = mesh.find_vertex_attribute("color");
  if (!colour || colour->components != 4) return 0;
  const std::vector<double> vc = colour->values;
  std::size_t flips = 0;
  image.for_pixels([&](const auto* px) {
    for (int pass = 0; pass < 8; ++pass) {
      check_cancel(cancel);
      const std::vector<Index> next = cell_neighbours(mesh);
      std::vector<std::uint8_t> touched(mesh.cell_count(), 0);
      std::size_t flipped = 0;
      for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
        if (touched[c]) continue;
        for (int i = 0; i < 3 && !touched[c]; ++i) {
          const Index n = next[3 * c + static_cast<std::size_t>(i)];
          if (n < 0 || static_cast<std::size_t>(n) < c || touched[static_cast<std::size_t>(n)]) continue;
          Index* t = &mesh.cells[3 * c];
          Index* u = &mesh.cells[3 * static_cast<std::size_t>(n)];
          // Triangle (a, b, e) opposite a across edge b-e; the neighbour's vertex off the edge: f.
          const Index a = t[i], b = t[(i + 1) % 3], e = t[(i + 2) % 3];
          Index f = -1;
          for (int k = 0; k < 3; ++k)
            if (u[k] != b && u[k] != e) f = u[k];
          if (f < 0 || constrained.count(edge_key(b, e))) continue;
          // The other diagonal a-f: triangles (a, b, f) and (a, f, e).
          if (!keeps_bounds(mesh, a, b, f, min_angle, max_area) || !keeps_bounds(mesh, a, f, e, min_angle, max_area)) continue;
          const double before = triangle_error(px, image, d, mesh, vc, a, b, e) + triangle_error(px, image, d, mesh, vc, b, f, e);
          const double after = triangle_error(px, image, d, mesh, vc, a, b, f) + triangle_error(px, image, d, mesh, vc, a, f, e);
          if (!(before - after > kMinGain)) continue;
          t[0] = a, t[1] = b, t[2] = f;
          u[0] = a, u[1] = f, u[2] = e;
          touched[c] = touched[static_cast<std::size_t>(n)] = 1;
          ++flipped;
        }
      }
      flips += flipped;
      if (flipped == 0) break;
    }
  });
  return flips;
}


}  // namespace

ImageMeshResult mesh_error_driven_quality(const Image& image, const PixelDomain& domain, const GreedyInserter& greedy,
                                          const ImageMeshParams& params, const engines::CancelFlag* cancel, Progress* progress,
                                          std::vector<std::uint8_t>* mask_out) {
  const bool budget = params.vertices > 0;
  const auto start = std::chrono::steady_clock::now();
  ImageMeshParams remesh = params;
  remesh.strategy = Strategy::Error;
  // The order of the chosen pixels (after the boundary's) and the mask of any prefix of it.
  const std::vector<std::uint8_t> base = greedy.mask(greedy.initial_count());
  std::vector<std::uint32_t> order;
  std::vector<std::uint8_t> mask = base;
  std::size_t in_mask = 0;  // how much of `order` is set in `mask`
  auto set_prefix = [&](std::size_t n) {
    for (; in_mask < n; ++in_mask) {
      const std::uint32_t p = order[in_mask];
      mask[p] = domain.boundary[p] ? kMaskBoundaryPoint : 1;
    }
    for (; in_mask > n; --in_mask) {
      const std::uint32_t p = order[in_mask - 1];
      mask[p] = base[p];
    }
  };
  std::size_t meshes = 0;
  auto make = [&](std::size_t n) {
    check_cancel(cancel);
    set_prefix(n);
    ++meshes;
    return remesh_image(image, domain, mask, remesh, cancel, nullptr);
  };
  auto reached = [&](const ImageMeshResult& r) {
    return budget ? r.report.vertices >= params.vertices : r.report.fidelity.psnr_db >= params.psnr_db;
  };

  // Rounds: each adds the worst pixels of the worst triangles, at most 1/kRoundGrowth more
  // vertices (fewer as the budget nears: the Steiner points an added pixel brings are estimated
  // from the rounds before).
  progress_stage(progress, budget ? "insertion on the quality mesh to " + std::to_string(params.vertices) + " vertices"
                                  : "insertion on the quality mesh to " + detail::fixed_text(params.psnr_db) + " dB");
  ImageMeshResult current = make(0);
  if (budget && current.report.vertices > params.vertices)
    throw InvalidArgumentError("a budget of " + std::to_string(params.vertices) + " vertices is below the " +
                               std::to_string(current.report.vertices) + " that the boundary's quality mesh needs");
  const std::size_t first_vertices = current.report.vertices;
  std::size_t before = 0;  // the prefix of the round before the last (its mesh does not reach)
  bool exhausted = false;
  std::vector<std::uint8_t> chosen(domain.kept.size(), 0);
  while (!reached(current)) {
    std::vector<Worst> worst = worst_pixels(image, domain, current.mesh, mask);
    std::erase_if(worst, [&](const Worst& x) { return !(x.error > kExactMse); });
    std::sort(worst.begin(), worst.end(), [](const Worst& a, const Worst& b) { return a.error > b.error || (a.error == b.error && a.pixel < b.pixel); });
    const std::size_t v = current.report.vertices;
    std::size_t count = std::max<std::size_t>(16, v / kRoundGrowth);
    if (budget) {
      const double grown = std::max(0.0, static_cast<double>(v) - static_cast<double>(first_vertices));
      const double per_pixel = order.empty() ? 1.0 : std::max(1.0, grown / static_cast<double>(order.size()));
      count = std::min(count, std::max<std::size_t>(1, static_cast<std::size_t>(static_cast<double>(params.vertices - v) / per_pixel)));
    }
    const std::size_t n_before = order.size();
    for (const Worst& x : worst) {
      if (order.size() - n_before >= count) break;
      if (chosen[x.pixel]) continue;  // (two triangles share a worst pixel on their edge)
      chosen[x.pixel] = 1;
      order.push_back(x.pixel);
    }
    if (order.size() == n_before) {
      exhausted = true;
      break;
    }
    before = n_before;
    current = make(order.size());
    progress_set(progress, budget ? 0.8 * std::min(1.0, static_cast<double>(current.report.vertices) / static_cast<double>(params.vertices))
                                  : 0.8 * std::min(1.0, current.report.fidelity.psnr_db / params.psnr_db));
  }
  const double insertion = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // The prefix between the last two rounds: for a budget the largest whose mesh has at most the
  // budget's vertices, for a target the smallest (within kPsnrSearchTolerance) whose mesh reaches it.
  std::size_t lo = before, hi = order.size();
  ImageMeshResult result;
  if (budget) {
    if (current.report.vertices <= params.vertices) {
      result = std::move(current);
      lo = hi;
    } else {
      result = make(lo);
      while (hi > lo + 1) {
        const std::size_t mid = lo + (hi - lo) / 2;
        ImageMeshResult m = make(mid);
        if (m.report.vertices <= params.vertices) {
          lo = mid;
          result = std::move(m);
        } else {
          hi = mid;
        }
      }
    }
  } else if (!reached(current)) {
    result = std::move(current);
    lo = hi;
    result.report.warnings.push_back("the target of " + detail::fixed_text(params.psnr_db) + " dB is not reachable under the quality bounds: every pixel is a vertex or reproduced, at " +
                                     detail::fixed_text(result.report.fidelity.psnr_db) + " dB");
  } else {
    result = std::move(current);
    lo = hi = detail::fewest_reaching(lo, hi, params.psnr_db, kPsnrSearchTolerance, make, result);
  }
  if (params.flips) {
    // Flips of the chosen mesh that keep the bounds, then its colours fitted again to the new
    // triangles; again from there while that gains (at most kFlipRounds times).
    const auto flip_start = std::chrono::steady_clock::now();
    std::size_t total = 0;
    set_prefix(lo);
    const std::unordered_set<std::uint64_t> constrained = constrained_edges(result.mesh, remesh_request(image, domain, mask, remesh));
    for (int round = 0; round < kFlipRounds; ++round) {
      Mesh mesh = result.mesh;
      const std::size_t flips = quality_flips(image, domain, mesh, params.remesh.min_angle, params.remesh.max_area, constrained, cancel);
      if (flips == 0) break;
      engines::MeshReport made = result.report.engine;
      if (total == 0) made.options += "; data-dependent edge flips keeping the bounds";
      made.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - flip_start).count();
      mesh.vertex_attributes.clear();
      mesh.cell_attributes.clear();
      ImageMeshResult flipped = colour_image_mesh(image, domain, mask, remesh, std::move(mesh), made, cancel, nullptr);
      flipped.report.input_points = result.report.input_points;
      flipped.report.constraints = result.report.constraints;
      flipped.report.warnings = result.report.warnings;
      // (Fitting the colours again to the new triangles can lose what the flips gained.)
      if (!(flipped.report.fidelity.psnr_db > result.report.fidelity.psnr_db)) break;
      result = std::move(flipped);
      total += flips;
    }
    if (total > 0) result.report.engine.options += " (" + std::to_string(total) + ")";
  }
  if (budget && exhausted && result.report.vertices < params.vertices)
    result.report.warnings.push_back(std::isinf(result.report.fidelity.psnr_db)
                                         ? "the image is reproduced exactly with " + std::to_string(result.report.vertices) +
                                               " vertices under the quality bounds; the budget of " + std::to_string(params.vertices) + " is not needed"
                                         : "every pixel that the quality mesh reproduces worst is a vertex already (" + detail::fixed_text(result.report.fidelity.psnr_db) +
                                               " dB with " + std::to_string(result.report.vertices) + " vertices); the budget of " +
                                               std::to_string(params.vertices) + " is not used up");
  set_prefix(lo);
  ImageMeshReport& rep = result.report;
  rep.strategy = Strategy::Error;
  rep.budget = params.vertices;
  rep.psnr_target = params.psnr_db;
  rep.greedy_initial = greedy.initial_count();
  rep.greedy_psnr = std::numeric_limits<double>::quiet_NaN();
  rep.search_meshes = meshes;
  rep.quality_insertion = true;
  rep.important_before = greedy.initial_count() + lo;
  rep.times.importance = insertion;
  if (mask_out) *mask_out = mask;
  progress_set(progress, 1.0);
  return result;
}

}  // namespace amesh::image
