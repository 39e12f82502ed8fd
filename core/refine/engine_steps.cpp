// Refinement's remeshing passes (see refine_detail.h): the thesis' barycentres and the engines'
// refinement of an existing mesh, with the checks that keep the boundary policy.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <map>
#include <sstream>

#include "core/engines/remesh.h"
#include "core/errors.h"
#include "core/geometry.h"
#include "core/hull.h"
#include "core/refine/refine_detail.h"
#include "core/refine/transfer.h"
#include "core/topology.h"

namespace amesh::refine::detail {
namespace {

// The boundary and interface faces by their corners' coordinates (vertex numbering aside).
std::vector<std::array<double, 9>> boundary_faces_key(const Mesh& m) {
  HullOptions h;
  h.interfaces = m.has_regions();
  h.compact = false;
  const Mesh faces = hull(m, h);
  std::vector<std::array<double, 9>> key;
  key.reserve(faces.cell_count());
  for (std::size_t f = 0; f < faces.cell_count(); ++f) {
    std::array<std::array<double, 3>, 3> corners{};
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t k = 0; k < 3; ++k)
        corners[i][k] = faces.points[static_cast<std::size_t>(faces.cells[f * 3 + i]) * 3 + k];
    std::sort(corners.begin(), corners.end());
    std::array<double, 9> flat{};
    for (std::size_t i = 0; i < 9; ++i) flat[i] = corners[i / 3][i % 3];
    key.push_back(flat);
  }
  std::sort(key.begin(), key.end());
  return key;
}

// The engine strategy's pass: the engine refines the mesh itself (TetGen's -r with -q, -O, -o/;
// -Y under keep), aiming at the target where the engine knows the measure.
// Delaunay refinement at this angle and below: CGAL's 2D mesher ends up to 20.7 degrees for
// certain, usually up to about 33.
constexpr double kEngineAngles2d[] = {30.0, 25.0, 20.7};

// 2D: CGAL's Delaunay refinement of the triangulation itself (its vertices stay, boundary and
// interface edges split at midpoints, so the domain's geometry and every region's area stay),
// at the target's angle where it has one (at most 33 degrees), otherwise 30; when it does not
// end within the cell budget, at the next lower angle.
Mesh engine_step_2d(const Mesh& mesh, const engines::Mesher& engine, const RefineParams& params, std::size_t limit,
                    const CancelFlag* cancel, std::string* note, double time_left) {
  engines::MeshRequest request;
  request.time_limit = time_left;
  request.input.dimension = 2;
  request.split_boundary = true;
  request.max_cells = limit;  // (the growth limit over the refinement's input, not this pass's)
  const Target& t = params.target;
  std::vector<double> angles(std::begin(kEngineAngles2d), std::end(kEngineAngles2d));
  if (t.classes.empty() && t.measure == QualityMeasure::MinAngle) {
    const double wanted = std::min(target_threshold(t) + 0.5, 33.0);
    std::erase_if(angles, [&](double a) { return a >= wanted; });
    angles.insert(angles.begin(), wanted);
  }
  std::string failures;
  for (const double angle : angles) {
    request.min_angle = angle;
    try {
      Mesh out = engine.refine_mesh(mesh, request, cancel).mesh;
      std::ostringstream n;
      n << "engine pass (" << engine.name() << " Delaunay refinement, " << std::setprecision(3) << angle << " deg)";
      if (!failures.empty()) n << " after " << failures;
      *note = n.str();
      return out;
    } catch (const engines::TimeLimitError&) {
      throw;
    } catch (const engines::EngineError&) {
      std::ostringstream f;
      f << (failures.empty() ? "" : ", ") << std::setprecision(3) << angle << " deg did not end";
      failures += f.str();
    }
  }
  throw engines::EngineError(engine.name() + ": Delaunay refinement did not end within the cell budget (" + failures +
                             ")");
}

// 3D: TetGen's -r (-q1.4/15 -O9/7 -o/135, -Y under keep and shape), the target's angle or
// radius-edge bound where it has one.
Mesh engine_step_3d(const Mesh& mesh, const engines::Mesher& engine, const RefineParams& params, std::size_t limit,
                    const CancelFlag* cancel, std::string* note, double time_left) {
  *note = "engine pass (TetGen -r)";
  engines::MeshRequest request;
  request.time_limit = time_left;
  request.input.dimension = 3;
  request.radius_edge = 1.4;
  request.min_dihedral = 15.0;
  request.split_boundary = params.boundary == BoundaryPolicy::Free;  // -Y under keep and shape
  request.engine_options["optimisation_level"] = 9;
  request.engine_options["optimisation_kinds"] = 7;
  request.engine_options["max_dihedral"] = 135;
  const Target& t = params.target;
  // TetGen's dihedral bound ends in practice up to about 20 degrees: on the shared elephant /18
  // gave 15,336 tetrahedra, /20 31,526, /22 did not end in 100 s and /30 ran out of memory after
  // 22 s; local improvement takes it on from there.
  if (t.classes.empty() && t.measure == QualityMeasure::MinAngle)
    request.min_dihedral = std::min(target_threshold(t), 18.0);
  if (t.classes.empty() && t.measure == QualityMeasure::MaxAngle)
    request.engine_options["max_dihedral"] = std::clamp(target_threshold(t), 91.0, 179.0);
  if (t.classes.empty() && t.measure == QualityMeasure::RadiusEdgeRatio)
    request.radius_edge = std::max(1.0, target_threshold(t));
  request.max_cells = limit;  // (the growth limit over the refinement's input, not this pass's)
  Mesh out = engine.refine_mesh(mesh, request, cancel).mesh;
  // TetGen's -Y keeps the boundary's geometry, yet its optimisation may flip faces within flat
  // facets: under keep the faces themselves must stay.
  if (params.boundary == BoundaryPolicy::Keep && boundary_faces_key(out) != boundary_faces_key(mesh))
    throw engines::EngineError(engine.name() +
                               " changed boundary or interface faces (flips within flat facets), which keep forbids; "
                               "the boundary policy shape allows it");
  return out;
}

}  // namespace

