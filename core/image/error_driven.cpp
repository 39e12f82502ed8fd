#include "core/image/error_driven.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>

#include "core/errors.h"
#include "core/progress.h"
#include "core/image/image_mesher.h"
#include "core/image/raster.h"
#include "core/image/stage_support.h"

namespace amesh::image {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
struct FaceInfo {
  std::uint64_t stamp = 0;  // changes whenever the face is made; 0 for faces never scanned
};
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<std::array<float, 3>, Kernel>;
using FaceBase =
    CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel, CGAL::Constrained_triangulation_face_base_2<Kernel>>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using Face = Cdt::Face_handle;
using Point = Kernel::Point_2;

// A face's worst pixel. Entries of faces remade since are skipped when they come up.
struct Candidate {
  float error;
  std::uint32_t pixel;
  std::uint64_t stamp;
  Face face;
  bool operator<(const Candidate& o) const { return error < o.error || (error == o.error && pixel > o.pixel); }
};

// Below this squared RGB error (a hundredth of a level) a pixel counts as reproduced.
constexpr float kReproduced = 1e-4f;
// The least lowering of two faces' squared error that makes a data-dependent flip worth it.
constexpr double kMinGain = 1e-6;

}  // namespace

struct GreedyInserter::State {
  const Image& image;
  const PixelDomain& domain;
  bool holes = false;
  int w = 0, h = 0;
  Cdt cdt;
  std::vector<std::uint8_t> initial_mask;
  Plc outline;  // the boundary triangulation's input
  std::size_t initial = 0;
  std::vector<std::uint32_t> order;
  // Per pixel: the current squared RGB error, -1 for pixels no domain face has covered yet.
  std::vector<float> error;
  double total = 0.0;
  std::vector<double> totals;  // total after each insertion (totals[k]: initial + k + 1 vertices)
  double initial_total = 0.0;
  std::size_t compared = 0;
  std::uint64_t next_stamp = 1;
  std::priority_queue<Candidate> queue;

  State(const Image& im, const PixelDomain& d, const ImageMeshParams& params)
      : image(im), domain(d), holes(params.remesh.mode == FillMode::Holes), w(d.width), h(d.height) {}

  std::array<float, 3> colour(std::size_t pixel) const {
    const Rgba c = image.at(static_cast<int>(pixel % static_cast<std::size_t>(w)),
                            static_cast<int>(pixel / static_cast<std::size_t>(w)));
    return {c[0], c[1], c[2]};
  }
  std::size_t pixel_at(const Point& p) const {
    const auto x = static_cast<std::size_t>(p.x() - 0.5), row = static_cast<std::size_t>(h - p.y() - 0.5);
    return row * static_cast<std::size_t>(w) + x;
  }
  // Whether a finite face lies in the domain: always in fill mode; in holes mode when its centroid
  // lies in a 2x2 block of kept pixels (the boundary runs along block edges, so a face is wholly
  // inside or outside).
  bool in_domain(Face f) const {
    if (!holes) return true;
    double cx = 0, cy = 0;
    for (int k = 0; k < 3; ++k) {
      cx += f->vertex(k)->point().x();
      cy += f->vertex(k)->point().y();
    }
    const double u = cx / 3 - 0.5, r = h - cy / 3 - 0.5;
    const int bx = static_cast<int>(std::floor(u)), br = static_cast<int>(std::floor(r));
    return bx >= 0 && br >= 0 && bx < w - 1 && br < h - 1 && domain.blocks[domain.block_index(bx, br)];
  }

  // Calls visit(i, e) for every kept pixel the closed face covers (a pixel on an edge counts for
  // both faces): i its index, e its squared RGB error against the linear interpolation of the
  // vertices' sampled colours.
  template <class T, class Visit>
  void for_face_errors(Face f, const T* px, Visit&& visit) const {
    RasterPoint p[3];
    const std::array<float, 3>* c[3];
    for (int k = 0; k < 3; ++k) {
      p[k] = {f->vertex(k)->point().x(), h - f->vertex(k)->point().y()};
      c[k] = &f->vertex(k)->info();
    }
    rasterize_spans(p[0], p[1], p[2], w, h, [&](int row, int x0, int x1, double l0, double l1, double d0, double d1) {
      const std::size_t base = static_cast<std::size_t>(row) * static_cast<std::size_t>(w);
      const std::uint8_t* kept = domain.kept.data() + base;
      const T* pix = px + 4 * base;
      double v[3], g[3];
      for (int k = 0; k < 3; ++k) {
        const double a = (*c[0])[k], b = (*c[1])[k], e = (*c[2])[k];
        v[k] = l0 * a + l1 * b + (1.0 - l0 - l1) * e;
        g[k] = d0 * (a - e) + d1 * (b - e);
      }
      for (int x = x0; x <= x1; ++x, v[0] += g[0], v[1] += g[1], v[2] += g[2]) {
        if (!kept[x]) continue;
        const T* q = pix + 4 * x;
        const double e0 = v[0] - q[0], e1 = v[1] - q[1], e2 = v[2] - q[2];
        visit(base + static_cast<std::size_t>(x), e0 * e0 + e1 * e1 + e2 * e2);
      }
    });
  }

