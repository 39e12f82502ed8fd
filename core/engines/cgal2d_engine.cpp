// Engine cgal2d: CGAL's constrained Delaunay triangulation (Constrained_Delaunay_triangulation_2)
// with Delaunay refinement (Delaunay_mesher_2), run step by step so that it can be cancelled.
// Domain: faces reachable from the unbounded face or from a hole seed without crossing an input
// segment are outside (the semantics of Triangle's .poly files); regions are flood-filled from
// their seed points the same way.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_face_base_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Triangulation_conformer_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/lloyd_optimize_mesh_2.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include "core/engines/engine_factories.h"
#include "core/engines/worker_process.h"
#include "core/engines/planar_domain.h"
#include "core/engines/remesh.h"
#include "core/topology.h"

namespace amesh::engines {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
// Per-vertex: the output id (-1 until assigned); per-face: the domain mark (0 outside, 1 inside,
// 2 + r in region r). Kept in the triangulation itself: no hash maps on the hot path.
struct VertexInfo {
  Index id = -1;
};
struct FaceInfo {
  int mark = 1;
};
// Two triangulation types: with Delaunay_mesher_2's vertex and face bases (needed for refinement)
// and without them (lighter, hence faster when no refinement is asked for, as in image meshing).
template <bool Refinable>
struct Types {
  using VertexWithInfo = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, Kernel>;
  // The "blind" face data of Constrained_Delaunay_triangulation_face_base_2 serves Mesh_2's
  // optimisers only; without refinement the plain constrained face base does.
  using ConstrainedFace = std::conditional_t<Refinable, CGAL::Constrained_Delaunay_triangulation_face_base_2<Kernel>,
                                             CGAL::Constrained_triangulation_face_base_2<Kernel>>;
  using FaceWithInfo = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel, ConstrainedFace>;
  using VertexBase =
      std::conditional_t<Refinable, CGAL::Delaunay_mesh_vertex_base_2<Kernel, VertexWithInfo>, VertexWithInfo>;
  using FaceBase = std::conditional_t<Refinable, CGAL::Delaunay_mesh_face_base_2<Kernel, FaceWithInfo>, FaceWithInfo>;
  using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
  using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
};
using Point = Kernel::Point_2;

constexpr double kGuaranteedAngle = 20.7;  // Delaunay refinement terminates up to about this bound
constexpr double kMaxAngle = 33.0;

// Marks faces reachable from `start` without crossing a constrained edge with `value`, for faces
// whose current mark is `from`.
template <class Cdt, class Face = typename Cdt::Face_handle>
void flood(const Cdt& cdt, Face start, int from, int value) {
  if (start->info().mark != from) return;
  std::vector<Face> stack{start};
  start->info().mark = value;
  while (!stack.empty()) {
    const Face f = stack.back();
    stack.pop_back();
    for (int i = 0; i < 3; ++i) {
      if (cdt.is_constrained(std::make_pair(f, i))) continue;
      const Face n = f->neighbor(i);
      if (n->info().mark == from) {
        n->info().mark = value;
        stack.push_back(n);
      }
    }
  }
}

// Inserts points in spatially sorted order, each located from the previous one (what CGAL's
// range insertion does), and returns the vertex of every input point (duplicates share one).
template <class Cdt, class Vertex = typename Cdt::Vertex_handle>
std::vector<Vertex> insert_points(Cdt& cdt, const std::vector<double>& coordinates) {
  const std::size_t n = coordinates.size() / 2;
  if (n == 0) return {};  // (CGAL's property map of an empty vector indexes element 0)
  std::vector<Point> points;
  points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) points.emplace_back(coordinates[2 * i], coordinates[2 * i + 1]);
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  using Map = CGAL::Pointer_property_map<Point>::const_type;
  CGAL::spatial_sort(order.begin(), order.end(),
                     CGAL::Spatial_sort_traits_adapter_2<Kernel, Map>(CGAL::make_property_map(std::as_const(points))));
  std::vector<Vertex> handles(n);
  typename Cdt::Face_handle hint;
  for (const std::size_t i : order) {
    handles[i] = cdt.insert(points[i], hint);
    hint = handles[i]->face();
  }
  return handles;
}