// The thesis' iteration: barycentres of the cells missing the target inserted, the domain
// remeshed by an engine with its boundary kept.
Mesh thesis_step(const Mesh& mesh, const std::vector<std::uint8_t>& missing, const std::string& engine_name,
                 const CancelFlag* cancel, double time_left) {
  std::vector<double> barycentres;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    if (!missing[c]) continue;
    const auto b = cell_barycentre(mesh, c);
    for (int k = 0; k < mesh.dimension; ++k) barycentres.push_back(b[static_cast<std::size_t>(k)]);
  }
  engines::MeshRequest request;
  request.split_boundary = false;
  request.time_limit = time_left;
  if (mesh.dimension == 3) {
    // Interior vertices stay; the boundary (and interfaces) are the facets of the request.
    HullOptions h;
    h.interfaces = mesh.has_regions();
    h.compact = false;
    const Mesh faces = hull(mesh, h);
    std::vector<std::uint8_t> on_boundary(mesh.vertex_count(), 0);
    for (Index v : faces.cells) on_boundary[static_cast<std::size_t>(v)] = 1;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
      if (!on_boundary[v])
        for (int k = 0; k < 3; ++k) request.extra_points.push_back(mesh.points[v * 3 + static_cast<std::size_t>(k)]);
    request.extra_points.insert(request.extra_points.end(), barycentres.begin(), barycentres.end());
    return engines::remesh(mesh, request, engine_name.empty() ? "tetgen" : engine_name, "mesh", cancel).mesh;
  }
  // 2D: every vertex and barycentre as a point, boundary and interface edges as segments, one
  // seed per connected piece of every region; whatever no seed reaches (holes) is dropped.
  engines::TrianglePslg pslg = engines::triangle_mesh_pslg(mesh);
  Plc plc = std::move(pslg.plc);
  plc.points.insert(plc.points.end(), barycentres.begin(), barycentres.end());
  const std::vector<Index>& seed_region = pslg.region_of_piece;
  request.input = std::move(plc);
  request.split_boundary = true;  // no size or angle bound: a constrained triangulation adds no point
  const auto engine = engines::make_engine(engine_name.empty() ? "cgal2d" : engine_name);
  engines::check_request(*engine, request);
  const Mesh out = engine->mesh(request, cancel).mesh;
  Mesh kept;
  kept.dimension = 2;
  kept.cell_dimension = 2;
  kept.points = out.points;
  for (std::size_t c = 0; c < out.cell_count(); ++c) {
    const Index attribute = out.has_regions() ? out.regions[c] : 0;
    if (attribute <= 0 || attribute > static_cast<Index>(seed_region.size())) continue;
    kept.cells.insert(kept.cells.end(), out.cells.begin() + static_cast<std::ptrdiff_t>(c * 3),
                      out.cells.begin() + static_cast<std::ptrdiff_t>(c * 3 + 3));
    if (mesh.has_regions()) kept.regions.push_back(seed_region[static_cast<std::size_t>(attribute - 1)]);
  }
  return compact_vertices(kept);
}

