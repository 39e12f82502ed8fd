#include "core/engines/remesh.h"

#include "core/engines/planar_domain.h"
#include "core/engines/worker_process.h"

#include <map>

#include "core/geometry.h"
#include "core/hull.h"
#include "core/quality.h"
#include "core/topology.h"

namespace amesh::engines {

namespace {

// The PSLG without the points no segment uses (a mesh's inner vertices), segments renumbered.
void drop_free_points(Plc& plc) {
  std::vector<Index> number(plc.point_count(), -1);
  std::vector<double> points;
  for (Index& v : plc.segments) {
    const auto old = static_cast<std::size_t>(v);
    if (number[old] < 0) {
      number[old] = static_cast<Index>(points.size() / 2);
      points.insert(points.end(), {plc.points[2 * old], plc.points[2 * old + 1]});
    }
    v = number[old];
  }
  plc.points = std::move(points);
  plc.point_markers.clear();
}

}  // namespace

RemeshPlan plan_remesh(const Mesh& input, const MeshRequest& options, const std::string& name, bool keep_vertices,
                       const CancelFlag* cancel) {
  RemeshPlan plan;
  plan.request = options;
  Plc plc;
  if (input.cell_dimension == 3) {
    // Boundary plus region interfaces as facets, one seed per region (the barycentre of the
    // region's best-shaped cell, which lies strictly inside it). Cavities of the input get no
    // seed; the cells the engine puts there carry another region id and are removed. A mesh
    // without regions is seeded as region 0 for this and gets no regions back.
    HullOptions h;
    h.interfaces = input.has_regions();
    const Mesh faces = hull(input, h);
    plc = plc_from_surface(faces);
    const std::vector<double> shape = cell_quality(input, QualityMeasure::Shape);
    std::map<Index, std::size_t> best;
    for (std::size_t c = 0; c < input.cell_count(); ++c) {
      const Index region = input.has_regions() ? input.regions[c] : 0;
      auto it = best.find(region);
      if (it == best.end() || shape[c] > shape[it->second]) best[region] = c;
    }
    for (const auto& [region, cell] : best) {
      PlcRegion r;
      r.point = cell_barycentre(input, cell);
      r.attribute = region;
      plc.regions.push_back(r);
      plan.keep.insert(region);
    }
    plan.volume_input = true;
    plan.drop_regions = !input.has_regions();
  } else if (input.cell_dimension == 2 && input.dimension == 3) {
    if (hull(input).cell_count() != 0)
      throw InvalidMeshError(name + ": the surface is not closed (it has boundary edges)");
    plc = plc_from_surface(input);
  } else if (input.cell_dimension == 2 && input.dimension == 2) {
    // The boundary and region interfaces as segments, a seed per connected piece of every region
    // (mapped back to the region by finish_remesh), a hole seed in every bounded gap.
    TrianglePslg pslg = triangle_mesh_pslg(compact_vertices(input));
    plc = std::move(pslg.plc);
    if (!keep_vertices) drop_free_points(plc);  // (before the hole seeds: they depend on the segments only)
    plc.holes = hole_seeds(plc, cancel);
    plan.plane_input = true;
    plan.region_of_piece = std::move(pslg.region_of_piece);
    plan.drop_regions = !input.has_regions();
  } else {
    throw InvalidMeshError(name +
                           ": remesh needs a tetrahedral mesh, a closed triangle surface in R^3 or a triangle mesh "
                           "in the plane");
  }
  plan.request.input = std::move(plc);
  return plan;
}

void fit_plan(RemeshPlan& plan, const Mesher& engine) {
  if (!plan.volume_input || engine.capabilities().regions || plan.keep.size() > 1) return;
  plan.request.input.regions.clear();
  if (!plan.drop_regions && plan.keep.size() == 1) plan.single_region = *plan.keep.begin();
}

void finish_remesh(MeshResult& result, const RemeshPlan& plan) {
  Mesh& m = result.mesh;
  if (plan.plane_input) {
    if (plan.drop_regions) {
      m.regions.clear();
      return;
    }
    if (m.regions.size() != m.cell_count())
      throw EngineError(result.report.engine + ": the remeshed triangles carry no pieces of the input");
    for (Index& region : m.regions) {
      if (region <= 0 || region > static_cast<Index>(plan.region_of_piece.size()))
        throw EngineError(result.report.engine + ": a remeshed triangle lies in no piece of the input");
      region = plan.region_of_piece[static_cast<std::size_t>(region - 1)];
    }
    return;
  }
  if (plan.volume_input && !m.has_regions() && plan.single_region)
    m.regions.assign(m.cell_count(), *plan.single_region);
  if (!plan.volume_input || !m.has_regions()) return;
  Mesh kept;
  kept.dimension = m.dimension;
  kept.cell_dimension = m.cell_dimension;
  kept.points = m.points;
  const auto k = static_cast<std::size_t>(m.vertices_per_cell());
  std::size_t removed = 0;
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    if (!plan.keep.count(m.regions[c])) {
      ++removed;
      continue;
    }
    kept.cells.insert(kept.cells.end(), m.cells.begin() + static_cast<std::ptrdiff_t>(c * k),
                      m.cells.begin() + static_cast<std::ptrdiff_t>((c + 1) * k));
    if (!plan.drop_regions) kept.regions.push_back(m.regions[c]);
  }
  if (removed > 0)
    result.report.warnings.push_back(std::to_string(removed) + " cells in cavities of the input removed");
  m = compact_vertices(kept);
  result.report.vertices = m.vertex_count();
  result.report.cells = m.cell_count();
}

