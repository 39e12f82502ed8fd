#include "core/refine/refine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <numeric>
#include <sstream>

#include "core/engines/mesher.h"
#include "core/engines/remesh.h"
#include "core/errors.h"
#include "core/geometry.h"
#include "core/hull.h"
#include "core/refine/improve.h"
#include "core/topology.h"

namespace amesh::refine {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

QualityMeasure objective_measure(const Target& t) { return t.classes.empty() ? t.measure : QualityMeasure::Shape; }

double threshold_of(const Target& t) { return t.threshold >= 0.0 ? t.threshold : default_threshold(t.measure); }

bool misses(double value, QualityMeasure measure, double threshold) {
  if (std::isnan(value)) return true;
  return lower_is_worse(measure) ? value < threshold : value > threshold;
}

// The state of one mesh for the history: worst, missing cells, class counts.
struct Evaluated {
  Iteration row;
  std::vector<std::uint8_t> missing;
};

Evaluated evaluate(const Mesh& mesh, const Target& target) {
  Evaluated e;
  const QualityMeasure measure = objective_measure(target);
  const std::vector<double> values = cell_quality(mesh, measure);
  const QualitySummary s = quality_summary(values, measure);
  const Classification classification = classify_cells(mesh);
  e.row.worst = s.worst;
  e.row.cells = mesh.cell_count();
  e.row.vertices = mesh.vertex_count();
  e.row.classes = class_counts(classification);
  e.missing.assign(mesh.cell_count(), 0);
  if (target.classes.empty()) {
    const double threshold = threshold_of(target);
    for (std::size_t c = 0; c < values.size(); ++c) e.missing[c] = misses(values[c], measure, threshold) ? 1 : 0;
  } else {
    for (Index c : filter_cells(classification, target.classes, target.min_degree)) e.missing[static_cast<std::size_t>(c)] = 1;
  }
  e.row.below = static_cast<std::size_t>(std::count(e.missing.begin(), e.missing.end(), std::uint8_t{1}));
  return e;
}

// a better than b: a better worst value, or the same worst with fewer cells missing the target.
bool better(const Iteration& a, const Iteration& b, QualityMeasure measure) {
  const double oa = detail::Improver::to_objective(measure, a.worst);
  const double ob = detail::Improver::to_objective(measure, b.worst);
  if (oa > ob) return true;
  return oa == ob && a.below < b.below;
}

std::string describe(const Iteration& row, QualityMeasure measure) {
  std::ostringstream s;
  s << "worst " << measure_name(measure) << ' ' << std::setprecision(4) << row.worst << ", " << row.below
    << " cells missing the target, " << row.cells << " cells";
  return s.str();
}

void check_params(const RefineParams& p) {
  if (p.target.threshold >= 0.0 && !std::isfinite(p.target.threshold))
    throw InvalidArgumentError("refine: the threshold must be a finite number");
  if (!p.target.classes.empty() && !(p.target.min_degree >= 0.0 && p.target.min_degree <= 100.0))
    throw InvalidArgumentError("refine: the minimum class degree must lie in 0..100 %");
  if (p.max_iterations < 0) throw InvalidArgumentError("refine: the number of iterations must not be negative");
  if (!(p.time_limit >= 0.0)) throw InvalidArgumentError("refine: the time limit must not be negative");
  if (!(p.max_growth >= 1.0) || !std::isfinite(p.max_growth))
    throw InvalidArgumentError("refine: the cell growth limit must be at least 1");
}

// The thesis' iteration: barycentres of the cells missing the target inserted, the domain
// remeshed by an engine with its boundary kept.
Mesh thesis_step(const Mesh& mesh, const std::vector<std::uint8_t>& missing, const std::string& engine_name,
                 const CancelFlag* cancel) {
  std::vector<double> barycentres;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    if (!missing[c]) continue;
    const auto b = cell_barycentre(mesh, c);
    for (int k = 0; k < mesh.dimension; ++k) barycentres.push_back(b[static_cast<std::size_t>(k)]);
  }
  engines::MeshRequest request;
  request.split_boundary = false;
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
  Plc plc;
  plc.dimension = 2;
  plc.points = mesh.points;
  plc.points.insert(plc.points.end(), barycentres.begin(), barycentres.end());
  HullOptions h;
  h.interfaces = mesh.has_regions();
  h.compact = false;
  const Mesh edges = hull(mesh, h);
  plc.segments = edges.cells;
  const std::vector<Index> neighbours = cell_neighbours(mesh);
  std::vector<Index> component(mesh.cell_count(), -1);
  std::vector<Index> seed_region;
  const std::vector<double> shape = cell_quality(mesh, QualityMeasure::Shape);
  for (std::size_t start = 0; start < mesh.cell_count(); ++start) {
    if (component[start] >= 0) continue;
    const auto id = static_cast<Index>(seed_region.size());
    const Index region = mesh.has_regions() ? mesh.regions[start] : 0;
    std::vector<std::size_t> stack{start};
    component[start] = id;
    std::size_t best = start;
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      if (shape[c] > shape[best]) best = c;
      for (int i = 0; i < 3; ++i) {
        const Index n = neighbours[c * 3 + static_cast<std::size_t>(i)];
        if (n < 0 || component[static_cast<std::size_t>(n)] >= 0) continue;
        if (mesh.has_regions() && mesh.regions[static_cast<std::size_t>(n)] != region) continue;
        component[static_cast<std::size_t>(n)] = id;
        stack.push_back(static_cast<std::size_t>(n));
      }
    }
    PlcRegion r;
    const auto b = cell_barycentre(mesh, best);
    r.point = {b[0], b[1], 0.0};
    r.attribute = id + 1;
    plc.regions.push_back(r);
    seed_region.push_back(region);
  }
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

}  // namespace