// `limit`: the cells allowed (the growth limit over the refinement's input).
Mesh engine_step(const Mesh& mesh, const RefineParams& params, std::size_t limit, const CancelFlag* cancel,
                 std::string* note, double time_left) {
  const auto engine =
      engines::make_engine(params.engine.empty() ? engines::default_engine(mesh.dimension) : params.engine);
  if (!engine->capabilities().refines_meshes)
    throw InvalidArgumentError("refine: engine " + engine->name() + " cannot refine an existing mesh (" +
                               (mesh.dimension == 2 ? "cgal2d" : "tetgen") + " can)");
  if (engine->capabilities().dimension != mesh.dimension)
    throw InvalidArgumentError("refine: engine " + engine->name() + " meshes in " +
                               std::to_string(engine->capabilities().dimension) + "D, the mesh is " +
                               std::to_string(mesh.dimension) + "D");
  Mesh out = mesh.dimension == 2 ? engine_step_2d(mesh, *engine, params, limit, cancel, note, time_left)
                                 : engine_step_3d(mesh, *engine, params, limit, cancel, note, time_left);
  // (TetGen does not stop at the request's cell budget; its memory limit is far above it.)
  if (out.cell_count() > limit) {
    char growth[32];
    std::snprintf(growth, sizeof growth, "%g", params.max_growth);
    throw engines::EngineError(engine->name() + "'s mesh has " + std::to_string(out.cell_count()) +
                               " cells, more than the growth limit (" + growth +
                               " x the input's cells: " + std::to_string(limit) + ")");
  }
  transfer_attributes(mesh, out);
  if (params.boundary == BoundaryPolicy::Shape) {
    // Flips within facets it judged flat (3D) and split edges (2D) must leave every region's
    // volume where it was.
    std::map<Index, double> before, after;
    for (std::size_t c = 0; c < mesh.cell_count(); ++c)
      before[mesh.has_regions() ? mesh.regions[c] : 0] += cell_measure(mesh, c);
    for (std::size_t c = 0; c < out.cell_count(); ++c)
      after[out.has_regions() ? out.regions[c] : 0] += cell_measure(out, c);
    for (const auto& [region, volume] : before) {
      const auto it = after.find(region);
      // (Summed in cell order: the rounding grows with the count.)
      const double tolerance = 1e-13 * std::sqrt(static_cast<double>(out.cell_count()) + 100.0) * std::abs(volume);
      if (before.size() != after.size() || it == after.end() || !(std::abs(it->second - volume) <= tolerance))
        throw engines::EngineError(engine->name() + " changed the volume of region " + std::to_string(region) +
                                   ", which shape forbids");
    }
  }
  return out;
}

}  // namespace amesh::refine::detail