  // Scans the pixels a new face covers: updates their errors and the total, queues its worst.
  template <class T>
  void scan(Face f, const T* px) {
    f->info().stamp = next_stamp++;
    if (!in_domain(f)) return;
    float worst = 0;
    std::uint32_t worst_pixel = 0;
    double change = 0;
    for_face_errors(f, px, [&](std::size_t i, double squared) {
      const float e = static_cast<float>(squared);
      const float old = error[i];
      if (old < 0) {
        ++compared;
        change += e;
      } else {
        change += static_cast<double>(e) - static_cast<double>(old);
      }
      error[i] = e;
      if (e > worst) {
        worst = e;
        worst_pixel = static_cast<std::uint32_t>(i);
      }
    });
    total += change;
    if (worst > kReproduced) queue.push({worst, worst_pixel, f->info().stamp, f});
  }

  // The boundary triangulation (points with their colours, constraints) into `t`.
  void build_outline(Cdt& t) const {
    std::vector<Cdt::Vertex_handle> handles(outline.point_count());
    Face hint;
    for (std::size_t k = 0; k < outline.point_count(); ++k) {
      handles[k] = t.insert(Point(outline.points[2 * k], outline.points[2 * k + 1]), hint);
      handles[k]->info() = colour(pixel_at(handles[k]->point()));
      hint = handles[k]->face();
    }
    for (std::size_t k = 0; 2 * k + 1 < outline.segments.size(); ++k) {
      const auto a = handles[static_cast<std::size_t>(outline.segments[2 * k])],
                 b = handles[static_cast<std::size_t>(outline.segments[2 * k + 1])];
      if (a != b) t.insert_constraint(a, b);
    }
  }

  // The squared RGB error over the kept pixels a face covers (closed: a pixel on an edge counts for
  // both faces), with the vertices' sampled colours.
  template <class T>
  double face_error(Face f, const T* px) const {
    double sum = 0;
    for_face_errors(f, px, [&](std::size_t, double squared) { sum += squared; });
    return sum;
  }

  // Data-dependent triangulation (Dyn, Levin & Rippa 1990; Yu, Morse & Sederberg 2001): flips of
  // unconstrained interior edges of convex quadrilaterals whenever the flip lowers the two faces'
  // error, until none does. Each flip lowers the sum of the faces' errors, so it ends.
  template <class T>
  std::size_t improve_by_flips(Cdt& t, const T* px, const engines::CancelFlag* cancel) const {
    using Vertex = Cdt::Vertex_handle;
    using Pair = std::pair<Vertex, Vertex>;
    // The result depends on the order of the flips, and CGAL's face numbering on how points were
    // located: edges are taken in the order of their vertices' pixels, so that the result does not.
    auto key = [&](const Pair& e) {
      const std::size_t u = pixel_at(e.first->point()), v = pixel_at(e.second->point());
      return std::pair{std::min(u, v), std::max(u, v)};
    };
    auto later_first = [&](const Pair& x, const Pair& y) { return key(x) > key(y); };
    std::vector<Pair> stack;
    for (auto e = t.finite_edges_begin(); e != t.finite_edges_end(); ++e)
      stack.emplace_back(e->first->vertex(t.cw(e->second)), e->first->vertex(t.ccw(e->second)));
    std::sort(stack.begin(), stack.end(), later_first);  // popped from the back: the smallest first
    std::size_t flips = 0, checked = 0;
    while (!stack.empty()) {
      if ((++checked & 4095) == 0) engines::check_cancel(cancel);
      const auto [b, c] = stack.back();
      stack.pop_back();
      Face f;
      int i = 0;
      if (!t.is_edge(b, c, f, i) || t.is_constrained({f, i})) continue;
      Face g = f->neighbor(i);
      if (t.is_infinite(f) || t.is_infinite(g) || !in_domain(f) || !in_domain(g)) continue;
      const Vertex a = f->vertex(i), d = g->vertex(t.mirror_index(f, i));
      // Convex: b and c strictly on either side of the new diagonal a-d.
      const auto ob = CGAL::orientation(a->point(), d->point(), b->point()),
                 oc = CGAL::orientation(a->point(), d->point(), c->point());
      if (ob == CGAL::COLLINEAR || oc == CGAL::COLLINEAR || ob == oc) continue;
      const double before = face_error(f, px) + face_error(g, px);
      if (before <= kMinGain) continue;
      t.flip(f, i);
      const double after = face_error(f, px) + face_error(g, px);
      // A real gain, not rounding (the sums differ by ~1e-28 with the corners' order): otherwise
      // noise could flip an edge back and forth for ever.
      if (before - after > std::max(kMinGain, 1e-9 * before)) {
        ++flips;
        Pair wings[4] = {{a, b}, {b, d}, {d, c}, {c, a}};
        std::sort(std::begin(wings), std::end(wings), later_first);
        for (const Pair& e : wings) stack.push_back(e);
      } else {
        Face back;
        int k = 0;
        if (t.is_edge(a, d, back, k)) t.flip(back, k);  // undo
      }
    }
    return flips;
  }