double default_threshold(QualityMeasure measure) {
  switch (measure) {
    case QualityMeasure::Shape: return 0.3;
    case QualityMeasure::RadiusRatio: return 0.3;
    case QualityMeasure::MinAngle: return 30.0;
    case QualityMeasure::MaxAngle: return 140.0;
    case QualityMeasure::RadiusEdgeRatio: return 2.0;
  }
  return 0.3;
}

std::string_view boundary_policy_name(BoundaryPolicy policy) {
  switch (policy) {
    case BoundaryPolicy::Keep: return "keep";
    case BoundaryPolicy::Shape: return "shape";
    case BoundaryPolicy::Free: return "free";
  }
  return "keep";
}

BoundaryPolicy parse_boundary_policy(std::string_view name) {
  if (name == "keep") return BoundaryPolicy::Keep;
  if (name == "shape") return BoundaryPolicy::Shape;
  if (name == "free") return BoundaryPolicy::Free;
  throw InvalidArgumentError("unknown boundary policy '" + std::string(name) + "' (keep, shape or free)");
}

std::string_view strategy_name(Strategy strategy) {
  switch (strategy) {
    case Strategy::Improve: return "improve";
    case Strategy::Thesis: return "thesis";
    case Strategy::Engine: return "engine";
  }
  return "improve";
}

Strategy parse_strategy(std::string_view name) {
  if (name == "improve") return Strategy::Improve;
  if (name == "thesis") return Strategy::Thesis;
  if (name == "engine") return Strategy::Engine;
  throw InvalidArgumentError("unknown refinement strategy '" + std::string(name) + "' (improve, thesis or engine)");
}

std::vector<std::uint8_t> cells_missing(const Mesh& mesh, const Target& target) { return evaluate(mesh, target).missing; }

