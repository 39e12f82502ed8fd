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
// Polish rounds of the chosen mesh (vertex positions, then flips, then the colours fitted again)
// and the position sweeps in each. Measured at 20 degrees on the two Tux logos (12,739 and 28,322
// vertices): none 43.53 / 54.16 dB (flips only); 1 round, 3 sweeps 44.76 / 55.24 dB; 3 rounds,
// 2 sweeps 45.39 / 57.85 dB (+1.2 / +5.5 s); 4 rounds, 3 sweeps 58.36 dB on the large one (+8 s).
constexpr int kPolishRounds = 3;
constexpr int kSmoothingSweeps = 2;
// A PSNR target: polished meshes tried below the plain search's answer (see polish's use).
constexpr int kPolishSearch = 4;
// The position search: the first step at most this many pixels (a third of the shortest edge
// otherwise), halved down to the last.
constexpr double kFirstStep = 2.0;
constexpr double kLastStep = 1.0 / 16.0;

struct Worst {
  double error = 0.0;       // squared RGB error, channel units
  std::uint32_t pixel = 0;  // row * width + x
};

// Every triangle's worst kept pixel that is not chosen yet (`mask` 1 or kMaskBoundaryPoint),
// against the linear interpolation of the mesh's vertex colours (the ones its fidelity was
// computed with; fitted colours need not match the image at the vertices).
std::vector<Worst> worst_pixels(const Image& image, const PixelDomain& d, const Mesh& mesh,
                                const std::vector<std::uint8_t>& mask) {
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
                           const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(w) +
                                                 static_cast<std::size_t>(x);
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
double triangle_error(const T* px, const Image& image, const PixelDomain& d, const Mesh& mesh,
                      const std::vector<double>& vc, Index a, Index b, Index c) {
  const int w = image.width, h = image.height;
  const double* c0 = vc.data() + 4 * static_cast<std::size_t>(a);
  const double* c1 = vc.data() + 4 * static_cast<std::size_t>(b);
  const double* c2 = vc.data() + 4 * static_cast<std::size_t>(c);
  double sum = 0.0;
  rasterize_triangle(to_raster(mesh, a, h), to_raster(mesh, b, h), to_raster(mesh, c, h), w, h,
                     [&](int x, int row, double l0, double l1, double l2) {
                       const std::size_t i =
                           static_cast<std::size_t>(row) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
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
  auto cell_key = [](long x, long y) {
    return static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32 | static_cast<std::uint32_t>(y);
  };
  for (std::size_t s = 0; s < ns; ++s) {
    const double* a = &p[2 * static_cast<std::size_t>(seg[2 * s])];
    const double* b = &p[2 * static_cast<std::size_t>(seg[2 * s + 1])];
    const long x0 = static_cast<long>(std::floor(std::min(a[0], b[0]) / kCell)),
               x1 = static_cast<long>(std::floor(std::max(a[0], b[0]) / kCell));
    const long y0 = static_cast<long>(std::floor(std::min(a[1], b[1]) / kCell)),
               y1 = static_cast<long>(std::floor(std::max(a[1], b[1]) / kCell));
    for (long x = x0; x <= x1; ++x)
      for (long y = y0; y <= y1; ++y) grid[cell_key(x, y)].push_back(static_cast<std::uint32_t>(s));
  }
  std::vector<std::vector<std::uint32_t>> on(mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const double x = mesh.points[2 * v], y = mesh.points[2 * v + 1];
    const auto it =
        grid.find(cell_key(static_cast<long>(std::floor(x / kCell)), static_cast<long>(std::floor(y / kCell))));
    if (it == grid.end()) continue;
    for (const std::uint32_t s : it->second) {
      const double* a = &p[2 * static_cast<std::size_t>(seg[2 * s])];
      const double* b = &p[2 * static_cast<std::size_t>(seg[2 * s + 1])];
      const double dx = b[0] - a[0], dy = b[1] - a[1], length2 = dx * dx + dy * dy;
      const double cross = dx * (y - a[1]) - dy * (x - a[0]);
      const double along = dx * (x - a[0]) + dy * (y - a[1]);
      if (std::fabs(cross) <= 1e-9 * length2 && along >= -1e-9 * length2 && along <= length2 * (1 + 1e-9))
        on[v].push_back(s);
    }
  }
  std::unordered_set<std::uint64_t> out;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c)
    for (int k = 0; k < 3; ++k) {
      const Index a = mesh.cells[3 * c + static_cast<std::size_t>(k)],
                  b = mesh.cells[3 * c + static_cast<std::size_t>((k + 1) % 3)];
      for (const std::uint32_t s : on[static_cast<std::size_t>(a)])
        if (std::find(on[static_cast<std::size_t>(b)].begin(), on[static_cast<std::size_t>(b)].end(), s) !=
            on[static_cast<std::size_t>(b)].end()) {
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
          if (!keeps_bounds(mesh, a, b, f, min_angle, max_area) || !keeps_bounds(mesh, a, f, e, min_angle, max_area))
            continue;
          const double before =
              triangle_error(px, image, d, mesh, vc, a, b, e) + triangle_error(px, image, d, mesh, vc, b, f, e);
          const double after =
              triangle_error(px, image, d, mesh, vc, a, b, f) + triangle_error(px, image, d, mesh, vc, a, f, e);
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

// The smallest angle of triangle (a, b, c) with `moved` at `at`, in degrees, and its signed area
// (negative or zero: inverted or degenerate, angle 0).
struct TriangleShape {
  double min_angle = 0.0;
  double area = 0.0;
};
TriangleShape shape_of(const double* p0, const double* p1, const double* p2) {
  const double* p[3] = {p0, p1, p2};
  TriangleShape out;
  out.area = 0.5 * ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
  if (!(out.area > 0)) return out;
  double largest_cos = -1.0;
  for (int k = 0; k < 3; ++k) {
    const double* o = p[k];
    const double* u = p[(k + 1) % 3];
    const double* v = p[(k + 2) % 3];
    const double ux = u[0] - o[0], uy = u[1] - o[1], vx = v[0] - o[0], vy = v[1] - o[1];
    largest_cos = std::max(largest_cos, (ux * vx + uy * vy) / std::sqrt((ux * ux + uy * uy) * (vx * vx + vy * vy)));
  }
  out.min_angle = to_degrees(std::acos(std::clamp(largest_cos, -1.0, 1.0)));
  return out;
}

// Vertex-position optimisation that keeps the quality bounds: every vertex off the constraints
// (the engine input's segments and the mesh's border) is moved by a pattern search (eight
// directions, the step halved from a third of its shortest edge down to 1/16 pixel) to where its
// star's squared error is least, its own colour the best for each tried position (a least-squares
// fit of that one vertex with its neighbours' colours fixed: E = R - B^2 / L per channel). A move
// is taken when every triangle of the star stays positively oriented, keeps the minimum angle and
// the largest area (a triangle below them already may not get worse) and the error falls by a
// real amount. Updates the positions and the moved vertices' colours; returns the moves.
std::size_t quality_smoothing(const Image& image, const PixelDomain& d, Mesh& mesh, double min_angle, double max_area,
                              const std::unordered_set<std::uint64_t>& constrained, int sweeps,
                              const engines::CancelFlag* cancel) {
  Attribute* colour = nullptr;
  for (Attribute& a : mesh.vertex_attributes)
    if (a.name == "color" && a.components == 4) colour = &a;
  if (!colour) return 0;
  std::vector<double>& vc = colour->values;
  const std::size_t nv = mesh.vertex_count();
  const VertexCells star = vertex_cells(mesh);
  // Fixed: the vertices of constrained edges and of border edges (one cell only).
  std::vector<std::uint8_t> fixed(nv, 0);
  {
    std::unordered_map<std::uint64_t, int> uses;
    for (std::size_t c = 0; c < mesh.cell_count(); ++c)
      for (int k = 0; k < 3; ++k)
        ++uses[edge_key(mesh.cells[3 * c + static_cast<std::size_t>(k)],
                        mesh.cells[3 * c + static_cast<std::size_t>((k + 1) % 3)])];
    for (const auto& [key, n] : uses)
      if (n != 2 || constrained.count(key)) fixed[key >> 32] = fixed[key & 0xffffffffu] = 1;
  }
  const int w = image.width, h = image.height;
  std::size_t moves = 0;
  image.for_pixels([&](const auto* px) {
    struct Fit {
      double error = HUGE_VAL;
      double c[3] = {0, 0, 0};
    };
    // The star of v with v at `at`: its least error over v's colour, or HUGE_VAL when a triangle
    // would break the bounds.
    auto fit = [&](Index v, const double* at, bool check) {
      Fit out;
      double L = 0.0, B[3] = {0, 0, 0}, R = 0.0;
      const double* vp = at;
      for (std::int64_t s = star.offsets[static_cast<std::size_t>(v)];
           s < star.offsets[static_cast<std::size_t>(v) + 1]; ++s) {
        const Index* t = mesh.cells.data() + 3 * static_cast<std::size_t>(star.cells[static_cast<std::size_t>(s)]);
        int k = 0;
        while (t[k] != v) ++k;
        const Index a = t[(k + 1) % 3], b = t[(k + 2) % 3];
        const double* pa = &mesh.points[2 * static_cast<std::size_t>(a)];
        const double* pb = &mesh.points[2 * static_cast<std::size_t>(b)];
        if (check) {
          const TriangleShape now = shape_of(vp, pa, pb);
          const TriangleShape was = shape_of(&mesh.points[2 * static_cast<std::size_t>(v)], pa, pb);
          if (!(now.area > 0)) return out;
          if (now.min_angle < std::min(min_angle, was.min_angle)) return out;
          if (max_area > 0 && now.area > std::max(max_area, was.area)) return out;
        }
        const double* ca = vc.data() + 4 * static_cast<std::size_t>(a);
        const double* cb = vc.data() + 4 * static_cast<std::size_t>(b);
        rasterize_triangle(RasterPoint{vp[0], h - vp[1]}, RasterPoint{pa[0], h - pa[1]}, RasterPoint{pb[0], h - pb[1]},
                           w, h, [&](int x, int row, double l0, double l1, double l2) {
                             const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(w) +
                                                   static_cast<std::size_t>(x);
                             if (!d.kept[i]) return;
                             const auto* p = px + 4 * i;
                             L += l0 * l0;
                             for (int q = 0; q < 3; ++q) {
                               const double rest = static_cast<double>(p[q]) - l1 * ca[q] - l2 * cb[q];
                               B[q] += l0 * rest;
                               R += rest * rest;
                             }
                           });
      }
      out.error = R;
      for (int q = 0; q < 3; ++q) {
        out.c[q] = L > 0 ? B[q] / L : vc[4 * static_cast<std::size_t>(v) + static_cast<std::size_t>(q)];
        if (L > 0) out.error -= B[q] * B[q] / L;
      }
      return out;
    };
    static constexpr double kDir[8][2] = {{1, 0},
                                          {-1, 0},
                                          {0, 1},
                                          {0, -1},
                                          {0.7071067811865476, 0.7071067811865476},
                                          {-0.7071067811865476, 0.7071067811865476},
                                          {0.7071067811865476, -0.7071067811865476},
                                          {-0.7071067811865476, -0.7071067811865476}};
    // A star reproduced to within a small fraction of a channel unit has nothing to gain.
    constexpr double kExactError = 0.25;
    std::vector<std::uint8_t> active(nv, 1);
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      check_cancel(cancel);
      std::size_t moved = 0;
      for (std::size_t v = 0; v < nv; ++v) {
        if (fixed[v] || star.offsets[v] == star.offsets[v + 1]) continue;
        double* pv = &mesh.points[2 * v];
        double shortest = HUGE_VAL;
        for (std::int64_t s = star.offsets[v]; s < star.offsets[v + 1]; ++s) {
          const Index* t = mesh.cells.data() + 3 * static_cast<std::size_t>(star.cells[static_cast<std::size_t>(s)]);
          for (int k = 0; k < 3; ++k) {
            if (t[k] == static_cast<Index>(v)) continue;
            const double* q = &mesh.points[2 * static_cast<std::size_t>(t[k])];
            shortest = std::min(shortest, std::hypot(q[0] - pv[0], q[1] - pv[1]));
          }
        }
        if (!active[v]) continue;
        active[v] = 0;
        Fit best = fit(static_cast<Index>(v), pv, false);
        const double start = best.error;
        if (!(start > kExactError)) continue;
        double at[2] = {pv[0], pv[1]};
        for (double step = std::min(kFirstStep, shortest / 3.0); step >= kLastStep; step *= 0.5) {
          bool improved = true;
          for (int round = 0; round < 4 && improved; ++round) {
            improved = false;
            double best_at[2] = {at[0], at[1]};
            for (const auto& dir : kDir) {
              const double candidate[2] = {at[0] + step * dir[0], at[1] + step * dir[1]};
              const Fit f = fit(static_cast<Index>(v), candidate, true);
              if (f.error < best.error - 1e-9 * (1.0 + best.error)) {
                best = f;
                best_at[0] = candidate[0], best_at[1] = candidate[1];
                improved = true;
              }
            }
            at[0] = best_at[0], at[1] = best_at[1];
          }
        }
        if (best.error < start - 1e-6 * (1.0 + start)) {
          pv[0] = at[0], pv[1] = at[1];
          for (int q = 0; q < 3; ++q) vc[4 * v + static_cast<std::size_t>(q)] = best.c[q];
          ++moved;
          for (std::int64_t s = star.offsets[v]; s < star.offsets[v + 1]; ++s)
            for (int k = 0; k < 3; ++k)
              active[static_cast<std::size_t>(
                  mesh.cells[3 * static_cast<std::size_t>(star.cells[static_cast<std::size_t>(s)]) +
                             static_cast<std::size_t>(k)])] = 1;
        }
      }
      moves += moved;
      if (moved == 0) break;
    }
  });
  return moves;
}

}  // namespace

ImageMeshResult mesh_error_driven_quality(const Image& image, const PixelDomain& domain, const GreedyInserter& greedy,
                                          const ImageMeshParams& params, const engines::CancelFlag* cancel,
                                          Progress* progress, std::vector<std::uint8_t>* mask_out) {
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
    std::sort(worst.begin(), worst.end(), [](const Worst& a, const Worst& b) {
      return a.error > b.error || (a.error == b.error && a.pixel < b.pixel);
    });
    const std::size_t v = current.report.vertices;
    std::size_t count = std::max<std::size_t>(16, v / kRoundGrowth);
    if (budget) {
      const double grown = std::max(0.0, static_cast<double>(v) - static_cast<double>(first_vertices));
      const double per_pixel = order.empty() ? 1.0 : std::max(1.0, grown / static_cast<double>(order.size()));
      count = std::min(count, std::max<std::size_t>(
                                  1, static_cast<std::size_t>(static_cast<double>(params.vertices - v) / per_pixel)));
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
    progress_set(progress, budget ? 0.8 * std::min(1.0, static_cast<double>(current.report.vertices) /
                                                            static_cast<double>(params.vertices))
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
    result.report.warnings.push_back(
        "the target of " + detail::fixed_text(params.psnr_db) +
        " dB is not reachable under the quality bounds: every pixel is a vertex or reproduced, at " +
        detail::fixed_text(result.report.fidelity.psnr_db) + " dB");
  } else {
    result = std::move(current);
    lo = hi = detail::fewest_reaching(lo, hi, params.psnr_db, kPsnrSearchTolerance, make, result);
  }
  // Vertex positions and flips of the chosen mesh, keeping the bounds, then its colours fitted
  // again; again from there while that gains (at most kPolishRounds times).
  auto polish = [&](ImageMeshResult& r, std::size_t prefix) {
    const auto polish_start = std::chrono::steady_clock::now();
    set_prefix(prefix);
    const std::unordered_set<std::uint64_t> constrained =
        constrained_edges(r.mesh, remesh_request(image, domain, mask, remesh));
    std::size_t total_moves = 0, total_flips = 0;
    const engines::MeshReport engine = r.report.engine;
    for (int round = 0; round < kPolishRounds; ++round) {
      Mesh mesh = r.mesh;
      const std::size_t moves = quality_smoothing(image, domain, mesh, params.remesh.min_angle, params.remesh.max_area,
                                                  constrained, kSmoothingSweeps, cancel);
      const std::size_t flips =
          quality_flips(image, domain, mesh, params.remesh.min_angle, params.remesh.max_area, constrained, cancel);
      if (moves == 0 && flips == 0) break;
      mesh.vertex_attributes.clear();
      mesh.cell_attributes.clear();
      ImageMeshResult next = colour_image_mesh(image, domain, mask, remesh, std::move(mesh), engine, cancel, nullptr);
      // (Fitting the colours again to the new triangles can lose what the round gained.)
      if (!(next.report.fidelity.psnr_db > r.report.fidelity.psnr_db)) break;
      next.report.input_points = r.report.input_points;
      next.report.constraints = r.report.constraints;
      next.report.warnings = r.report.warnings;
      r = std::move(next);
      total_moves += moves;
      total_flips += flips;
    }
    if (total_moves + total_flips > 0)
      r.report.engine.options += "; vertex positions optimised and data-dependent edge flips, keeping the bounds (" +
                                 std::to_string(total_moves) + " moves, " + std::to_string(total_flips) + " flips)";
    r.report.engine.seconds =
        engine.seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - polish_start).count();
    r.report.times.remesh = r.report.engine.seconds;
  };
  if (params.flips) {
    const double plain = result.report.fidelity.psnr_db;
    polish(result, lo);
    // For a target: the polish gained `gain` dB at this prefix, so a smaller prefix may reach the
    // target once polished. Polished meshes are tried (at most kPolishSearch, stopping within
    // kPsnrSearchTolerance): while none below falls short, the plain meshes' search for the
    // target less the gain of the smallest reaching one; then interpolation of the PSNR against
    // the prefix between the polished meshes that bracket the target.
    if (!budget && reached(result) && result.report.fidelity.psnr_db > plain &&
        std::isfinite(result.report.fidelity.psnr_db) && lo > 0) {
      std::size_t high_n = lo, low_n = 0;
      double high_db = result.report.fidelity.psnr_db, low_db = 0.0, high_gain = high_db - plain;
      bool low_known = false;
      for (int step = 0; step < kPolishSearch; ++step) {
        const std::size_t gap = high_n - low_n;
        if (gap <=
            std::max<std::size_t>(8, static_cast<std::size_t>(kPsnrSearchTolerance * static_cast<double>(high_n))))
          break;
        std::size_t n = 0;
        ImageMeshResult m;
        if (!low_known) {
          const double easier = params.psnr_db - high_gain;
          m = make(low_n);
          n = low_n;
          if (m.report.fidelity.psnr_db < easier) {
            m = make(high_n);
            n = detail::fewest_reaching(low_n, high_n, easier, kPsnrSearchTolerance, make, m);
          }
        } else {
          const double t =
              high_db > low_db ? std::clamp((params.psnr_db - low_db) / (high_db - low_db), 0.125, 0.875) : 0.5;
          n = low_n + std::clamp<std::size_t>(static_cast<std::size_t>(t * static_cast<double>(gap)), 1, gap - 1);
          m = make(n);
        }
        if (n >= high_n) break;
        const double m_plain = m.report.fidelity.psnr_db;
        polish(m, n);
        if (reached(m)) {
          // (A smaller prefix can have more vertices, Steiner points counted: the search ends
          // with the mesh it has.)
          if (m.report.vertices > result.report.vertices) break;
          high_n = n, high_db = m.report.fidelity.psnr_db, high_gain = high_db - m_plain;
          result = std::move(m);
        } else {
          low_n = n, low_db = m.report.fidelity.psnr_db, low_known = true;
        }
      }
      lo = hi = high_n;
    }
  }
  if (budget && exhausted && result.report.vertices < params.vertices)
    result.report.warnings.push_back(std::isinf(result.report.fidelity.psnr_db)
                                         ? "the image is reproduced exactly with " +
                                               std::to_string(result.report.vertices) +
                                               " vertices under the quality bounds; the budget of " +
                                               std::to_string(params.vertices) + " is not needed"
                                         : "every pixel that the quality mesh reproduces worst is a vertex already (" +
                                               detail::fixed_text(result.report.fidelity.psnr_db) + " dB with " +
                                               std::to_string(result.report.vertices) + " vertices); the budget of " +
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
