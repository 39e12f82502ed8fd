#include "core/refine/refine.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>

#include "core/engines/mesher.h"
#include "core/engines/remesh.h"
#include "core/errors.h"
#include "core/geometry.h"
#include "core/hull.h"
#include "core/refine/improve.h"
#include "core/refine/transfer.h"
#include "core/topology.h"

namespace amesh::refine {
namespace {

using Clock = std::chrono::steady_clock;

// Iterations without a better mesh after which a run of local improvement ends.
constexpr std::size_t kStallIterations = 10;

void stop(RefineResult& result, StopReason why, std::string text) {
  result.stop = why;
  result.reason = std::move(text);
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

QualityMeasure objective_measure(const Target& t) { return t.classes.empty() ? t.measure : QualityMeasure::Shape; }

double threshold_of(const Target& t) { return t.threshold >= 0.0 ? t.threshold : default_threshold(t.measure); }

bool misses(double value, QualityMeasure measure, double threshold) {
  if (std::isnan(value)) return true;
  return lower_is_worse(measure) ? value < threshold : value > threshold;
}

// The target's measure and its further bounds, each with its threshold (empty without bounds).
std::vector<Bound> bounds_of(const Target& t) {
  if (t.also.empty() || !t.classes.empty()) return {};
  std::vector<Bound> all{{t.measure, threshold_of(t)}};
  all.insert(all.end(), t.also.begin(), t.also.end());
  return all;
}

// The state of one mesh for the history: worst, missing cells, class counts.
struct Evaluated {
  Iteration row;
  std::vector<std::uint8_t> missing;
};

// `known`: the objective measure's values of the cells when the caller has them (then no class
// counts unless the target needs the classification).
Evaluated evaluate(const Mesh& mesh, const Target& target, const std::vector<double>* known = nullptr) {
  Evaluated e;
  const QualityMeasure measure = objective_measure(target);
  const bool reuse = known && known->size() == mesh.cell_count();
  const std::vector<double> computed = reuse ? std::vector<double>{} : cell_quality(mesh, measure);
  const std::vector<double>& values = reuse ? *known : computed;
  const QualitySummary s = quality_summary(values, measure);
  const bool classify = !reuse || !target.classes.empty();
  const Classification classification = classify ? classify_cells(mesh) : Classification{};
  e.row.worst = s.worst;
  e.row.cells = mesh.cell_count();
  e.row.vertices = mesh.vertex_count();
  if (classify) e.row.classes = class_counts(classification);
  e.missing.assign(mesh.cell_count(), 0);
  if (target.classes.empty()) {
    const double threshold = threshold_of(target);
    for (std::size_t c = 0; c < values.size(); ++c) e.missing[c] = misses(values[c], measure, threshold) ? 1 : 0;
    if (!target.also.empty()) {
      std::vector<double> relative(values.size());
      for (std::size_t c = 0; c < values.size(); ++c) relative[c] = relative_to_bound(measure, values[c], threshold);
      for (const Bound& b : target.also) {
        const std::vector<double> more = b.measure == measure ? values : cell_quality(mesh, b.measure);
        e.row.also_worst.push_back(quality_summary(more, b.measure).worst);
        for (std::size_t c = 0; c < more.size(); ++c) {
          if (misses(more[c], b.measure, b.threshold)) e.missing[c] = 1;
          relative[c] = std::min(relative[c], relative_to_bound(b.measure, more[c], b.threshold));
        }
      }
      e.row.relative = relative.empty() ? HUGE_VAL : *std::min_element(relative.begin(), relative.end());
    }
  } else {
    for (Index c : filter_cells(classification, target.classes, target.min_degree))
      e.missing[static_cast<std::size_t>(c)] = 1;
  }
  e.row.below = static_cast<std::size_t>(std::count(e.missing.begin(), e.missing.end(), std::uint8_t{1}));
  return e;
}

// a better than b: a better worst value, or the same worst with fewer cells missing the target.
bool better(const Iteration& a, const Iteration& b, QualityMeasure measure) {
  if (!std::isnan(a.relative) && !std::isnan(b.relative)) {
    if (a.relative != b.relative) return a.relative > b.relative;
    return a.below < b.below;
  }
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

// A threshold a value can be taken relative to (see relative_to_bound); `what` names it.
void check_bound(QualityMeasure measure, double threshold, const std::string& what) {
  if (!valid_bound(measure, threshold))
    throw InvalidArgumentError("refine: " + what + " (" + std::string(measure_name(measure)) + ") must be " +
                               valid_bound_text(measure));
}

void check_params(const RefineParams& p) {
  if (p.target.threshold >= 0.0 && !std::isfinite(p.target.threshold))
    throw InvalidArgumentError("refine: the threshold must be a finite number");
  if (!p.target.also.empty()) {
    if (!p.target.classes.empty())
      throw InvalidArgumentError("refine: further bounds (also) go with a measure target, not with a class filter");
    check_bound(p.target.measure, threshold_of(p.target), "the target's threshold with further bounds");
    for (std::size_t k = 0; k < p.target.also.size(); ++k) {
      const Bound& b = p.target.also[k];
      check_bound(b.measure, b.threshold, "a further bound");
      // (Two bounds of one measure: one of them is the one that counts, and the other only confuses.)
      if (b.measure == p.target.measure)
        throw InvalidArgumentError("refine: a further bound repeats the target's measure (" +
                                   std::string(measure_name(b.measure)) + "); change the target's threshold instead");
      for (std::size_t j = 0; j < k; ++j)
        if (p.target.also[j].measure == b.measure)
          throw InvalidArgumentError("refine: two further bounds of " + std::string(measure_name(b.measure)));
    }
  }
  // (A class target judges by its classes alone: a threshold beside it would be ignored.)
  if (!p.target.classes.empty() && p.target.threshold >= 0.0)
    throw InvalidArgumentError("refine: a class target takes no threshold (the classes decide which cells miss it)");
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
                    const CancelFlag* cancel, std::string* note) {
  engines::MeshRequest request;
  request.input.dimension = 2;
  request.split_boundary = true;
  request.max_cells = limit;  // (the growth limit over the refinement's input, not this pass's)
  const Target& t = params.target;
  std::vector<double> angles(std::begin(kEngineAngles2d), std::end(kEngineAngles2d));
  if (t.classes.empty() && t.measure == QualityMeasure::MinAngle) {
    const double wanted = std::min(threshold_of(t) + 0.5, 33.0);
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
    } catch (const engines::EngineError& e) {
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
                    const CancelFlag* cancel, std::string* note) {
  *note = "engine pass (TetGen -r)";
  engines::MeshRequest request;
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
    request.min_dihedral = std::min(threshold_of(t), 18.0);
  if (t.classes.empty() && t.measure == QualityMeasure::MaxAngle)
    request.engine_options["max_dihedral"] = std::clamp(threshold_of(t), 91.0, 179.0);
  if (t.classes.empty() && t.measure == QualityMeasure::RadiusEdgeRatio)
    request.radius_edge = std::max(1.0, threshold_of(t));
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

// `limit`: the cells allowed (the growth limit over the refinement's input).
Mesh engine_step(const Mesh& mesh, const RefineParams& params, std::size_t limit, const CancelFlag* cancel,
                 std::string* note) {
  const auto engine =
      engines::make_engine(params.engine.empty() ? engines::default_engine(mesh.dimension) : params.engine);
  if (!engine->capabilities().refines_meshes)
    throw InvalidArgumentError("refine: engine " + engine->name() + " cannot refine an existing mesh (" +
                               (mesh.dimension == 2 ? "cgal2d" : "tetgen") + " can)");
  if (engine->capabilities().dimension != mesh.dimension)
    throw InvalidArgumentError("refine: engine " + engine->name() + " meshes in " +
                               std::to_string(engine->capabilities().dimension) + "D, the mesh is " +
                               std::to_string(mesh.dimension) + "D");
  Mesh out = mesh.dimension == 2 ? engine_step_2d(mesh, *engine, params, limit, cancel, note)
                                 : engine_step_3d(mesh, *engine, params, limit, cancel, note);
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

}  // namespace

std::string_view stop_reason_name(StopReason reason) {
  switch (reason) {
    case StopReason::TargetMet:
      return "target-met";
    case StopReason::InputMeetsTarget:
      return "input-meets-target";
    case StopReason::IterationLimit:
      return "iteration-limit";
    case StopReason::TimeLimit:
      return "time-limit";
    case StopReason::GrowthLimit:
      return "growth-limit";
    case StopReason::NoOperation:
      return "no-operation";
    case StopReason::Stalled:
      return "stalled";
    case StopReason::EngineUnusable:
      return "engine-unusable";
    case StopReason::EngineFailed:
      return "engine-failed";
    case StopReason::EngineNoGain:
      return "engine-no-gain";
  }
  return "?";
}

std::string_view boundary_policy_name(BoundaryPolicy policy) {
  switch (policy) {
    case BoundaryPolicy::Keep:
      return "keep";
    case BoundaryPolicy::Shape:
      return "shape";
    case BoundaryPolicy::Free:
      return "free";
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
    case Strategy::Improve:
      return "improve";
    case Strategy::Thesis:
      return "thesis";
    case Strategy::Engine:
      return "engine";
    case Strategy::Combined:
      return "combined";
    case Strategy::Auto:
      return "auto";
  }
  return "improve";
}

Strategy parse_strategy(std::string_view name) {
  if (name == "improve") return Strategy::Improve;
  if (name == "thesis") return Strategy::Thesis;
  if (name == "engine") return Strategy::Engine;
  if (name == "combined") return Strategy::Combined;
  if (name == "auto") return Strategy::Auto;
  throw InvalidArgumentError("unknown refinement strategy '" + std::string(name) +
                             "' (auto, improve, combined, engine or thesis)");
}

std::vector<std::uint8_t> cells_missing(const Mesh& mesh, const Target& target) {
  return evaluate(mesh, target).missing;
}
Iteration evaluate_target(const Mesh& mesh, const Target& target, const std::vector<double>* values) {
  return evaluate(mesh, target, values).row;
}
bool better_iteration(const Iteration& a, const Iteration& b, const Target& target) {
  return better(a, b, objective_measure(target));
}

RefineResult refine_one(const Mesh& input, const RefineParams& params, Progress* progress, const std::string& name) {
  const auto start = Clock::now();
  validate(input, name);
  check_params(params);
  if (!((input.dimension == 2 && input.cell_dimension == 2) || (input.dimension == 3 && input.cell_dimension == 3)))
    throw InvalidMeshError(name + ": refinement needs triangles in the plane or tetrahedra (this mesh has " +
                           std::string(cell_kind_plural(input.cell_dimension)) + " in R^" +
                           std::to_string(input.dimension) + ")");
  if (input.cell_count() == 0) throw InvalidMeshError(name + ": the mesh has no cells");
  const bool uses_engine = params.strategy == Strategy::Engine || params.strategy == Strategy::Combined;
  if (uses_engine && input.dimension == 2 && params.boundary == BoundaryPolicy::Keep)
    throw InvalidArgumentError(
        "refine: the " + std::string(strategy_name(params.strategy)) +
        " strategy in 2D (CGAL's Delaunay refinement) splits boundary edges, which the boundary policy keep forbids; "
        "use the policy shape (the domain's geometry stays) or free");

  RefineResult result;
  result.strategy_used = params.strategy;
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
    result.warnings.push_back(
        "every cell is negatively oriented: refined as its mirror, returned with the input's orientation");
  }

  const Target& target = params.target;
  const QualityMeasure measure = objective_measure(target);
  const std::size_t max_cells =
      static_cast<std::size_t>(std::ceil(params.max_growth * static_cast<double>(input.cell_count())));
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

  const Strategy strategy = params.strategy;
  // Dihedral-angle targets on tetrahedra: local improvement with the shape objective first, the
  // target's angle from its best mesh once that stalls. The angle alone is a poor guide from a bad
  // mesh (it sees one edge of a cell; the shape sees all of it): on the shared elephant, min
  // dihedral 30 as the objective throughout reached 16.3 degrees, shape first then the angle 23.9.
  const bool shape_first = input.dimension == 3 && target.classes.empty() && measure_info(target.measure).angle;
  // With further bounds the objective is the lowest value relative to them all (1: all met).
  const std::vector<Bound> bounds = bounds_of(target);
  QualityMeasure objective = shape_first ? QualityMeasure::Shape : measure;
  auto make_improver = [&](const Mesh& m) {
    return detail::Improver::make(m, objective, params.boundary, params.insertion, max_cells,
                                  objective == measure ? bounds : std::vector<Bound>{});
  };
  std::unique_ptr<detail::Improver> improver;
  if (strategy == Strategy::Improve) improver = make_improver(work);
  auto requeue_for = [&](QualityMeasure o) {
    if (!target.classes.empty() || o != measure) return -HUGE_VAL;
    return bounds.empty() ? detail::Improver::to_objective(measure, threshold_of(target)) : 1.0;
  };
  double requeue = requeue_for(objective);

  stop(result, StopReason::IterationLimit, "the iteration limit was reached");
  std::size_t phase_start = 0;  // (the angle phase after the shape phase counts its stall anew)
  for (int it = 1; it <= params.max_iterations; ++it) {
    if (current.row.below == 0) {
      stop(result, StopReason::TargetMet, "the target is met");
      break;
    }
    progress_check(progress);
    if (time_up()) {
      stop(result, StopReason::TimeLimit, "the time limit was reached");
      break;
    }
    if (progress)
      progress->stage("iteration " + std::to_string(it) + "/" + std::to_string(total) + ": " +
                      describe(current.row, measure));
    const auto t0 = Clock::now();
    Mesh next;
    std::size_t operations = 0;
    std::string note;
    // Combined: the engine's pass first, local improvement from the better of its result and the input.
    const bool engine_pass = strategy == Strategy::Engine || (strategy == Strategy::Combined && !improver);
    if (engine_pass) {
      try {
        try {
          next = engine_step(work, params, max_cells, cancel, &note);
        } catch (const InvalidMeshError& e) {
          // (An engine that cannot take this mesh, e.g. cgal2d refusing features too small to
          // refine to, is as unusable as one that fails.)
          throw engines::EngineError(e.what());
        }
        operations = next.cell_count() != work.cell_count() || next.points != work.points ? 1 : 0;
      } catch (const engines::EngineError& e) {
        if (strategy == Strategy::Engine) {
          stop(result, StopReason::EngineUnusable, std::string("the engine's pass is not usable: ") + e.what());
          break;
        }
        result.warnings.push_back(std::string("the engine's pass is not usable, local improvement only: ") + e.what());
        next = work;
        operations = 1;  // not an end: the improvement follows
        note = "engine pass failed";
      }
    } else if (strategy == Strategy::Thesis) {
      try {
        next = thesis_step(work, current.missing, params.engine, cancel);
      } catch (const engines::EngineError& e) {
        // The engine may fail on the inserted points (TetGen with points close to the facets):
        // the best mesh so far stands.
        stop(result, StopReason::EngineFailed,
             "the engine failed in iteration " + std::to_string(it) + ": " + e.what());
        break;
      }
      operations = current.row.below;
      note = "inserted " + std::to_string(current.row.below) + " barycentres, remeshed";
    } else {
      const auto stats =
          improver->pass(current.missing, requeue, [&] { return (cancel && cancel->load()) || time_up(); });
      progress_check(progress);
      operations = stats.operations();
      note = stats.note();
      next = improver->mesh();
    }
    Evaluated e = evaluate(next, target);
    e.row.iteration = it;
    e.row.seconds = seconds_since(t0);
    e.row.operations = operations;
    e.row.note = note;
    result.history.push_back(e.row);
    if (progress) progress->set(static_cast<double>(it) / total);
    const bool publish = params.publish && progress && progress->wants_results();
    if (publish || params.on_iteration) {
      auto shared = std::make_shared<const Mesh>(next);
      if (publish) progress->publish("iteration " + std::to_string(it), shared);
      if (params.on_iteration) params.on_iteration(e.row, shared);
    }
    const bool improved = better(e.row, best_row, measure);
    if (improved) {
      best_row = e.row;
      best = next;
      result.best_iteration = static_cast<std::size_t>(it);
    }
    if (strategy == Strategy::Thesis) {
      // The thesis' method goes on from its own result, better or not.
      work = std::move(next);
    } else if (engine_pass) {
      if (improved) work = std::move(next);
      if (strategy == Strategy::Engine && !improved) {
        stop(result, StopReason::EngineNoGain, "another engine pass does not improve the mesh");
        current = std::move(e);
        break;
      }
      if (strategy == Strategy::Combined) {
        // Go on from the better of the two, whichever it is.
        improver = make_improver(work);
        current = improved ? std::move(e) : evaluate(work, target);
        continue;
      }
    }
    current = std::move(e);
    // The shape phase ends when it stalls (nothing to do, or three iterations without a better
    // mesh): the target's own measure goes on from the best mesh.
    // (Going back to shape when the angle stalls, up to five times, gained nothing there.)
    if (objective != measure && improver &&
        (operations == 0 || static_cast<std::size_t>(it) >= result.best_iteration + 3)) {
      objective = measure;
      requeue = requeue_for(objective);
      phase_start = static_cast<std::size_t>(it);
      work = best;
      improver = make_improver(work);
      current = evaluate(work, target);
      continue;
    }
    if (operations == 0) {
      stop(result, StopReason::NoOperation, "no operation improves the cells that miss the target");
      break;
    }
    // Operations that lift neither the worst cell nor the count missing the target for this
    // many iterations end the run (the two-region cylinder at shape 0.6 ran 49 iterations past
    // its best). Not for the engine's passes, each of which is judged on its own.
    if (!engine_pass && strategy != Strategy::Thesis &&
        static_cast<std::size_t>(it) >= std::max(result.best_iteration, phase_start) + kStallIterations) {
      stop(result, StopReason::Stalled,
           "the last " + std::to_string(kStallIterations) +
               " iterations improved neither the worst cell nor the count missing the target");
      break;
    }
    if (current.row.cells >= max_cells) {
      stop(result, StopReason::GrowthLimit, "the cell growth limit was reached");
      break;
    }
  }
  if (current.row.below == 0 && best_row.below == 0) stop(result, StopReason::TargetMet, "the target is met");

  if (improver && params.boundary == BoundaryPolicy::Keep) {
    // (The bounds in the target's measure: an improver of the shape phase judges by shape.)
    if (objective != measure || !bounds.empty())
      improver = detail::Improver::make(best, measure, params.boundary, params.insertion, max_cells);
    const double bound = improver->face_bound(&result.bound_face);
    if (bound < HUGE_VAL) result.boundary_bound = lower_is_worse(measure) ? bound : -bound;
    const double angle = improver->angle_bound(&result.angle_bound_at, &result.angle_bound_reason);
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
      stop(result, StopReason::InputMeetsTarget, "the input already meets the target");
    } else {
      result.reason = "nothing improved the worst cell (" + result.reason + "); the input is returned unchanged";
    }
  }
  result.seconds = seconds_since(start);
  return result;
}

// Auto's choice between improve alone (a) and the engine then improve (b), with a note.
static RefineResult pick_better(RefineResult a, RefineResult b, const Target& target, const std::string& engine) {
  const QualityMeasure measure = objective_measure(target);
  const Iteration& ra = a.history[a.best_iteration];
  const Iteration& rb = b.history[b.best_iteration];
  std::ostringstream note;
  auto relative = [](const Iteration& r) {
    std::ostringstream t;
    if (!std::isnan(r.relative)) t << std::setprecision(4) << ", relative " << r.relative;
    return t.str();
  };
  note << std::setprecision(4) << "improve alone reached " << measure_name(measure) << ' ' << ra.worst << relative(ra)
       << " (" << ra.below << " missing), " << engine << " first then improve " << rb.worst << relative(rb) << " ("
       << rb.below << " missing)";
  const double seconds = a.seconds + b.seconds;
  // (With further bounds the rows are judged by their lowest relative values.)
  const bool engine_won = better(rb, ra, measure);
  // When the engine's pass could not be used, the second run was local improvement alone: say so.
  std::string unusable;
  for (const std::string& w : b.warnings)
    if (w.rfind("the engine's pass is not usable", 0) == 0) unusable = w;
  if (!unusable.empty()) note << " (" << unusable << ")";
  RefineResult winner = engine_won ? std::move(b) : std::move(a);
  winner.strategy_used = engine_won ? Strategy::Combined : Strategy::Improve;
  winner.warnings.push_back(note.str() + ": the " + std::string(strategy_name(winner.strategy_used)) +
                            " result is returned");
  winner.seconds = seconds;
  return winner;
}

RefineResult refine(const Mesh& input, const RefineParams& params, Progress* progress, const std::string& name) {
  if (params.strategy != Strategy::Auto) return refine_one(input, params, progress, name);
  RefineParams p = params;
  p.strategy = Strategy::Improve;
  const bool tetrahedra = input.dimension == 3 && input.cell_dimension == 3;
  const bool triangles = input.dimension == 2 && input.cell_dimension == 2;
  // (2D under keep: Delaunay refinement would split boundary edges.)
  if (!tetrahedra && !(triangles && params.boundary != BoundaryPolicy::Keep))
    return refine_one(input, p, progress, name);
  // The second of auto's two runs: without streaming, in the time the first left (none: no run).
  auto second_run = [&](const RefineResult& first, Strategy strategy,
                        const char* stage) -> std::optional<RefineResult> {
    RefineParams q = p;
    q.strategy = strategy;
    q.on_iteration = nullptr;
    q.publish = false;
    if (q.time_limit > 0) q.time_limit = std::max(0.0, q.time_limit - first.seconds);
    if (params.time_limit > 0 && q.time_limit <= 0) return std::nullopt;
    Progress second = progress_part(progress, 0.5, 1.0);
    if (progress) second.stage(stage);
    return refine_one(input, q, progress ? &second : nullptr, name);
  };
  // The first run streams; it is the result when it meets the target, otherwise the other is
  // run too and the better returned (pick_better takes improve's result first).
  auto two_runs = [&](Strategy first_strategy, Strategy other, const char* met, const char* stage, const char* engine) {
    p.strategy = first_strategy;
    Progress first = progress_part(progress, 0.0, 0.5);
    RefineResult a = refine_one(input, p, progress ? &first : nullptr, name);
    if (a.target_met) {
      a.strategy_used = first_strategy;
      a.warnings.push_back(met);
      return a;
    }
    std::optional<RefineResult> b = second_run(a, other, stage);
    if (!b) return a;
    return first_strategy == Strategy::Improve ? pick_better(std::move(a), std::move(*b), params.target, engine)
                                               : pick_better(std::move(*b), std::move(a), params.target, engine);
  };
  // Triangles: Delaunay refinement then improve first: it meets an angle target at once where it
  // can (local improvement alone rarely does on a graded mesh, and takes seconds to fail).
  if (triangles)
    return two_runs(Strategy::Combined, Strategy::Improve,
                    "auto: Delaunay refinement then improve met the target; improve alone was not tried",
                    "trying local improvement alone", "Delaunay refinement");
  // Tetrahedra: local improvement alone first, then after the engine's pass (TetGen -r); neither
  // wins everywhere.
  return two_runs(Strategy::Improve, Strategy::Combined,
                  "auto: local improvement met the target; TetGen's refinement first was not tried",
                  "trying TetGen's refinement first", "TetGen");
}

}  // namespace amesh::refine
