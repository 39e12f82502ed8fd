// Engine cgal3d: CGAL Mesh_3 from a closed triangle surface (Polyhedral_mesh_domain_3 over a
// Surface_mesh), with facet and cell criteria and the optional Lloyd / ODT / perturb / exude
// optimisers. Mesh_3 offers no way to stop it between steps, so like tetgen it runs in a child
// process that the cancel flag can kill.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polyhedral_mesh_domain_3.h>
#include <CGAL/Random.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/make_mesh_3.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <array>
#include <set>
#include <unordered_map>

#include "core/numbers.h"
#include "core/engines/engine_factories.h"
#include "core/engines/self_intersections.h"
#include "core/engines/worker_process.h"

namespace amesh::engines {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Surface = CGAL::Surface_mesh<Point>;
using Domain = CGAL::Polyhedral_mesh_domain_3<Surface, Kernel>;
using Triangulation3 = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using Complex = CGAL::Mesh_complex_3_in_triangulation_3<Triangulation3>;
using Criteria = CGAL::Mesh_criteria_3<Triangulation3>;
namespace params = CGAL::parameters;

constexpr int kOptimiserIterations = 100;

// An engine option's value, or `fallback`; a given value must lie in (min, max] (`open`) or
// [min, max].
double option(const MeshRequest& r, const char* name, double fallback, double min, double max, bool open = false) {
  const auto it = r.engine_options.find(name);
  if (it == r.engine_options.end()) return fallback;
  const std::string what = std::string("cgal3d: ") + name;
  open ? check_above(it->second, min, max, what) : check_range(it->second, min, max, what);
  return it->second;
}

// A switch option (0 or 1).
bool flag(const MeshRequest& r, const char* name, bool fallback) {
  const double v = option(r, name, fallback ? 1.0 : 0.0, 0.0, 1.0);
  if (v != 0.0 && v != 1.0) throw InvalidArgumentError(std::string("cgal3d: ") + name + " is 0 or 1");
  return v != 0.0;
}

// A closed triangle surface from the PLC: its points, its triangles and its bounding box's diagonal.
struct SurfaceInput {
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> triangles;
  double diagonal = 0.0;
  double area = 0.0;  // of the triangles
};

SurfaceInput surface_input(const Plc& plc) {
  SurfaceInput s;
  s.points.reserve(plc.point_count());
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (std::size_t i = 0; i < plc.point_count(); ++i) {
    s.points.emplace_back(plc.points[3 * i], plc.points[3 * i + 1], plc.points[3 * i + 2]);
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], plc.points[3 * i + static_cast<std::size_t>(c)]);
      hi[c] = std::max(hi[c], plc.points[3 * i + static_cast<std::size_t>(c)]);
    }
  }
  for (std::size_t f = 0; f < plc.facets.size(); ++f) {
    const PlcFacet& facet = plc.facets[f];
    if (facet.polygons.size() != 1 || facet.polygons[0].size() != 3 || !facet.holes.empty()) {
      throw InvalidArgumentError("cgal3d needs a triangle surface; facet " + std::to_string(f + 1) +
                                 " is not a triangle");
    }
    s.triangles.push_back({static_cast<std::size_t>(facet.polygons[0][0]),
                           static_cast<std::size_t>(facet.polygons[0][1]),
                           static_cast<std::size_t>(facet.polygons[0][2])});
    const auto& t = s.triangles.back();
    for (std::size_t id : t)
      if (id >= s.points.size())
        throw InvalidArgumentError("cgal3d: facet " + std::to_string(f + 1) + " uses point " + std::to_string(id) +
                                   ", beyond the input's " + std::to_string(s.points.size()));
    s.area += std::sqrt(CGAL::squared_area(s.points[t[0]], s.points[t[1]], s.points[t[2]]));
  }
  if (s.triangles.empty()) throw InvalidArgumentError("cgal3d: the input has no facets");
  if (!CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(s.triangles)) {
    throw InvalidArgumentError(
        "cgal3d: the surface is not a valid closed manifold mesh (non-manifold edges or vertices)");
  }
  s.diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                         (hi[2] - lo[2]) * (hi[2] - lo[2]));
  return s;
}

