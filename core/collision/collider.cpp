// The collider: the tree over B, the walk from the previous step's answers, and one step's
// counts under the vertex or the overlap rule (collision.h: Collider).
#include "core/collision/collision.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/parallel.h"
#include "core/predicates.h"
#include "core/topology.h"

namespace amesh::collision {

using predicates::orient2d;
using predicates::orient3d;
using predicates::point_in_tet;
using predicates::point_in_triangle;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

using detail::mesh_kind;

// The working dimension of a pair and the checks of what the tests support.
int pair_dimension(const Mesh& a, const Mesh& b, const Options& options) {
  for (const Mesh* m : {&a, &b}) {
    const char* name = m == &a ? "A" : "B";
    if (m->dimension != 2 && m->dimension != 3)
      throw InvalidMeshError(std::string("collision: mesh ") + name + " is not in R^2 or R^3");
    if (m->cell_dimension != 2 && m->cell_dimension != 3)
      throw InvalidMeshError(std::string("collision: mesh ") + name + " has " + mesh_kind(*m) +
                             "; the tests need triangles or tetrahedra");
  }
  const int d = std::max(a.dimension, b.dimension);
  if (options.mode == Mode::Vertex && b.cell_dimension != d) {
    throw InvalidMeshError(
        "collision: vertex mode needs a mesh B that fills its space (tetrahedra in R^3, triangles in R^2); B has " +
            mesh_kind(b) + ": a vertex of A can only lie on such cells, never strictly inside",
        Remedy::TetrahedraliseB);
  }
  return d;
}

// Mesh points as x, y, z triples (z = 0 in 2D).
std::vector<double> points3(const Mesh& m) {
  const std::size_t n = m.vertex_count();
  std::vector<double> out(3 * n, 0.0);
  const auto d = static_cast<std::size_t>(m.dimension);
  for (std::size_t v = 0; v < n; ++v)
    for (std::size_t k = 0; k < d; ++k) out[3 * v + k] = m.points[d * v + k];
  return out;
}

// A's vertices mapped by `rel` into B's frame, as triples; z forced to 0 in a 2D pair.
void map_points(const Mesh& a, const Transform& rel, int d, std::vector<double>& out) {
  const std::size_t n = a.vertex_count();
  out.resize(3 * n);
  const auto da = static_cast<std::size_t>(a.dimension);
  const bool identity = rel.is_identity();
  parallel_for_chunks(
      n,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
          std::array<double, 3> p{a.points[da * v], a.points[da * v + 1], da == 3 ? a.points[da * v + 2] : 0.0};
          if (!identity) p = rel.apply(p);
          out[3 * v] = p[0];
          out[3 * v + 1] = p[1];
          out[3 * v + 2] = d == 2 ? 0.0 : p[2];
        }
      },
      65536);
}

// Where `p` lies in cell `c` of a space-filling mesh (points as triples `pts`, cell orientation
// `sign`, non-zero): point_in_tet or point_in_triangle.
int point_in_cell(const Mesh& m, const std::vector<double>& pts, std::size_t c, int sign, const double* p) {
  const auto k = static_cast<std::size_t>(m.vertices_per_cell());
  const Index* v = m.cells.data() + c * k;
  auto at = [&](int i) { return pts.data() + 3 * static_cast<std::size_t>(v[i]); };
  return k == 4 ? point_in_tet(p, at(0), at(1), at(2), at(3), sign) : point_in_triangle(p, at(0), at(1), at(2), sign);
}

// The exact orientation of every cell of a space-filling mesh (0: degenerate).
std::vector<std::int8_t> cell_signs(const Mesh& m, const std::vector<double>& pts) {
  const std::size_t n = m.cell_count();
  const auto k = static_cast<std::size_t>(m.vertices_per_cell());
  std::vector<std::int8_t> sign(n);
  parallel_for_chunks(n, [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c) {
      const Index* v = m.cells.data() + c * k;
      auto at = [&](int i) { return pts.data() + 3 * static_cast<std::size_t>(v[i]); };
      sign[c] = static_cast<std::int8_t>(k == 4 ? orient3d(at(0), at(1), at(2), at(3)) : orient2d(at(0), at(1), at(2)));
    }
  });
  return sign;
}

// The counts of a result whose `tagged` holds 2 for cells the vertex rule tagged, 1 for the
// others tagged; afterwards every tagged cell holds 1.
void finish_counts(StepResult& out) {
  for (std::uint8_t& t : out.tagged) {
    if (t == 2) ++out.vertex_rule_count;
    if (t) {
      t = 1;
      ++out.tagged_count;
    }
  }
  for (std::uint8_t i : out.involved) out.involved_count += i;
  for (Index h : out.holder) out.vertices_inside += h >= 0;
}

}  // namespace