// The PSLG's segments as constraints between the points' vertices (`handles`, from insert_points);
// a segment between two points of one vertex is none.
template <class Cdt, class Vertex = typename Cdt::Vertex_handle>
void insert_segments(Cdt& cdt, const std::vector<Vertex>& handles, const Plc& plc) {
  for (std::size_t s = 0; s + 1 < plc.segments.size(); s += 2) {
    const Vertex a = handles.at(static_cast<std::size_t>(plc.segments[s]));
    const Vertex b = handles.at(static_cast<std::size_t>(plc.segments[s + 1]));
    if (a != b) cdt.insert_constraint(a, b);
  }
}

std::vector<Point> hole_points(const Plc& plc) {
  std::vector<Point> out;
  for (std::size_t h = 0; h + 1 < plc.holes.size(); h += 2) out.emplace_back(plc.holes[h], plc.holes[h + 1]);
  return out;
}

// Refinement splits triangles down to the local feature size: a point (nearly) on a segment or
// two (nearly) coincident points make it run until it gives up. Features smaller than this
// fraction of the input's size are refused before refining, naming the points.
constexpr double kTinyFeature = 1e-12;

std::string point_name(const Plc& plc, const Point& p) {
  std::ostringstream out;
  out.precision(17);
  for (std::size_t i = 0; i < plc.point_count(); ++i) {
    if (plc.points[2 * i] == p.x() && plc.points[2 * i + 1] == p.y()) {
      out << "point " << i + 1 << " ";
      break;
    }
  }
  out << "(" << p.x() << ", " << p.y() << ")";
  return out.str();
}

// `consequence`: what such a feature would do to the engine, in words.
template <class Cdt>
void refuse_tiny_features(const Cdt& cdt, const Plc& plc, const std::string& engine = "cgal2d",
                          const char* consequence =
                              "refinement to a minimum angle or a size bound would not end; move or merge them, or "
                              "mesh without bounds") {
  double lo[2] = {cdt.finite_vertices_begin()->point().x(), cdt.finite_vertices_begin()->point().y()},
         hi[2] = {lo[0], lo[1]};
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    lo[0] = std::min(lo[0], v->point().x());
    hi[0] = std::max(hi[0], v->point().x());
    lo[1] = std::min(lo[1], v->point().y());
    hi[1] = std::max(hi[1], v->point().y());
  }
  const double size = std::hypot(hi[0] - lo[0], hi[1] - lo[1]);
  const double limit = kTinyFeature * size;
  auto refuse = [&](const std::string& what, double distance) {
    std::ostringstream out;
    out.precision(3);
    out << engine << ": " << what << " " << distance << " apart, " << distance / size
        << " of the input's size: " << consequence;
    throw InvalidMeshError(out.str());
  };
  for (auto e = cdt.finite_edges_begin(); e != cdt.finite_edges_end(); ++e) {
    const auto f = e->first;
    const int i = e->second;
    const Point& a = f->vertex(cdt.cw(i))->point();
    const Point& b = f->vertex(cdt.ccw(i))->point();
    const double dx = b.x() - a.x(), dy = b.y() - a.y();
    const double length = std::hypot(dx, dy);
    if (length < limit) refuse(point_name(plc, a) + " and " + point_name(plc, b) + " lie", length);
    if (!cdt.is_constrained(*e)) continue;
    // The apexes of the two triangles beside a segment are the points nearest to it.
    for (const auto& side : {*e, cdt.mirror_edge(*e)}) {
      if (cdt.is_infinite(side.first)) continue;
      const Point& c = side.first->vertex(side.second)->point();
      const double t = ((c.x() - a.x()) * dx + (c.y() - a.y()) * dy) / (length * length);
      if (t <= 0 || t >= 1) continue;
      const double distance = std::fabs(dx * (c.y() - a.y()) - dy * (c.x() - a.x())) / length;
      if (distance < limit)
        refuse(
            point_name(plc, c) + " and the segment from " + point_name(plc, a) + " to " + point_name(plc, b) + " lie",
            distance);
    }
  }
}