  template <class T>
  void insert_one(const T* px) {
    while (!queue.empty()) {
      const Candidate top = queue.top();
      queue.pop();
      if (!cdt.tds().faces().is_used(top.face) || top.face->info().stamp != top.stamp) continue;
      const std::size_t i = top.pixel;
      const auto x = static_cast<int>(i % static_cast<std::size_t>(w)),
                 row = static_cast<int>(i / static_cast<std::size_t>(w));
      const auto centre = pixel_center(image, x, row);
      const auto v = cdt.insert(Point(centre[0], centre[1]), top.face);
      v->info() = colour(i);
      order.push_back(top.pixel);
      auto f = cdt.incident_faces(v), end = f;
      do {
        if (!cdt.is_infinite(f)) scan(Face(f), px);
      } while (++f != end);
      totals.push_back(total);
      return;
    }
  }
};

GreedyInserter::GreedyInserter(const Image& image, const PixelDomain& domain, const ImageMeshParams& params)
    : state_(std::make_unique<State>(image, domain, params)) {
  State& s = *state_;
  if (domain.width != image.width || domain.height != image.height)
    throw InvalidArgumentError("pixel domain does not match the image");
  if (image.pixel_count() >= std::numeric_limits<std::uint32_t>::max())
    throw InvalidArgumentError(image.source + ": error-driven meshing takes images of fewer than 2^32 pixels");
  // The boundary triangulation: the threshold method's engine input with no important interior
  // pixel (threshold 100 %: no contrast exceeds it), so both strategies keep the same outline.
  s.initial_mask.assign(domain.kept.size(), 0);
  for (std::size_t i = 0; i < domain.kept.size(); ++i)
    if (domain.boundary[i]) s.initial_mask[i] = 2;
  ImageMeshParams outline = params;
  outline.strategy = Strategy::Error;  // no contrast breaks a boundary run
  s.outline = remesh_request(image, domain, s.initial_mask, outline).input;
  s.build_outline(s.cdt);
  s.initial = s.cdt.number_of_vertices();
  s.error.assign(domain.kept.size(), -1.0f);
  image.for_pixels([&](const auto* px) {
    for (auto f = s.cdt.finite_faces_begin(); f != s.cdt.finite_faces_end(); ++f) s.scan(Face(f), px);
  });
  s.initial_total = s.total;
}

GreedyInserter::~GreedyInserter() = default;

std::size_t GreedyInserter::initial_count() const { return state_->initial; }
std::size_t GreedyInserter::outline_segments() const { return state_->outline.segments.size() / 2; }
std::size_t GreedyInserter::vertex_count() const { return state_->cdt.number_of_vertices(); }
bool GreedyInserter::exhausted() const { return state_->queue.empty(); }
const std::vector<std::uint32_t>& GreedyInserter::order() const { return state_->order; }

double GreedyInserter::running_psnr() const { return running_psnr(vertex_count()); }

double GreedyInserter::running_psnr(std::size_t vertices) const {
  const State& s = *state_;
  if (vertices < s.initial || vertices > vertex_count())
    throw InvalidArgumentError("no greedy prefix with " + std::to_string(vertices) + " vertices");
  const double total = vertices == s.initial ? s.initial_total : s.totals[vertices - s.initial - 1];
  const double mse = s.compared ? std::max(0.0, total) / (3.0 * static_cast<double>(s.compared)) : 0.0;
  // Below a hundredth of a level per channel the running sum is rounding noise: exact.
  return mse > 1e-6 ? 10.0 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity();
}