// Mesh_3's criteria and optimisers from the request and its engine options.
struct Settings {
  double facet_angle, facet_size, facet_distance, radius_edge, cell_size;
  bool lloyd, odt, perturb, exude;
  double time_limit;

  // As the report's options.
  std::string text() const {
    std::ostringstream o;
    o << "Mesh_criteria_3(facet_angle = " << facet_angle << ", facet_size = " << facet_size
      << ", facet_distance = " << facet_distance << ", cell_radius_edge_ratio = " << radius_edge
      << ", cell_size = " << cell_size << ")" << (lloyd ? " lloyd" : "") << (odt ? " odt" : "")
      << (perturb ? " perturb" : "") << (exude ? " exude" : "");
    if (perturb || exude) o << " (time_limit = " << time_limit << " s)";
    return o.str();
  }
};

constexpr double kSmallestLength = 1e-150;

Settings settings_for(const MeshRequest& request, double diagonal) {
  Settings s;
  // (Mesh_3's surface meshing is proven to end for facet angles up to 30 degrees.)
  s.facet_angle = option(request, "facet_angle", 25.0, 0.0, 30.0, true);
  // Mesh_3 compares the squares of these lengths: below kSmallestLength a square underflows to 0
  // (and its assertion "B_ != 0" fails, or it spins).
  s.facet_size = option(request, "facet_size", diagonal / 20.0, kSmallestLength, HUGE_VAL, true);
  s.facet_distance = option(request, "facet_distance", diagonal / 500.0, kSmallestLength, HUGE_VAL, true);
  s.radius_edge = request.radius_edge > 0 ? request.radius_edge : 3.0;
  // Among tetrahedra inscribed in a sphere of radius R the regular one is the largest, with volume
  // 8 R^3 / (9 sqrt 3): bounding the circumradius by R = (9 sqrt 3 V / 8)^(1/3) bounds the volume by V.
  s.cell_size = request.max_size > 0 ? std::cbrt(request.max_size * 9.0 * std::sqrt(3.0) / 8.0) : 0.0;
  s.lloyd = flag(request, "lloyd", false);
  s.odt = flag(request, "odt", false);
  s.perturb = flag(request, "perturb", true);
  s.exude = flag(request, "exude", true);
  s.time_limit = option(request, "time_limit", 30.0, 0.0, 1e6);
  return s;
}

// Mesh_3 keeps every surface triangle's circumradius within facet_size, so it needs at least the
// surface's area over the largest such triangle (an equilateral one, 3 sqrt 3 / 4 facet_size^2)
// of them, and a tetrahedron has at most three faces on the surface. A bound asking for more
// cells than the budget is refused before the worker starts (a facet size far below the
// coordinates' precision otherwise spins without end and without growing).
void check_cell_budget(const MeshRequest& request, const SurfaceInput& input, const Settings& s) {
  if (request.max_cells == 0 || !(s.facet_size > 0)) return;
  const double facets = input.area / (3.0 * std::sqrt(3.0) / 4.0 * s.facet_size * s.facet_size);
  const double cells = facets / 3.0;
  if (!(cells > static_cast<double>(request.max_cells))) return;
  std::ostringstream why;
  why << "cgal3d: facet_size " << number_text(s.facet_size) << " asks for "
      << (std::isfinite(cells) && cells < 1e300 ? "at least " + number_text(std::round(cells)) : "countless")
      << " cells (the surface's area over the largest triangle of that size), more than the cell budget of "
      << request.max_cells;
  throw InvalidArgumentError(why.str(), Remedy::RaiseCellBudget);
}

constexpr double kCloseDistance = 1e-6;