TrianglePslg triangle_mesh_pslg(const Mesh& mesh) {
  TrianglePslg out;
  Plc& plc = out.plc;
  plc.dimension = 2;
  plc.points = mesh.points;
  HullOptions h;
  h.interfaces = mesh.has_regions();
  h.compact = false;
  plc.segments = hull(mesh, h).cells;
  const std::vector<Index> neighbours = cell_neighbours(mesh);
  const std::vector<double> shape = cell_quality(mesh, QualityMeasure::Shape);
  std::vector<std::uint8_t> seen(mesh.cell_count(), 0);
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < mesh.cell_count(); ++start) {
    if (seen[start]) continue;
    const Index region = mesh.has_regions() ? mesh.regions[start] : 0;
    seen[start] = 1;
    stack.assign(1, start);
    std::size_t best = start;
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      if (shape[c] > shape[best]) best = c;
      for (std::size_t i = 0; i < 3; ++i) {
        const Index n = neighbours[c * 3 + i];
        if (n < 0 || seen[static_cast<std::size_t>(n)]) continue;
        if (mesh.has_regions() && mesh.regions[static_cast<std::size_t>(n)] != region) continue;
        seen[static_cast<std::size_t>(n)] = 1;
        stack.push_back(static_cast<std::size_t>(n));
      }
    }
    PlcRegion r;
    const auto b = cell_barycentre(mesh, best);
    r.point = {b[0], b[1], 0.0};
    r.attribute = static_cast<double>(out.region_of_piece.size() + 1);
    plc.regions.push_back(r);
    out.region_of_piece.push_back(region);
  }
  return out;
}

MeshResult naming_input(const std::string& name, const std::function<MeshResult()>& run) {
  if (name.empty()) return run();
  const auto named = [&name](const Error& e) {
    const std::string what = e.what();
    return what.find(name) == std::string::npos ? name + ": " + what : what;
  };
  try {
    return run();
  } catch (const TimeLimitError& e) {
    throw TimeLimitError(named(e), e.remedy());
  } catch (const WorkerError& e) {
    throw WorkerError(named(e), e.remedy());
  } catch (const EngineError& e) {
    throw EngineError(named(e), e.remedy());
  } catch (const InvalidMeshError& e) {
    throw InvalidMeshError(named(e), e.remedy());
  }
}

MeshResult remesh(const Mesh& input, const MeshRequest& options, const std::string& engine, const std::string& name,
                  const CancelFlag* cancel, Progress* progress) {
  if (!cancel && progress) cancel = progress->cancel_flag();
  progress_stage(progress, "extracting the hull and region interfaces");
  RemeshPlan plan = plan_remesh(input, options, name, false, cancel);
  auto mesher = make_engine(engine);
  fit_plan(plan, *mesher);
  check_cancel(cancel);
  progress_set(progress, 0.05);
  if (progress) progress->stage_of_unknown_length("meshing with " + engine);
  MeshResult result = naming_input(name, [&] { return mesher->mesh(plan.request, cancel); });
  progress_set(progress, 0.95);
  progress_stage(progress, "removing cavities");
  finish_remesh(result, plan);
  progress_set(progress, 1.0);
  return result;
}

}  // namespace amesh::engines