std::size_t GreedyInserter::prefix_reaching(double psnr_db) const {
  const State& s = *state_;
  if (running_psnr(s.initial) >= psnr_db) return s.initial;
  // The running error falls with almost every insertion but not always: the first prefix that
  // reaches the target.
  for (std::size_t k = 0; k < s.totals.size(); ++k)
    if (running_psnr(s.initial + k + 1) >= psnr_db) return s.initial + k + 1;
  return vertex_count();
}

namespace {

// Whether `seconds` (> 0) have passed since `start`, looked at every 256 calls.
struct Deadline {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  double seconds = 0;
  bool passed(std::size_t k) const {
    return seconds > 0 && (k & 255) == 255 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > seconds;
  }
};

}  // namespace

bool GreedyInserter::insert_until_count(std::size_t vertices, const engines::CancelFlag* cancel, double seconds) {
  State& s = *state_;
  const Deadline deadline{std::chrono::steady_clock::now(), seconds};
  bool stopped = false;
  s.image.for_pixels([&](const auto* px) {
    for (std::size_t k = 0; s.cdt.number_of_vertices() < vertices && !s.queue.empty(); ++k) {
      if ((k & 1023) == 0) engines::check_cancel(cancel);
      if ((stopped = deadline.passed(k))) break;
      s.insert_one(px);
    }
  });
  return !stopped;
}

bool GreedyInserter::insert_until_psnr(double psnr_db, std::size_t max_vertices, const engines::CancelFlag* cancel,
                                       double seconds) {
  State& s = *state_;
  const Deadline deadline{std::chrono::steady_clock::now(), seconds};
  bool stopped = false;
  s.image.for_pixels([&](const auto* px) {
    for (std::size_t k = 0; s.cdt.number_of_vertices() < max_vertices && !s.queue.empty() && running_psnr() < psnr_db;
         ++k) {
      if ((k & 1023) == 0) engines::check_cancel(cancel);
      if ((stopped = deadline.passed(k))) break;
      s.insert_one(px);
    }
  });
  return !stopped;
}

Mesh GreedyInserter::triangulation(std::size_t vertices, bool data_dependent, std::size_t* flips,
                                   const engines::CancelFlag* cancel) const {
  const State& s = *state_;
  if (vertices < s.initial || vertices > vertex_count())
    throw InvalidArgumentError("no greedy mesh with " + std::to_string(vertices) + " vertices (" +
                               std::to_string(s.initial) + ".." + std::to_string(vertex_count()) + " inserted so far)");
  Cdt t;
  s.build_outline(t);
  Face hint;
  for (std::size_t k = 0; k < vertices - s.initial; ++k) {
    const std::uint32_t i = s.order[k];
    const auto centre = pixel_center(s.image, static_cast<int>(i % static_cast<std::uint32_t>(s.w)),
                                     static_cast<int>(i / static_cast<std::uint32_t>(s.w)));
    const auto v = t.insert(Point(centre[0], centre[1]), hint);
    v->info() = s.colour(i);
    hint = v->face();
  }
  std::size_t made = 0;
  if (data_dependent) s.image.for_pixels([&](const auto* px) { made = s.improve_by_flips(t, px, cancel); });
  if (flips) *flips = made;
  Mesh mesh;
  mesh.dimension = 2;
  mesh.cell_dimension = 2;
  std::unordered_map<const void*, Index> id;
  id.reserve(t.number_of_vertices());
  for (auto v = t.finite_vertices_begin(); v != t.finite_vertices_end(); ++v) {
    id.emplace(&*v, static_cast<Index>(mesh.points.size() / 2));
    mesh.points.push_back(v->point().x());
    mesh.points.push_back(v->point().y());
  }
  // Cells in a canonical order (each starting at its smallest vertex, counter-clockwise, sorted),
  // independent of how CGAL numbered the faces.
  std::vector<std::array<Index, 3>> cells;
  for (auto f = t.finite_faces_begin(); f != t.finite_faces_end(); ++f) {
    if (!s.in_domain(Face(f))) continue;
    std::array<Index, 3> c{id.at(&*f->vertex(0)), id.at(&*f->vertex(1)), id.at(&*f->vertex(2))};
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    cells.push_back(c);
  }
  std::sort(cells.begin(), cells.end());
  mesh.cells.reserve(3 * cells.size());
  for (const auto& c : cells) mesh.cells.insert(mesh.cells.end(), c.begin(), c.end());
  return mesh;
}