// The tetrahedra of the complex as a mesh (vertices numbered as first met).
Mesh complex_to_mesh(const Complex& c3t3) {
  Mesh m;
  m.dimension = 3;
  m.cell_dimension = 3;
  std::unordered_map<const void*, Index> ids;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    for (int i = 0; i < 4; ++i) {
      const auto v = c->vertex(i);
      const auto [it, inserted] = ids.emplace(&*v, static_cast<Index>(ids.size()));
      if (inserted) {
        const auto& p = v->point();
        m.points.insert(m.points.end(), {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
      }
      m.cells.push_back(it->second);
    }
  }
  if (m.cells.empty())
    throw EngineError(
        "cgal3d: Mesh_3 produced no tetrahedra (is the surface closed and large enough for the criteria?)");
  return m;
}

// In the worker: the surface checked for self-intersections (in the child process so that Cancel
// stops this too), Mesh_3 and the optimisers. The reply: the optimisers a time limit stopped, with
// the mesh.
std::string run_mesh3(const Plc& plc, const SurfaceInput& input, const Settings& s) {
  // Mesh_3's polyhedral domain needs a surface without self-intersections (it would mesh garbage).
  if (const FacetIntersections found = intersecting_facets(plc); found.any()) {
    throw EngineError(std::string("cgal3d: the input surface ") +
                      (found.pairs ? "intersects itself: " : "is not valid: ") + describe(found));
  }
  CGAL::get_default_random() = CGAL::Random(0);  // Mesh_3's random choices start from one seed
  Surface surface;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(input.points, input.triangles, surface);
  if (!CGAL::is_closed(surface)) throw EngineError("cgal3d: the surface is not closed");
  if (!CGAL::Polygon_mesh_processing::is_outward_oriented(surface))
    CGAL::Polygon_mesh_processing::reverse_face_orientations(surface);
  Domain domain(surface);
  Criteria criteria(params::facet_angle = s.facet_angle, params::facet_size = s.facet_size,
                    params::facet_distance = s.facet_distance, params::cell_radius_edge_ratio = s.radius_edge,
                    params::cell_size = s.cell_size);
  Complex c3t3 = CGAL::make_mesh_3<Complex>(domain, criteria, params::no_perturb(), params::no_exude());
  // The optimisers, each when asked for, in CGAL's recommended order. Lloyd and ODT stop at
  // convergence or after kOptimiserIterations (a count, so that the result does not depend on the
  // machine); perturb and exude stop when they improve nothing more or at time_limit seconds each
  // (default 30, 0 for none), and the report says when a limit stopped them: a second run may then
  // differ.
  std::string stopped;
  auto note = [&](CGAL::Mesh_optimization_return_code code, const char* what) {
    if (code == CGAL::TIME_LIMIT_REACHED) stopped += std::string(stopped.empty() ? "" : " and ") + what;
  };
  if (s.lloyd)
    CGAL::lloyd_optimize_mesh_3(c3t3, domain, params::time_limit = 0,
                                params::max_iteration_number = kOptimiserIterations);
  if (s.odt)
    CGAL::odt_optimize_mesh_3(c3t3, domain, params::time_limit = 0,
                              params::max_iteration_number = kOptimiserIterations);
  if (s.perturb) note(CGAL::perturb_mesh_3(c3t3, domain, params::time_limit = s.time_limit), "perturb_mesh_3");
  if (s.exude) note(CGAL::exude_mesh_3(c3t3, params::time_limit = s.time_limit), "exude_mesh_3");
  return pack_reply({stopped}, complex_to_mesh(c3t3));
}

// The vertices of `mesh` that are not points of the PLC (Mesh_3 resamples the surface).
std::size_t steiner_count(const Plc& plc, const Mesh& mesh) {
  std::set<std::array<double, 3>> input;
  std::size_t steiner = 0;
  for (std::size_t i = 0; i < plc.point_count(); ++i)
    input.insert({plc.points[3 * i], plc.points[3 * i + 1], plc.points[3 * i + 2]});
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    const double* p = &mesh.points[3 * v];
    steiner += input.count({p[0], p[1], p[2]}) == 0 ? 1 : 0;
  }
  return steiner;
}