// The domain's rules, cgal2d's own and those of every 2D engine (planar_domain): faces reachable
// from the unbounded face or from a hole seed without crossing a segment are outside (mark 0);
// region r is flood-filled from its seed (mark 2 + r); the rest is inside in no region (mark 1).
// A plain Delaunay triangulation keeps every finite face. Seeds that remove or fill nothing are
// named in `warnings`.
template <class Cdt>
void mark_domain(const Cdt& cdt, const Plc& plc, const std::vector<Point>& hole_seeds, bool plain,
                 std::vector<std::string>& warnings) {
  using Face = typename Cdt::Face_handle;
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f)
    f->info().mark = plain && cdt.is_infinite(f) ? 0 : 1;
  if (plain) return;
  flood(cdt, cdt.infinite_face(), 1, 0);
  Face hint;
  // Where each seed lies before any hole is removed: outside the domain, it removes nothing.
  std::vector<Face> seed_faces;
  for (std::size_t h = 0; h < hole_seeds.size(); ++h) {
    const Point& p = hole_seeds[h];
    const Face f = cdt.locate(p, hint);
    hint = f;
    if (cdt.is_infinite(f) || f->info().mark == 0) {
      std::ostringstream w;
      w << "hole " << h + 1 << " at (" << p.x() << ", " << p.y() << ") lies outside the domain: it removes nothing";
      warnings.push_back(w.str());
      continue;
    }
    seed_faces.push_back(f);
  }
  for (const Face& f : seed_faces) flood(cdt, f, 1, 0);
  for (std::size_t r = 0; r < plc.regions.size(); ++r) {
    const Face f = cdt.locate(Point(plc.regions[r].point[0], plc.regions[r].point[1]));
    if (cdt.is_infinite(f) || f->info().mark == 0) {
      warnings.push_back("region " + std::to_string(r + 1) + " seed lies outside the domain");
      continue;
    }
    flood(cdt, f, 1, 2 + static_cast<int>(r));
  }
}

// A closed walk of vertices split into simple cycles at the vertices it passes more than once, each
// cycle in the walk's direction.
std::vector<std::vector<Index>> simple_cycles(const std::vector<Index>& walk) {
  std::vector<std::vector<Index>> cycles;
  std::vector<Index> path;
  std::unordered_map<Index, std::size_t> at;  // vertex -> its place on the path
  for (const Index v : walk) {
    const auto it = at.find(v);
    if (it == at.end()) {
      at.emplace(v, path.size());
      path.push_back(v);
      continue;
    }
    // The path from v back to v is a cycle; v stays on the path.
    const std::size_t p = it->second;
    cycles.emplace_back(path.begin() + static_cast<std::ptrdiff_t>(p), path.end());
    for (std::size_t q = p + 1; q < path.size(); ++q) at.erase(path[q]);
    path.resize(p + 1);
  }
  if (!path.empty()) cycles.push_back(std::move(path));
  return cycles;
}

// No face exists to refine or flood: one point, two, or all on one line.
template <class Cdt>
void require_area(const Cdt& cdt, const std::string& engine) {
  if (cdt.dimension() >= 2) return;
  const std::size_t n = cdt.number_of_vertices();
  throw InvalidMeshError(engine + ": the input spans no area (" + std::to_string(n) +
                         (n == 1 ? " distinct point" : " distinct points") + (n > 2 ? ", all on one line" : "") +
                         "): a triangulation needs three points that are not collinear");
}