std::vector<std::uint8_t> GreedyInserter::mask(std::size_t vertices) const {
  const State& s = *state_;
  if (vertices < s.initial || vertices > vertex_count())
    throw InvalidArgumentError("no greedy mesh with " + std::to_string(vertices) + " vertices (" +
                               std::to_string(s.initial) + ".." + std::to_string(vertex_count()) + " inserted so far)");
  std::vector<std::uint8_t> m = s.initial_mask;
  for (std::size_t k = 0; k < vertices - s.initial; ++k) {
    const std::uint32_t i = s.order[k];
    m[i] = s.domain.boundary[i] ? kMaskBoundaryPoint : 1;
  }
  return m;
}

}  // namespace amesh::image

namespace amesh::image {

using detail::fixed_text;

namespace {

double seconds_since(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// The budget or the target: one and only one, within range.
void check_error_params(const ImageMeshParams& params) {
  const bool budget = params.vertices > 0, target = params.psnr_db > 0;
  if (budget && target)
    throw InvalidArgumentError("the error strategy takes a vertex budget or a PSNR target (dB), not both");
  if (!budget && !target)
    throw InvalidArgumentError("the error strategy needs a vertex budget (vertices > 0) or a PSNR target (dB > 0)");
  if (target && !(params.psnr_db < 1000))
    throw InvalidArgumentError("the PSNR target must be a finite number of dB below 1000");
}

// The plain error strategy (no quality bounds): greedy insertion, then the mesh of the chosen
// prefix (the inserter's own triangulation with data-dependent flips, or the engine's).
class ErrorSearch {
 public:
  ErrorSearch(const Image& image, const PixelDomain& domain, GreedyInserter& greedy, const ImageMeshParams& params,
              const engines::CancelFlag* cancel, Progress* progress)
      : image_(image),
        domain_(domain),
        greedy_(greedy),
        params_(params),
        remesh_(params),
        cancel_(cancel),
        progress_(progress),
        direct_(params.flips && params.remesh.min_angle == 0 && params.remesh.max_area == 0) {
    remesh_.strategy = Strategy::Error;
  }

  ImageMeshResult run(std::vector<std::uint8_t>* mask_out) {
    start_ = std::chrono::steady_clock::now();
    ImageMeshResult result = params_.vertices > 0 ? by_budget() : by_target();
    ImageMeshReport& rep = result.report;
    rep.strategy = Strategy::Error;
    rep.budget = params_.vertices;
    rep.psnr_target = params_.psnr_db;
    rep.greedy_initial = greedy_.initial_count();
    rep.greedy_psnr = greedy_.running_psnr(chosen_);
    rep.search_meshes = meshes_;
    rep.important_before = chosen_;
    if (mask_out) *mask_out = greedy_.mask(chosen_);
    progress_set(progress_, 1.0);
    return result;
  }

 private:
  // The mesh of the first `vertices` chosen pixels.
  ImageMeshResult make(std::size_t vertices, Progress* part) {
    ++meshes_;
    if (!direct_) return remesh_image(image_, domain_, greedy_.mask(vertices), remesh_, cancel_, part);
    const auto made_at = std::chrono::steady_clock::now();
    std::size_t flips = 0;
    Mesh mesh = greedy_.triangulation(vertices, true, &flips, cancel_);
    engines::MeshReport made;
    made.engine = "greedy";
    made.options = "its own constrained triangulation, " + std::to_string(flips) + " data-dependent edge flips";
    made.seconds = seconds_since(made_at);
    ImageMeshResult r =
        colour_image_mesh(image_, domain_, greedy_.mask(vertices), remesh_, std::move(mesh), made, cancel_, part);
    r.report.constraints = greedy_.outline_segments();
    return r;
  }

  // (mesh_error_driven has checked the budget against the boundary's vertices.)
  ImageMeshResult by_budget() {
    progress_stage(progress_, "greedy insertion to " + std::to_string(params_.vertices) + " vertices");
    greedy_.insert_until_count(params_.vertices, cancel_);
    chosen_ = std::min(params_.vertices, greedy_.vertex_count());
    const double insertion = seconds_since(start_);
    progress_set(progress_, 0.5);
    Progress rest = progress_part(progress_, 0.5, 1.0);
    ImageMeshResult result = make(chosen_, progress_ ? &rest : nullptr);
    result.report.times.importance = insertion;
    if (chosen_ < params_.vertices)
      result.report.warnings.push_back("the image is reproduced exactly with " + std::to_string(chosen_) +
                                       " vertices; the budget of " + std::to_string(params_.vertices) +
                                       " is not needed");
    return result;
  }

  // Greedy insertion until its running PSNR (sampled colours) reaches the target, then meshes of
  // prefixes: further out while the real mesh misses the target, then a bisection down to the
  // fewest vertices that reach it (fitted colours reach it with fewer).
  ImageMeshResult by_target() {
    progress_stage(progress_, "greedy insertion to " + fixed_text(params_.psnr_db) + " dB");
    greedy_.insert_until_psnr(params_.psnr_db, std::numeric_limits<std::size_t>::max(), cancel_);
    std::size_t hi = greedy_.prefix_reaching(params_.psnr_db);
    double insertion = seconds_since(start_);
    progress_set(progress_, 0.3);
    ImageMeshResult result = make(hi, nullptr);
    // (An inserter that went further before already holds longer prefixes: those first.)
    while (!(result.report.fidelity.psnr_db >= params_.psnr_db) &&
           (hi < greedy_.vertex_count() || !greedy_.exhausted())) {
      const std::size_t next = hi + hi / 8 + 16;
      if (next > greedy_.vertex_count()) {
        const auto more = std::chrono::steady_clock::now();
        greedy_.insert_until_count(next, cancel_);
        insertion += seconds_since(more);
      }
      hi = std::min(next, greedy_.vertex_count());
      result = make(hi, nullptr);
    }
    if (!(result.report.fidelity.psnr_db >= params_.psnr_db)) {
      result.report.warnings.push_back("the target of " + fixed_text(params_.psnr_db) +
                                       " dB is not reachable: every pixel is a vertex or reproduced, at " +
                                       fixed_text(result.report.fidelity.psnr_db) + " dB");
    } else {
      hi = fewest_reaching(hi, result);
    }
    chosen_ = hi;
    result.report.times.importance = insertion;
    result.report.times.remesh = seconds_since(start_) - insertion - result.report.times.colour;
    return result;
  }

  // The fewest vertices (within kPsnrSearchTolerance) between the boundary's and `hi`, whose mesh
  // `result` reaches the target; `result` becomes the mesh found.
  std::size_t fewest_reaching(std::size_t hi, ImageMeshResult& result) {
    const std::size_t lo = greedy_.initial_count();
    ImageMeshResult low = make(lo, nullptr);
    if (low.report.fidelity.psnr_db >= params_.psnr_db) {
      result = std::move(low);
      hi = lo;
    }
    progress_stage(progress_, "the fewest vertices reaching " + fixed_text(params_.psnr_db) + " dB");
    return detail::fewest_reaching(
        lo, hi, params_.psnr_db, kPsnrSearchTolerance,
        [&](std::size_t n) {
          progress_set(progress_, 0.4 + 0.5 * std::min(1.0, static_cast<double>(meshes_) / 20.0));
          return make(n, nullptr);
        },
        result);
  }

  const Image& image_;
  const PixelDomain& domain_;
  GreedyInserter& greedy_;
  const ImageMeshParams& params_;
  ImageMeshParams remesh_;
  const engines::CancelFlag* cancel_;
  Progress* progress_;
  const bool direct_;  // the inserter's own triangulation with flips
  std::chrono::steady_clock::time_point start_;
  std::size_t meshes_ = 0;
  std::size_t chosen_ = 0;  // the vertices of the result's prefix
};

}  // namespace

ImageMeshResult mesh_error_driven(const Image& image, const PixelDomain& domain, GreedyInserter& greedy,
                                  const ImageMeshParams& params, const engines::CancelFlag* cancel, Progress* progress,
                                  std::vector<std::uint8_t>* mask_out) {
  if (!cancel && progress) cancel = progress->cancel_flag();
  check_error_params(params);
  if (params.vertices > 0 && params.vertices < greedy.initial_count())
    throw InvalidArgumentError("a budget of " + std::to_string(params.vertices) + " vertices is below the " +
                               std::to_string(greedy.initial_count()) + " that the boundary needs");
  if (params.remesh.min_angle > 0 || params.remesh.max_area > 0)
    return mesh_error_driven_quality(image, domain, greedy, params, cancel, progress, mask_out);
  return ErrorSearch(image, domain, greedy, params, cancel, progress).run(mask_out);
}

}  // namespace amesh::image