class Cgal3dEngine : public Mesher {
 public:
  std::string name() const override { return "cgal3d"; }
  std::string description() const override {
    return "CGAL Mesh_3 from a closed triangle surface (Polyhedral_mesh_domain_3)";
  }
  Capabilities capabilities() const override {
    Capabilities c;
    c.dimension = 3;
    c.delaunay = false;
    c.conforming = false;
    c.radius_edge = true;
    c.keep_boundary = false;
    c.extra_points = false;
    c.regions = false;
    c.holes = false;
    c.options = {"facet_angle", "facet_size", "facet_distance", "lloyd", "odt", "perturb", "exude", "time_limit"};
    c.option_info = {
        {"facet_angle", 0, 30, 25, false, true, "the smallest angle of the new surface triangles, degrees"},
        {"facet_size", kSmallestLength, 1e300, std::nan(""), false, true,
         "the largest surface triangle's circumradius (default: the box diagonal / 20)"},
        {"facet_distance", kSmallestLength, 1e300, std::nan(""), false, true,
         "how far the new surface may lie from the input (default: the box diagonal / 500)"},
        {"lloyd", 0, 1, 0, true, false, "Lloyd optimisation of the cells (0/1)"},
        {"odt", 0, 1, 0, true, false, "ODT optimisation of the cells (0/1)"},
        {"perturb", 0, 1, 1, true, false, "sliver perturbation (0/1)"},
        {"exude", 0, 1, 1, true, false, "sliver exudation (0/1)"},
        {"time_limit", 0, 1e6, 30, false, false, "seconds for each of perturb and exude (0: to the end)"}};
    c.guarantees =
        "Resamples the surface within facet_distance of the input (its vertices are new); cells meet the "
        "radius-edge bound; the optimisers raise the smallest dihedral angles without a guarantee.";
    c.meshes_images = true;
    c.image_options = {"facet_angle", "facet_size", "facet_distance", "cell_size", "label_cell_size_L",
                       "isovalue",    "perturb",    "exude",          "time_limit"};
    return c;
  }

  MeshResult mesh_volume(const volume::Volume& image, const MeshRequest& request,
                         const CancelFlag* cancel) const override {
    return cgal3d_mesh_volume(*this, image, request, cancel);
  }

  MeshResult mesh(const MeshRequest& request, const CancelFlag* cancel) const override {
    check_request(*this, request);
    if (!in_worker()) {  // Mesh_3 runs in a worker process
      const SurfaceInput input = surface_input(request.input);
      const Settings settings = settings_for(request, input.diagonal);
      check_cell_budget(request, input, settings);
      // A facet distance far below the size of the surface (1e-6 of the elephant's: minutes and
      // counting; 1e-300: without end, at a few megabytes) may keep Mesh_3 from ending.
      std::string risk;
      if (settings.facet_distance > 0 && settings.facet_distance < kCloseDistance * input.diagonal)
        risk = "a facet distance below " + number_text(kCloseDistance) +
               " of the bounding box's diagonal (asked: " + number_text(settings.facet_distance) + ", the diagonal " +
               number_text(input.diagonal) + ")";
      return run_guarded(request, name(), risk, "ask for a larger facet_distance",
                         [&](const MeshRequest& r) { return mesh_in_worker(name(), r, cancel); });
    }
    const Plc& plc = request.input;
    const SurfaceInput input = surface_input(plc);
    const Settings settings = settings_for(request, input.diagonal);
    const auto start_time = std::chrono::steady_clock::now();
    auto work = [&]() -> std::string { return run_mesh3(plc, input, settings); };
    MeshResult result = begin_result(*this, request);
    WorkerReply reply = unpack_reply(run_isolated(work, cancel, "cgal3d", memory_budget_for(request)), "cgal3d");
    if (reply.lines.size() != 1) throw EngineError("cgal3d: malformed reply from the worker process");
    const std::string& which = reply.lines.front();  // the optimisers a time limit stopped, if any
    result.mesh = std::move(reply.mesh);
    MeshReport& report = result.report;
    report.options = settings.text();
    if (!which.empty()) {
      std::ostringstream w;
      w << which
        << (which.find(" and ") != std::string::npos ? " stopped at their time limit of "
                                                     : " stopped at its time limit of ")
        << settings.time_limit
        << " s: a second run may give a different mesh (engine option time_limit=0 runs to the end)";
      report.warnings.push_back(w.str());
    }
    finish_report(result, request, start_time);
    report.steiner_points = steiner_count(plc, result.mesh);
    report.warnings.push_back("cgal3d resamples the surface: its vertices are not the input points");
    return result;
  }
};

}  // namespace

std::unique_ptr<Mesher> make_cgal3d_engine() { return std::make_unique<Cgal3dEngine>(); }

}  // namespace amesh::engines