class Cgal2dEngine : public Mesher {
 public:
  std::string name() const override { return "cgal2d"; }
  std::string description() const override {
    return "CGAL 2D constrained Delaunay triangulation with Delaunay refinement (Delaunay_mesher_2)";
  }
  Capabilities capabilities() const override {
    Capabilities c;
    c.dimension = 2;
    c.min_angle = true;
    c.keep_boundary = false;  // Delaunay_mesher_2 splits encroached segments
    c.options = {"lloyd"};    // iterations of Lloyd optimisation after refinement (moves the vertices off the segments)
    c.option_info = {
        {"lloyd", 0, 1e6, 0, true, false, "iterations of Lloyd optimisation after refinement (it runs in the worker)"}};
    c.guarantees =
        "Every input segment is a union of mesh edges; with a minimum angle up to 20.7 degrees every triangle meets "
        "it (Delaunay refinement), and the area bound holds.";
    c.refines_meshes = true;  // (no refine options: Lloyd would move the mesh's vertices)
    return c;
  }

  // Delaunay refinement of an existing triangulation: its vertices stay (none moves, none goes),
  // its boundary and region interface edges are the segments, which refinement may split at
  // their midpoints; every region keeps its id and its area, holes stay holes.
  MeshResult refine_mesh(const Mesh& mesh, const MeshRequest& request, const CancelFlag* cancel) const override {
    if (mesh.dimension != 2 || mesh.cell_dimension != 2)
      throw InvalidMeshError("cgal2d: refinement needs a triangle mesh in the plane");
    if (!request.split_boundary)
      throw InvalidArgumentError(
          "cgal2d: Delaunay refinement splits encroached boundary and interface edges; it cannot keep them unsplit");
    if (request.min_angle <= 0 && request.max_size <= 0)
      throw InvalidArgumentError("cgal2d: refining a mesh needs a minimum angle or a size bound");
    if (!request.engine_options.empty())
      throw InvalidArgumentError("cgal2d: refining a mesh takes no engine options (" +
                                 request.engine_options.begin()->first +
                                 " given; lloyd would move the mesh's vertices)");
    RemeshPlan plan = plan_remesh(mesh, request, "cgal2d", true, cancel);
    plan.request.triangulation = Triangulation::Constrained;
    plan.request.extra_points.clear();
    MeshResult result = this->mesh(plan.request, cancel);
    finish_remesh(result, plan);
    // (The pieces' warnings would name seeds the caller never gave.)
    std::erase_if(result.report.warnings, [](const std::string& w) { return w.find("region") != std::string::npos; });
    result.report.options += " on the existing mesh";
    return result;
  }

  MeshResult mesh(const MeshRequest& request, const CancelFlag* cancel) const override {
    check_request(*this, request);
    const auto start_time = std::chrono::steady_clock::now();
    MeshResult result = begin_result(*this, request);
    MeshReport& report = result.report;
    if (request.min_angle > kMaxAngle) {
      throw InvalidArgumentError("cgal2d: a minimum angle of " + std::to_string(request.min_angle) +
                                 " degrees is beyond what Delaunay refinement reaches (at most " +
                                 std::to_string(kMaxAngle) + ", guaranteed " + std::to_string(kGuaranteedAngle) + ")");
    }
    if (request.min_angle > kGuaranteedAngle) {
      report.warnings.push_back("minimum angle above 20.7 degrees: termination is not guaranteed");
    }

    const double lloyd = request.engine_options.count("lloyd") ? request.engine_options.at("lloyd") : 0.0;
    if (!(lloyd >= 0 && lloyd <= 1000 && lloyd == std::floor(lloyd)))
      throw InvalidArgumentError("cgal2d: lloyd (iterations) must be a whole number in 0..1000");
    if (lloyd > 0 && request.triangulation == Triangulation::Delaunay)
      throw InvalidArgumentError(
          "cgal2d: Lloyd optimisation needs a constrained mesh, not a plain Delaunay triangulation");
    const bool refine = request.min_angle > 0 || request.max_size > 0 || lloyd > 0;
    // One Lloyd iteration cannot be interrupted and takes seconds on a large mesh: with Lloyd the
    // whole call runs in a worker process that Cancel kills (core/engines/worker_process.h).
    if (lloyd > 0 && !in_worker()) return mesh_in_worker(name(), request, cancel);
    if (lloyd > 0) {
      // (In the worker.) The options and the warnings travel with the mesh.
      auto work = [&]() -> std::string {
        MeshResult r = result;
        triangulate<true>(request, static_cast<int>(lloyd), nullptr, r);
        std::vector<std::string> lines{r.report.options};
        lines.insert(lines.end(), r.report.warnings.begin(), r.report.warnings.end());
        return pack_reply(lines, r.mesh);
      };
      WorkerReply reply = unpack_reply(run_isolated(work, cancel, "cgal2d", memory_budget_for(request)), "cgal2d");
      if (reply.lines.empty()) throw EngineError("cgal2d: the worker's reply has no options line");
      report.options = reply.lines.front();
      // (The child's warnings include the ones made before it started.)
      report.warnings.assign(reply.lines.begin() + 1, reply.lines.end());
      result.mesh = std::move(reply.mesh);
    } else if (refine) {
      triangulate<true>(request, static_cast<int>(lloyd), cancel, result);
    } else {
      triangulate<false>(request, 0, cancel, result);
    }
    finish_report(result, request, start_time);
    return result;
  }

