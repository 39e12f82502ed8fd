// Polish of an image's quality mesh within its bounds: data-dependent edge flips and vertex-position
// optimisation (quality_polish.h).
#include "core/image/quality_polish.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "core/errors.h"
#include "core/measures.h"
#include "core/image/raster.h"
#include "core/image/stage_support.h"
#include "core/topology.h"

namespace amesh::image::detail {
namespace {

// The position search: the first step at most this many pixels (a third of the shortest edge
// otherwise), halved down to the last.
constexpr double kFirstStep = 2.0;
constexpr double kLastStep = 1.0 / 16.0;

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
}  // namespace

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
namespace {

// The vertices a move may not take: those of constrained edges and of border edges (one cell only).
std::vector<std::uint8_t> fixed_vertices(const Mesh& mesh, const std::unordered_set<std::uint64_t>& constrained) {
  std::vector<std::uint8_t> fixed(mesh.vertex_count(), 0);
  std::unordered_map<std::uint64_t, int> uses;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c)
    for (int k = 0; k < 3; ++k)
      ++uses[edge_key(mesh.cells[3 * c + static_cast<std::size_t>(k)],
                      mesh.cells[3 * c + static_cast<std::size_t>((k + 1) % 3)])];
  for (const auto& [key, n] : uses)
    if (n != 2 || constrained.count(key)) fixed[key >> 32] = fixed[key & 0xffffffffu] = 1;
  return fixed;
}

// The shortest edge from vertex v to its star's other vertices.
double shortest_edge(const Mesh& mesh, const VertexCells& star, std::size_t v) {
  const double* pv = &mesh.points[2 * v];
  double shortest = HUGE_VAL;
  for (std::int64_t s = star.offsets[v]; s < star.offsets[v + 1]; ++s) {
    const Index* t = mesh.cells.data() + 3 * static_cast<std::size_t>(star.cells[static_cast<std::size_t>(s)]);
    for (int k = 0; k < 3; ++k) {
      if (t[k] == static_cast<Index>(v)) continue;
      const double* q = &mesh.points[2 * static_cast<std::size_t>(t[k])];
      shortest = std::min(shortest, std::hypot(q[0] - pv[0], q[1] - pv[1]));
    }
  }
  return shortest;
}

// The star of a vertex against the image with that vertex moved: the least squared error over the
// vertex's own colour (its neighbours' colours fixed: E = R - B^2 / L per channel) and that colour.
struct Fit {
  double error = HUGE_VAL;
  double c[3] = {0, 0, 0};
};

template <class T>
struct StarFit {
  const T* px;
  const PixelDomain& d;
  const Mesh& mesh;
  const VertexCells& star;
  const std::vector<double>& vc;
  int w, h;
  double min_angle, max_area;