std::string detail::mesh_kind(const Mesh& m) {
  return std::string(cell_kind_plural(m.cell_dimension)) + " in R^" + std::to_string(m.dimension);
}

struct Collider::Impl {
  int d = 3;
  std::vector<double> b_points;     // B's vertices as triples
  std::vector<std::int8_t> b_sign;  // orientation of each cell of B (p = d), 0 when degenerate
  std::vector<Index> b_neighbours;  // across face i (opposite vertex i), -1 on the boundary
  std::vector<double> a_points;     // A's vertices in B's frame, per run
  std::vector<Index> hints;         // per vertex of A: where the last search ended
  std::array<double, 6> b_box{};

  const double* bp(Index v) const { return b_points.data() + 3 * static_cast<std::size_t>(v); }
};

Collider::Collider(const Mesh& a, const Mesh& b, Options options, Progress* progress)
    : a_(a), b_(b), options_(options), impl_(std::make_unique<Impl>()) {
  const auto t0 = Clock::now();
  validate(a, "mesh A");
  validate(b, "mesh B");
  impl_->d = pair_dimension(a, b, options);
  progress_stage(progress, "building the tree over B");
  impl_->b_points = points3(b);
  tree_ = CellTree(b);
  impl_->b_box = tree_.bounds();
  if (b.cell_dimension == impl_->d) {
    progress_stage(progress, "orienting B's cells");
    impl_->b_sign = cell_signs(b, impl_->b_points);
    progress_stage(progress, "finding B's cell neighbours");
    impl_->b_neighbours = cell_neighbours(b);
  }
  impl_->hints.assign(a.vertex_count(), -1);
  build_seconds_ = seconds_since(t0);
}

Collider::~Collider() = default;

Index Collider::locate(const double* p, Index hint) const {
  const Impl& m = *impl_;
  if (m.b_sign.empty()) return -1;  // B does not fill its space
  const bool contact = options_.contact;
  const auto k = static_cast<std::size_t>(b_.vertices_per_cell());
  auto inside = [&](Index c) {
    const int sign = m.b_sign[static_cast<std::size_t>(c)];
    return sign == 0 ? 0 : point_in_cell(b_, m.b_points, static_cast<std::size_t>(c), sign, p);
  };
  const auto& box = m.b_box;
  if (p[0] < box[0] || p[0] > box[3] || p[1] < box[1] || p[1] > box[4] || p[2] < box[2] || p[2] > box[5]) return -1;
  if (hint >= 0) {
    // Visibility walk: leave the cell through a face that has the point on its far side.
    Index c = hint;
    for (int step = 0; step < 48; ++step) {
      const Index* v = b_.cells.data() + static_cast<std::size_t>(c) * k;
      const int sign = m.b_sign[static_cast<std::size_t>(c)];
      if (sign == 0) break;
      int exit_face = -1;
      bool on_boundary = false;
      const int faces = m.d + 1;
      for (int f0 = 0; f0 < faces; ++f0) {
        const int f = (f0 + step) % faces;  // rotate the start so that a walk cannot cycle
        const double* q[4];
        for (int i = 0; i < faces; ++i) q[i] = i == f ? p : m.bp(v[i]);
        const int s = (m.d == 3 ? orient3d(q[0], q[1], q[2], q[3]) : orient2d(q[0], q[1], q[2])) * sign;
        if (s < 0) {
          exit_face = f;
          break;
        }
        on_boundary |= s == 0;
      }
      if (exit_face < 0) {
        // The closed cell holds the point. Strictly inside, or on its boundary: then no cell of a
        // valid B holds it strictly.
        if (!on_boundary || contact) return c;
        return -1;
      }
      const Index next = m.b_neighbours[static_cast<std::size_t>(c) * k + static_cast<std::size_t>(exit_face)];
      if (next < 0) break;  // left B here; B may be non-convex: ask the tree
      c = next;
    }
  }
  Index found = -1;
  tree_.visit_point(p, [&](Index c) {
    const int r = inside(c);
    if (r == 2 || (r == 1 && contact)) {
      found = c;
      return false;
    }
    return true;
  });
  return found;
}