 private:
  // The triangulation, refinement and conversion, on the lighter triangulation type unless the
  // request asks for refinement.
  template <bool Refinable>
  static void triangulate(const MeshRequest& request, int lloyd_iterations, const CancelFlag* cancel,
                          MeshResult& result) {
    using Cdt = typename Types<Refinable>::Cdt;
    using Vertex = typename Cdt::Vertex_handle;
    const Plc& plc = request.input;
    MeshReport& report = result.report;
    Cdt cdt;
    const std::vector<Vertex> handles = insert_points(cdt, plc.points);
    const bool plain = request.triangulation == Triangulation::Delaunay;
    if (!plain) {
      insert_segments(cdt, handles, plc);
    } else if (!plc.segments.empty() || !plc.holes.empty()) {
      report.warnings.push_back("plain Delaunay triangulation: segments, holes and regions are ignored");
    }
    insert_points(cdt, request.extra_points);
    check_cancel(cancel);
    require_area(cdt, "cgal2d");

    std::ostringstream options;
    if (request.triangulation == Triangulation::Conforming) {
      CGAL::make_conforming_Delaunay_2(cdt);
      options << "make_conforming_Delaunay_2; ";
    }
    const std::vector<Point> hole_seeds = hole_points(plc);
    if constexpr (Refinable) {
      refuse_tiny_features(cdt, plc);
      using Criteria = CGAL::Delaunay_mesh_size_criteria_2<Cdt>;
      using Refiner = CGAL::Delaunay_mesher_2<Cdt, Criteria>;
      // Delaunay_mesh_size_criteria_2(B, S): B bounds sin^2 of the smallest angle from below,
      // S the longest edge. An area bound A becomes S = sqrt(4 A / sqrt 3): a triangle with no
      // edge longer than S has an area of at most A (the equilateral one is the largest).
      const double b = request.min_angle > 0 ? std::pow(std::sin(request.min_angle * M_PI / 180.0), 2) : 0.0;
      const double s = request.max_size > 0 ? std::sqrt(4.0 * request.max_size / std::sqrt(3.0)) : 0.0;
      options << "Delaunay_mesh_size_criteria_2(B = " << b << ", S = " << s << "), " << hole_seeds.size()
              << " hole seeds";
      auto refine_step_by_step = [&] {
        Refiner refiner(cdt, Criteria(b, s));
        refiner.set_seeds(hole_seeds.begin(), hole_seeds.end(), false);
        refiner.init();
        std::size_t steps = 0;
        while (!refiner.is_refinement_done()) {
          refiner.step_by_step_refine_mesh();
          if (++steps % 256 == 0) {
            check_cancel(cancel);
            if (request.max_cells > 0 && cdt.number_of_faces() > request.max_cells)
              throw EngineError(
                  "cgal2d: the mesh passed the cell budget of " + std::to_string(request.max_cells) + " triangles",
                  Remedy::RaiseCellBudget);
          }
          if (steps > 50'000'000) throw EngineError("cgal2d: refinement did not finish after 50 million steps");
        }
      };
      refine_step_by_step();
      // Lloyd optimisation, one iteration per call so that it can be cancelled in between. It
      // moves every vertex that is not on a segment towards the centroid of its Voronoi cell,
      // which evens the mesh but can undo the angle bound: a second refinement restores it.
      for (int i = 0; i < lloyd_iterations; ++i) {
        check_cancel(cancel);
        const CGAL::Mesh_optimization_return_code code =
            CGAL::lloyd_optimize_mesh_2(cdt, CGAL::parameters::max_iteration_number = 1);
        if (code == CGAL::CONVERGENCE_REACHED || code == CGAL::ALL_VERTICES_FROZEN) break;
      }
      if (lloyd_iterations > 0 && (b > 0 || s > 0)) refine_step_by_step();
      if (lloyd_iterations > 0)
        options << ", lloyd_optimize_mesh_2 (" << lloyd_iterations << " iterations at most)"
                << (b > 0 || s > 0 ? " and refinement again" : "");
    } else {
      options << (plain ? "Delaunay triangulation of the points" : "constrained Delaunay triangulation, no refinement");
    }
    report.options = options.str();
    check_cancel(cancel);

    mark_domain(cdt, plc, hole_seeds, plain, report.warnings);
    const bool regions = !plain && !plc.regions.empty();

    Mesh& m = result.mesh;
    m.dimension = 2;
    m.cell_dimension = 2;
    Index next_id = 0;
    m.points.reserve(2 * static_cast<std::size_t>(cdt.number_of_vertices()));
    m.cells.reserve(3 * static_cast<std::size_t>(cdt.number_of_faces()));
    auto id_of = [&](Vertex v) {
      if (v->info().id < 0) {  // -1 or -2: no id yet
        v->info().id = next_id++;
        m.points.push_back(v->point().x());
        m.points.push_back(v->point().y());
      }
      return v->info().id;
    };
    // The input points that the mesh uses come first, in input order; Steiner points follow. A
    // vertex is used when a face of the domain has it (marked with id -2 first).
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
      if (f->info().mark == 0) continue;
      for (int i = 0; i < 3; ++i) f->vertex(i)->info().id = -2;
    }
    for (const auto& h : handles) {
      if (h->info().id == -2) {
        h->info().id = -1;
        id_of(h);
      }
    }
    std::size_t unassigned = 0;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
      const int mark = f->info().mark;
      if (mark == 0) continue;
      for (int i = 0; i < 3; ++i) m.cells.push_back(id_of(f->vertex(i)));
      if (regions) {
        if (mark == 1) ++unassigned;
        m.regions.push_back(
            mark >= 2 ? static_cast<Index>(std::lround(plc.regions[static_cast<std::size_t>(mark - 2)].attribute)) : 0);
      }
    }
    if (unassigned > 0)
      report.warnings.push_back(std::to_string(unassigned) + " triangles lie in no region (region 0)");
    if (m.cells.empty()) throw EngineError("cgal2d: the domain is empty (are the holes or the outer boundary wrong?)");
  }
};

}  // namespace