RefineResult refine(const Mesh& input, const RefineParams& params, Progress* progress, const std::string& name) {
  const auto start = Clock::now();
  validate(input, name);
  check_params(params);
  if (!((input.dimension == 2 && input.cell_dimension == 2) || (input.dimension == 3 && input.cell_dimension == 3)))
    throw InvalidMeshError(name + ": refinement needs triangles in the plane or tetrahedra (this mesh has " +
                           std::string(cell_kind_plural(input.cell_dimension)) + " in R^" + std::to_string(input.dimension) + ")");
  if (input.cell_count() == 0) throw InvalidMeshError(name + ": the mesh has no cells");
  if (params.strategy == Strategy::Engine && input.dimension != 3)
    throw InvalidArgumentError("refine: the engine strategy (TetGen's -r) needs a tetrahedral mesh");

  RefineResult result;
  const OrientationCount orientation = count_orientations(input);
  if (orientation.mixed()) {
    std::size_t first = 0;
    const bool minority_negative = orientation.negative <= orientation.positive;
    for (std::size_t c = 0; c < input.cell_count(); ++c) {
      const int o = cell_orientation(input, c);
      if ((minority_negative && o < 0) || (!minority_negative && o > 0)) {
        first = c;
        break;
      }
    }
    throw InvalidMeshError(name + ": " + std::to_string(std::min(orientation.negative, orientation.positive)) + " of " +
                           std::to_string(input.cell_count()) + " cells are inverted (cell " + std::to_string(first) +
                           " is the first); refinement needs a consistently oriented mesh");
  }
  Mesh work = input;
  if (orientation.consistently_flipped()) {
    flip_cells(work);
    result.flipped_input = true;
    result.warnings.push_back("every cell is negatively oriented: refined as its mirror, returned with the input's orientation");
  }

  const Target& target = params.target;
  const QualityMeasure measure = objective_measure(target);
  const std::size_t max_cells = static_cast<std::size_t>(std::ceil(params.max_growth * static_cast<double>(input.cell_count())));
  const CancelFlag* cancel = progress ? progress->cancel_flag() : nullptr;
  auto time_up = [&] { return params.time_limit > 0.0 && seconds_since(start) >= params.time_limit; };

  progress_stage(progress, "evaluating the input");
  Evaluated current = evaluate(work, target);
  current.row.iteration = 0;
  current.row.note = "input";
  current.row.seconds = seconds_since(start);
  result.history.push_back(current.row);
  if (params.on_iteration) params.on_iteration(current.row, nullptr);
  Iteration best_row = current.row;
  Mesh best = work;
  const int total = std::max(1, params.max_iterations);

  std::unique_ptr<detail::Improver> improver;
  if (params.strategy == Strategy::Improve)
    improver = detail::Improver::make(work, measure, params.boundary, params.insertion, max_cells);
  const double requeue = target.classes.empty() ? detail::Improver::to_objective(measure, threshold_of(target)) : -HUGE_VAL;

  result.reason = "the iteration limit was reached";
  for (int it = 1; it <= params.max_iterations; ++it) {
    if (current.row.below == 0) {
      result.reason = "the target is met";
      break;
    }
    progress_check(progress);
    if (time_up()) {
      result.reason = "the time limit was reached";
      break;
    }
    if (progress) progress->stage("iteration " + std::to_string(it) + "/" + std::to_string(total) + ": " + describe(current.row, measure));
    const auto t0 = Clock::now();
    Mesh next;
    std::size_t operations = 0;
    std::string note;
    if (params.strategy == Strategy::Improve) {
      const auto stats = improver->pass(current.missing, requeue, [&] { return (cancel && cancel->load()) || time_up(); });
      progress_check(progress);
      operations = stats.operations();
      note = stats.note();
      next = improver->mesh();
    } else if (params.strategy == Strategy::Thesis) {
      next = thesis_step(work, current.missing, params.engine, cancel);
      operations = current.row.below;
      note = "inserted " + std::to_string(current.row.below) + " barycentres, remeshed";
    } else {
      throw InvalidArgumentError("refine: the engine strategy is not available in this build");
    }
    Evaluated e = evaluate(next, target);
    e.row.iteration = it;
    e.row.seconds = seconds_since(t0);
    e.row.operations = operations;
    e.row.note = note;
    result.history.push_back(e.row);
    if (progress) progress->set(static_cast<double>(it) / total);
    if ((progress && progress->wants_results()) || params.on_iteration) {
      auto shared = std::make_shared<const Mesh>(next);
      if (progress && progress->wants_results()) progress->publish("iteration " + std::to_string(it), shared);
      if (params.on_iteration) params.on_iteration(e.row, shared);
    }
    const bool improved = better(e.row, best_row, measure);
    if (improved) {
      best_row = e.row;
      best = next;
      result.best_iteration = static_cast<std::size_t>(it);
    }
    if (params.strategy == Strategy::Thesis) {
      // The thesis' method goes on from its own result, better or not.
      work = std::move(next);
    }
    current = std::move(e);
    if (operations == 0) {
      result.reason = "no operation improves the cells that miss the target";
      break;
    }
    if (current.row.cells >= max_cells) {
      result.reason = "the cell growth limit was reached";
      break;
    }
  }
  if (current.row.below == 0 && best_row.below == 0) result.reason = "the target is met";

  if (improver && params.boundary == BoundaryPolicy::Keep) {
    const double bound = improver->face_bound(&result.bound_face);
    if (bound < HUGE_VAL) result.boundary_bound = lower_is_worse(measure) ? bound : -bound;
    const double angle = improver->angle_bound(&result.angle_bound_at);
    if (angle < HUGE_VAL) result.angle_bound = angle;
  }
  result.changed = result.best_iteration > 0;
  result.target_met = best_row.below == 0;
  if (result.changed) {
    result.mesh = std::move(best);
    if (result.flipped_input) flip_cells(result.mesh);
  } else {
    result.mesh = input;
    if (result.history.front().below == 0) {
      result.reason = "the input already meets the target";
    } else {
      result.reason = "nothing improved the worst cell (" + result.reason + "); the input is returned unchanged";
    }
  }
  result.seconds = seconds_since(start);
  return result;
}

}  // namespace amesh::refine