namespace {

// Spreads the low 21 bits of v to every third bit.
std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

std::vector<Index> Collider::locate_all(const double* points, std::size_t count) const {
  const auto& box = impl_->b_box;
  double scale[3];
  for (int k = 0; k < 3; ++k) {
    const double extent = box[static_cast<std::size_t>(3 + k)] - box[static_cast<std::size_t>(k)];
    scale[k] = extent > 0 ? 2097151.0 / extent : 0.0;
  }
  // Counting sort by the leading 21 bits of the Morton code (a 128^3 grid over B's box): points
  // of one grid cell are next to each other, which is all the walks need.
  constexpr int kBits = 21;
  std::vector<std::uint32_t> key(count);
  parallel_for_chunks(
      count,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
          std::uint64_t code = 0;
          for (int k = 0; k < 3; ++k) {
            const double t =
                std::clamp((points[3 * i + static_cast<std::size_t>(k)] - box[static_cast<std::size_t>(k)]) * scale[k],
                           0.0, 2097151.0);
            code |= spread_bits(static_cast<std::uint64_t>(t)) << k;
          }
          key[i] = static_cast<std::uint32_t>(code >> (63 - kBits));
        }
      },
      65536);
  std::vector<std::uint32_t> start((std::size_t{1} << kBits) + 1, 0);
  for (std::uint32_t k : key) ++start[k + 1];
  for (std::size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
  std::vector<std::uint32_t> order(count);
  for (std::size_t i = 0; i < count; ++i) order[start[key[i]]++] = static_cast<std::uint32_t>(i);
  std::vector<Index> out(count, -1);
  parallel_for_chunks(
      count,
      [&](std::size_t begin, std::size_t end) {
        Index hint = -1;
        for (std::size_t j = begin; j < end; ++j) {
          const std::size_t i = order[j];
          const Index c = locate(points + 3 * i, hint);
          out[i] = c;
          if (c >= 0) hint = c;
        }
      },
      16384);
  return out;
}

void Collider::locate_vertices(StepResult& out, Progress* progress, const std::function<bool()>& cancelled) {
  Impl& m = *impl_;
  const std::size_t na = a_.vertex_count();
  Progress part = progress_part(progress, 0.0, 0.5);
  progress_stage(&part, "locating A's vertices in B");
  std::atomic<std::size_t> done{0};
  parallel_for_chunks(
      na,
      [&](std::size_t begin, std::size_t end) {
        if (cancelled()) return;
        for (std::size_t v = begin; v < end; ++v) {
          const Index h = locate(m.a_points.data() + 3 * v, m.hints[v]);
          out.holder[v] = h;
          if (h >= 0) m.hints[v] = h;
        }
        if (progress) part.set(done.fetch_add(end - begin) + (end - begin), na);
      },
      4096);
}