std::vector<double> hole_seeds(const Plc& plc, const CancelFlag* cancel) {
  using Cdt = Types<false>::Cdt;
  using Face = Cdt::Face_handle;
  Cdt cdt;
  insert_segments(cdt, insert_points(cdt, plc.points), plc);
  check_cancel(cancel);
  std::vector<double> seeds;
  if (cdt.dimension() < 2) return seeds;
  // What no region seed reaches (mark 1) is a hole; the seeds' warnings are not the caller's.
  std::vector<std::string> unused;
  mark_domain(cdt, plc, {}, false, unused);
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info().mark != 1) continue;
    const Point c = CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
    seeds.push_back(c.x());
    seeds.push_back(c.y());
    flood(cdt, Face(f), 1, 0);
  }
  return seeds;
}

PlanarDomain planar_domain(const Plc& plc, const std::string& engine, const CancelFlag* cancel) {
  using Cdt = Types<false>::Cdt;
  using Face = Cdt::Face_handle;
  using Vertex = Cdt::Vertex_handle;
  Cdt cdt;
  const std::vector<Vertex> handles = insert_points(cdt, plc.points);
  insert_segments(cdt, handles, plc);
  check_cancel(cancel);
  require_area(cdt, engine);
  refuse_tiny_features(cdt, plc, engine, "its mesher would need cells that small there; move or merge them");
  PlanarDomain out;
  out.regions = !plc.regions.empty();
  mark_domain(cdt, plc, hole_points(plc), false, out.warnings);
  for (std::string& w : out.warnings) w = engine + ": " + w;

  // The domain's faces numbered 0.. (their mark becomes the number, -1 outside); their marks kept.
  std::vector<Face> faces;
  std::vector<int> marks;
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) {
    if (cdt.is_infinite(f) || f->info().mark == 0) {
      f->info().mark = -1;
      continue;
    }
    marks.push_back(f->info().mark);
    f->info().mark = static_cast<int>(faces.size());
    faces.push_back(f);
  }
  if (faces.empty())
    throw InvalidMeshError(engine + ": the domain is empty (are the holes or the outer boundary wrong?)");
  // Pieces: faces connected across edges that are no segment.
  std::vector<int> piece(faces.size(), -1);
  int pieces = 0;
  for (std::size_t start = 0; start < faces.size(); ++start) {
    if (piece[start] >= 0) continue;
    std::vector<std::size_t> stack{start};
    piece[start] = pieces;
    while (!stack.empty()) {
      const Face f = faces[stack.back()];
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        if (cdt.is_constrained(std::make_pair(f, i))) continue;
        const int n = f->neighbor(i)->info().mark;
        if (n >= 0 && piece[static_cast<std::size_t>(n)] < 0) {
          piece[static_cast<std::size_t>(n)] = pieces;
          stack.push_back(static_cast<std::size_t>(n));
        }
      }
    }
    ++pieces;
  }
  out.pieces.resize(static_cast<std::size_t>(pieces));
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const int mark = marks[k];
    out.pieces[static_cast<std::size_t>(piece[k])].region =
        mark >= 2 ? static_cast<Index>(std::lround(plc.regions[static_cast<std::size_t>(mark - 2)].attribute)) : 0;
  }
  if (out.regions) {
    std::size_t unassigned = 0;
    for (std::size_t k = 0; k < faces.size(); ++k) unassigned += marks[k] == 1;
    if (unassigned > 0) out.warnings.push_back(engine + ": part of the domain lies in no region (region 0)");
  }
  check_cancel(cancel);

  // Point numbers: the input points the domain uses first, in input order; crossings after them.
  for (const Face f : faces)
    for (int i = 0; i < 3; ++i) f->vertex(i)->info().id = -2;
  for (const Vertex h : handles)
    if (h->info().id == -2) {
      h->info().id = static_cast<Index>(out.points.size() / 2);
      out.points.push_back(h->point().x());
      out.points.push_back(h->point().y());
    }
  auto id = [&out](Vertex v) {
    if (v->info().id < 0) {
      v->info().id = static_cast<Index>(out.points.size() / 2);
      out.points.push_back(v->point().x());
      out.points.push_back(v->point().y());
    }
    return v->info().id;
  };
  auto piece_of = [&](Face f) { return f->info().mark < 0 ? -1 : piece[static_cast<std::size_t>(f->info().mark)]; };
  // A side of a face is on its piece's boundary when it is a segment with another piece or the
  // outside beyond it.
  auto on_boundary = [&](Face f, int i) {
    return cdt.is_constrained(std::make_pair(f, i)) && piece_of(f->neighbor(i)) != piece_of(f);
  };
  // The loops: each boundary side (the face on its left) followed to the next at its head, found
  // by turning about the head through the piece's faces (the next side keeps the piece's corner
  // there on the left, also where a piece touches itself at a point).
  std::vector<std::uint8_t> walked(3 * faces.size(), 0);
  for (std::size_t k = 0; k < faces.size(); ++k) {
    for (int i0 = 0; i0 < 3; ++i0) {
      if (walked[3 * k + static_cast<std::size_t>(i0)] || !on_boundary(faces[k], i0)) continue;
      std::vector<Index> loop;
      Face f = faces[k];
      int i = i0;
      do {
        walked[3 * static_cast<std::size_t>(f->info().mark) + static_cast<std::size_t>(i)] = 1;
        loop.push_back(id(f->vertex(cdt.ccw(i))));
        const Vertex head = f->vertex(cdt.cw(i));
        int j = cdt.cw(f->index(head));
        std::size_t turns = 0;
        while (!on_boundary(f, j)) {
          f = f->neighbor(j);
          j = cdt.cw(f->index(head));
          if (++turns > faces.size()) throw EngineError(engine + ": a boundary loop of the domain does not close");
        }
        i = j;
      } while (!(f == faces[k] && i == i0));
      // Where the piece touches itself the walk passes a vertex twice (a hole touching the outer
      // boundary): split into simple cycles there, each a loop of its own. Outer boundary first.
      auto& loops = out.pieces[static_cast<std::size_t>(piece[k])].loops;
      for (std::vector<Index>& cycle : simple_cycles(loop)) {
        double area = 0;
        for (std::size_t a = 0; a < cycle.size(); ++a) {
          const double* p = &out.points[2 * static_cast<std::size_t>(cycle[a])];
          const double* q = &out.points[2 * static_cast<std::size_t>(cycle[(a + 1) % cycle.size()])];
          area += p[0] * q[1] - p[1] * q[0];
        }
        if (area > 0)
          loops.insert(loops.begin(), std::move(cycle));
        else
          loops.push_back(std::move(cycle));
      }
    }
    // Segments inside the piece (both sides in it), each once; points on no segment.
    PlanarPiece& p = out.pieces[static_cast<std::size_t>(piece[k])];
    const Face f = faces[k];
    for (int i = 0; i < 3; ++i) {
      if (!cdt.is_constrained(std::make_pair(f, i)) || on_boundary(f, i)) continue;
      const Face n = f->neighbor(i);
      if (n->info().mark < f->info().mark) continue;  // (seen from the other face)
      p.inner_segments.push_back(id(f->vertex(cdt.ccw(i))));
      p.inner_segments.push_back(id(f->vertex(cdt.cw(i))));
    }
  }
  // Points on no segment: each once, in the piece of the face that first meets it.
  std::vector<std::uint8_t> placed(out.points.size() / 2, 0);
  for (std::size_t k = 0; k < faces.size(); ++k)
    for (int i = 0; i < 3; ++i) {
      const Vertex v = faces[k]->vertex(i);
      if (cdt.are_there_incident_constraints(v)) continue;
      const Index n = id(v);
      if (static_cast<std::size_t>(n) >= placed.size()) placed.resize(static_cast<std::size_t>(n) + 1, 0);
      if (placed[static_cast<std::size_t>(n)]) continue;
      placed[static_cast<std::size_t>(n)] = 1;
      out.pieces[static_cast<std::size_t>(piece[k])].inner_points.push_back(n);
    }
  return out;
}

namespace {}  // namespace

std::unique_ptr<Mesher> make_cgal2d_engine() { return std::make_unique<Cgal2dEngine>(); }

}  // namespace amesh::engines