  // The fit of v's star with v at `at`; with `check`, HUGE_VAL when a triangle would break the
  // bounds (a triangle below them already may not get worse).
  Fit operator()(Index v, const double* at, bool check) const {
    Fit out;
    double L = 0.0, B[3] = {0, 0, 0}, R = 0.0;
    const double* vp = at;
    for (std::int64_t s = star.offsets[static_cast<std::size_t>(v)]; s < star.offsets[static_cast<std::size_t>(v) + 1];
         ++s) {
      const Index* t = mesh.cells.data() + 3 * static_cast<std::size_t>(star.cells[static_cast<std::size_t>(s)]);
      int k = 0;
      while (t[k] != v) ++k;
      const Index a = t[(k + 1) % 3], b = t[(k + 2) % 3];
      const double* pa = &mesh.points[2 * static_cast<std::size_t>(a)];
      const double* pb = &mesh.points[2 * static_cast<std::size_t>(b)];
      if (check && !keeps_star_bounds(&mesh.points[2 * static_cast<std::size_t>(v)], vp, pa, pb)) return out;
      const double* ca = vc.data() + 4 * static_cast<std::size_t>(a);
      const double* cb = vc.data() + 4 * static_cast<std::size_t>(b);
      rasterize_triangle(RasterPoint{vp[0], h - vp[1]}, RasterPoint{pa[0], h - pa[1]}, RasterPoint{pb[0], h - pb[1]}, w,
                         h, [&](int x, int row, double l0, double l1, double l2) {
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
  }

  // Whether triangle (moved, a, b), `was` the moved vertex's old place, keeps the bounds.
  bool keeps_star_bounds(const double* was_at, const double* moved, const double* pa, const double* pb) const {
    const TriangleShape now = shape_of(moved, pa, pb);
    const TriangleShape was = shape_of(was_at, pa, pb);
    if (!(now.area > 0)) return false;
    if (now.min_angle < std::min(min_angle, was.min_angle)) return false;
    if (max_area > 0 && now.area > std::max(max_area, was.area)) return false;
    return true;
  }
};

// The pattern search for v from `at` (eight directions, the step halved from `first` down to
// kLastStep): updates `at` and `best` to the least error found.
template <class T>
void search_position(const StarFit<T>& fit, Index v, double first, double at[2], Fit& best) {
  static constexpr double kDir[8][2] = {{1, 0},
                                        {-1, 0},
                                        {0, 1},
                                        {0, -1},
                                        {0.7071067811865476, 0.7071067811865476},
                                        {-0.7071067811865476, 0.7071067811865476},
                                        {0.7071067811865476, -0.7071067811865476},
                                        {-0.7071067811865476, -0.7071067811865476}};
  for (double step = first; step >= kLastStep; step *= 0.5) {
    bool improved = true;
    for (int round = 0; round < 4 && improved; ++round) {
      improved = false;
      double best_at[2] = {at[0], at[1]};
      for (const auto& dir : kDir) {
        const double candidate[2] = {at[0] + step * dir[0], at[1] + step * dir[1]};
        const Fit f = fit(v, candidate, true);
        if (f.error < best.error - 1e-9 * (1.0 + best.error)) {
          best = f;
          best_at[0] = candidate[0], best_at[1] = candidate[1];
          improved = true;
        }
      }
      at[0] = best_at[0], at[1] = best_at[1];
    }
  }
}

}  // namespace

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
  const std::vector<std::uint8_t> fixed = fixed_vertices(mesh, constrained);
  // A star reproduced to within a small fraction of a channel unit has nothing to gain.
  constexpr double kExactError = 0.25;
  std::size_t moves = 0;
  image.for_pixels([&](const auto* px) {
    const StarFit<std::remove_cv_t<std::remove_reference_t<decltype(*px)>>> fit{
        px, d, mesh, star, vc, image.width, image.height, min_angle, max_area};
    std::vector<std::uint8_t> active(nv, 1);
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      check_cancel(cancel);
      std::size_t moved = 0;
      for (std::size_t v = 0; v < nv; ++v) {
        if (fixed[v] || star.offsets[v] == star.offsets[v + 1] || !active[v]) continue;
        active[v] = 0;
        double* pv = &mesh.points[2 * v];
        Fit best = fit(static_cast<Index>(v), pv, false);
        const double start = best.error;
        if (!(start > kExactError)) continue;
        double at[2] = {pv[0], pv[1]};
        search_position(fit, static_cast<Index>(v), std::min(kFirstStep, shortest_edge(mesh, star, v) / 3.0), at, best);
        if (!(best.error < start - 1e-6 * (1.0 + start))) continue;
        pv[0] = at[0], pv[1] = at[1];
        for (int q = 0; q < 3; ++q) vc[4 * v + static_cast<std::size_t>(q)] = best.c[q];
        ++moved;
        for (std::int64_t s = star.offsets[v]; s < star.offsets[v + 1]; ++s)
          for (int k = 0; k < 3; ++k)
            active[static_cast<std::size_t>(
                mesh.cells[3 * static_cast<std::size_t>(star.cells[static_cast<std::size_t>(s)]) +
                           static_cast<std::size_t>(k)])] = 1;
      }
      moves += moved;
      if (moved == 0) break;
    }
  });
  return moves;
}

}  // namespace amesh::image::detail