void Collider::tag_cell(std::size_t c, StepResult& out) const {
  const Impl& m = *impl_;
  const auto ka = static_cast<std::size_t>(a_.vertices_per_cell());
  const auto kb = static_cast<std::size_t>(b_.vertices_per_cell());
  const Index* v = a_.cells.data() + c * ka;
  bool hit = false;
  for (std::size_t i = 0; i < ka; ++i) {
    const Index h = out.holder[static_cast<std::size_t>(v[i])];
    if (h >= 0) {
      hit = true;
      std::atomic_ref<std::uint8_t>(out.involved[static_cast<std::size_t>(h)]).store(1, std::memory_order_relaxed);
    }
  }
  if (hit) {
    out.tagged[c] = 2;  // 2: tagged by the vertex rule
    return;
  }
  if (options_.mode != Mode::Overlap) return;
  double ac[12], bc[12];
  double lo[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                  std::numeric_limits<double>::infinity()};
  double hi[3] = {-lo[0], -lo[0], -lo[0]};
  for (std::size_t i = 0; i < ka; ++i) {
    const double* p = m.a_points.data() + 3 * static_cast<std::size_t>(v[i]);
    for (int k = 0; k < 3; ++k) {
      ac[3 * i + static_cast<std::size_t>(k)] = p[k];
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  }
  const auto& box = m.b_box;
  if (lo[0] > box[3] || hi[0] < box[0] || lo[1] > box[4] || hi[1] < box[1] || lo[2] > box[5] || hi[2] < box[2]) return;
  const int pa = a_.cell_dimension, pb = b_.cell_dimension;
  tree_.visit_box(lo, hi, [&](Index bcell) {
    const Index* w = b_.cells.data() + static_cast<std::size_t>(bcell) * kb;
    for (std::size_t i = 0; i < kb; ++i) std::copy_n(m.bp(w[i]), 3, bc + 3 * i);
    if (simplices_overlap(ac, pa, bc, pb, m.d, options_.contact)) {
      out.tagged[c] = 1;
      std::atomic_ref<std::uint8_t>(out.involved[static_cast<std::size_t>(bcell)]).store(1, std::memory_order_relaxed);
    }
    return true;
  });
}

StepResult Collider::run(const Transform& b_placement, const Transform& a_placement, Progress* progress) {
  const auto t0 = Clock::now();
  Impl& m = *impl_;
  const Transform rel = b_placement.inverse() * a_placement;
  map_points(a_, rel, m.d, m.a_points);
  const std::size_t ca = a_.cell_count();
  StepResult out;
  out.tagged.assign(ca, 0);
  out.involved.assign(b_.cell_count(), 0);
  out.holder.assign(a_.vertex_count(), -1);
  std::atomic<bool> stop{false};
  const std::function<bool()> cancelled = [&] {
    if (progress && progress->cancelled()) stop = true;
    return stop.load(std::memory_order_relaxed);
  };
  // 1. Where each vertex of A lies in B.
  if (!m.b_sign.empty()) {
    locate_vertices(out, progress, cancelled);
    if (stop) throw Cancelled();
  }
  // 2. Cells of A: the vertex rule, then (overlap mode) the exact test against the cells of B
  // near the cells that no vertex tags.
  Progress part = progress_part(progress, 0.5, 1.0);
  progress_stage(&part, options_.mode == Mode::Overlap ? "testing A's cells against B" : "tagging A's cells");
  std::atomic<std::size_t> done{0};
  parallel_for_chunks(
      ca,
      [&](std::size_t begin, std::size_t end) {
        if (cancelled()) return;
        for (std::size_t c = begin; c < end; ++c) tag_cell(c, out);
        if (progress) part.set(done.fetch_add(end - begin) + (end - begin), ca);
      },
      2048);
  if (stop) throw Cancelled();
  finish_counts(out);
  out.seconds = seconds_since(t0);
  return out;
}

StepResult brute_force(const Mesh& a, const Mesh& b, const Options& options, const Transform& b_placement,
                       const Transform& a_placement, const CancelFlag* cancel) {
  validate(a, "mesh A");
  validate(b, "mesh B");
  const int d = pair_dimension(a, b, options);
  std::vector<double> ap, bp = points3(b);
  map_points(a, b_placement.inverse() * a_placement, d, ap);
  const std::size_t na = a.vertex_count(), ca = a.cell_count(), cb = b.cell_count();
  const auto ka = static_cast<std::size_t>(a.vertices_per_cell());
  const auto kb = static_cast<std::size_t>(b.vertices_per_cell());
  StepResult out;
  out.tagged.assign(ca, 0);
  out.involved.assign(cb, 0);
  out.holder.assign(na, -1);
  auto bvert = [&](std::size_t c, std::size_t i) {
    return bp.data() + 3 * static_cast<std::size_t>(b.cells[c * kb + i]);
  };
  std::atomic<bool> stop{false};
  if (b.cell_dimension == d) {
    const std::vector<std::int8_t> sign = cell_signs(b, bp);
    parallel_for_chunks(
        na,
        [&](std::size_t begin, std::size_t end) {
          for (std::size_t v = begin; v < end; ++v) {
            if (cancel && cancel->load(std::memory_order_relaxed)) {
              stop = true;
              return;
            }
            const double* p = ap.data() + 3 * v;
            for (std::size_t c = 0; c < cb; ++c) {
              if (sign[c] == 0) continue;
              const int r = point_in_cell(b, bp, c, sign[c], p);
              if (r == 2 || (r == 1 && options.contact)) {
                out.holder[v] = static_cast<Index>(c);
                break;
              }
            }
          }
        },
        64);
  }
  if (stop) throw Cancelled();
  parallel_for_chunks(
      ca,
      [&](std::size_t begin, std::size_t end) {
        double ac[12], bc[12];
        for (std::size_t c = begin; c < end; ++c) {
          if (cancel && cancel->load(std::memory_order_relaxed)) {
            stop = true;
            return;
          }
          for (std::size_t i = 0; i < ka; ++i) {
            const Index h = out.holder[static_cast<std::size_t>(a.cells[c * ka + i])];
            if (h >= 0) {
              out.tagged[c] = 2;
              std::atomic_ref<std::uint8_t>(out.involved[static_cast<std::size_t>(h)])
                  .store(1, std::memory_order_relaxed);
            }
          }
          if (options.mode != Mode::Overlap) continue;
          for (std::size_t i = 0; i < ka; ++i)
            std::copy_n(ap.data() + 3 * static_cast<std::size_t>(a.cells[c * ka + i]), 3, ac + 3 * i);
          for (std::size_t bcell = 0; bcell < cb; ++bcell) {
            for (std::size_t i = 0; i < kb; ++i) std::copy_n(bvert(bcell, i), 3, bc + 3 * i);
            if (simplices_overlap(ac, a.cell_dimension, bc, b.cell_dimension, d, options.contact)) {
              if (!out.tagged[c]) out.tagged[c] = 1;
              std::atomic_ref<std::uint8_t>(out.involved[bcell]).store(1, std::memory_order_relaxed);
            }
          }
        }
      },
      64);
  if (stop) throw Cancelled();
  finish_counts(out);
  return out;
}

}  // namespace amesh::collision
