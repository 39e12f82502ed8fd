// Quality refinement (DOMAIN.md section 8): improve the cells that miss a target, guided by the
// worst element, and never return a mesh whose worst element is worse than the input's.
//
// The loop: evaluate, choose the cells missing the target (worst first), apply an operation,
// evaluate again, keep the best mesh seen; stop when the target is met, when a pass improves
// nothing or at a limit. Strategies:
//   improve  local improvement (Freitag & Ollivier-Gooch 1997; Klingner & Shewchuk 2007): vertex
//            smoothing that maximises the worst quality of a vertex's star, edge removal (3-2, 4-4
//            and larger rings, best retriangulation by dynamic programming), 2-3 flips, edge flips
//            in 2D, and vertex insertion (a star-shaped cavity around a new interior vertex, which
//            is then smoothed; among the cavities the ring of cells around each edge of the cell).
//            Every operation is accepted only when the worst cell it replaces gets strictly
//            better, so the mesh's worst cell can never get worse. Tetrahedra also get composite
//            insertion: the new vertex goes in although its worst cell is below the ones replaced,
//            then flips, edge removal and smoothing repair the new cells; all of it is kept only
//            when their worst ends above the cells replaced, otherwise it is rolled back.
//   thesis   the thesis' method: insert the barycentre of every tagged cell and remesh through an
//            engine (cgal2d, tetgen) with the boundary kept; reproduced for comparison, its result
//            is returned only when it is better than the input.
//   engine   an engine refining the existing mesh: TetGen's -r mode (-q, -o/, -Y, -O) in 3D;
//            in 2D CGAL's Delaunay refinement of the triangulation (its vertices stay, boundary
//            and interface edges split at midpoints: not under keep), at 30 degrees or the
//            target's angle, lower (25, 20.7) when it does not end within the cell budget.
//   combined the engine's pass, then local improvement from its result.
//   auto     (the default) improve first, the result when it meets the target, otherwise also
//            combined and the better of the two (combined wins on the shared elephant at shape 0.5,
//            improve on generated boxes); triangles: combined first; under keep: improve.
// Works on triangle meshes in R^2 and tetrahedral meshes in R^3 (p = d).
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/classify.h"
#include "core/geometry.h"
#include "core/mesh.h"
#include "core/progress.h"
#include "core/quality.h"

namespace amesh::refine {

enum class BoundaryPolicy {
  Keep,   // boundary vertices and faces exactly as given; region interfaces count as boundary
  Shape,  // boundary vertices may slide within flat facets and along straight edges (the domain's
          // geometry, every region's volume and the interfaces stay where they are)
  Free,   // boundary vertices may move anywhere that keeps every cell positive
};

enum class Strategy {
  Auto,  // improve (triangles: combined) first, the result if it meets the target; otherwise the other too, the better
         // result (triangles under keep: improve)
  Improve,   // local improvement only
  Combined,  // the engine's pass (TetGen -r, cgal2d's refinement), then local improvement from its result
  Engine,    // the engine's passes only
  Thesis,    // the thesis' barycentres and remeshing
};

// A measure and the value every cell must reach in it (at least that for the measures where
// lower is worse, at most that for max angle and radius-edge ratio).
struct Bound {
  QualityMeasure measure = QualityMeasure::Shape;
  double threshold = 0.0;
  friend bool operator==(const Bound&, const Bound&) = default;
};

// What a cell must reach. With classes set, a cell misses the target when its class is one of
// them at min_degree percent or above; otherwise when its `measure` is worse than `threshold`.
// The measure is also the objective the operations maximise (for a class target: shape).
// `also`: further bounds a cell must meet as well (a measure target only), e.g. min dihedral 30
// with max dihedral 140 and shape 0.3. With them the objective is the lowest of the cell's
// values each divided by its bound (max angle: by 180 minus it; radius-edge: the bound over the
// value), so that 1 means a cell meets every bound exactly; the never-worse rule holds for it.
struct Target {
  QualityMeasure measure = QualityMeasure::Shape;
  double threshold = -1.0;         // < 0: the measure's default (measure_info)
  std::vector<CellClass> classes;  // empty: a measure target
  double min_degree = 0.0;         // percent
  std::vector<Bound> also;
};

// (relative_to_bound, default_threshold and valid bounds: the measure table, core/measures.h.)

// One row of the history (iteration 0 is the input).
struct Iteration {
  int iteration = 0;
  double worst = 0.0;  // worst value of the target's measure
  // With bounds in `also`: the lowest relative value over the target's measure and those bounds
  // (1: every cell meets all of them); the iterations are judged by it. NaN without.
  double relative = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> also_worst;  // the worst value of each further bound's measure, in order
  std::size_t below = 0;           // cells missing the target
  std::size_t cells = 0;
  std::size_t vertices = 0;
  std::vector<ClassCount> classes;
  double seconds = 0.0;        // time of this iteration
  std::size_t operations = 0;  // operations applied in this iteration
  std::string note;            // e.g. "smoothed 120, flips 40, inserted 12"
};

struct RefineParams {
  Target target;
  BoundaryPolicy boundary = BoundaryPolicy::Keep;
  Strategy strategy = Strategy::Auto;
  int max_iterations = 50;  // passes over the cells missing the target (a 3D angle target's shape phase counts)
  double time_limit = 0.0;  // seconds; 0: none
  double max_growth = 3.0;  // the result has at most max_growth x the input's cells
  bool insertion = true;    // improve: may insert vertices
  std::string engine;       // thesis: the engine ("" = cgal2d in 2D, tetgen in 3D)
  // Called on the refining thread after every iteration (iteration 0: the input, mesh null) with
  // its row of the history and its mesh; may be empty.
  std::function<void(const Iteration&, std::shared_ptr<const Mesh>)> on_iteration;
  bool publish = true;  // hand each iteration's mesh to the progress' listener for results too
};

// Why a refinement loop ended (RefineResult::stop); front ends decide on it, never on the text.
enum class StopReason {
  TargetMet,         // every cell meets the target
  InputMeetsTarget,  // the input met it already (returned unchanged)
  IterationLimit,
  TimeLimit,
  GrowthLimit,     // the cell growth limit
  NoOperation,     // no operation improves the cells that miss the target
  Stalled,         // several iterations improved neither the worst cell nor the count missing
  EngineUnusable,  // the engine's pass could not be used (its reason in `reason`)
  EngineFailed,    // the engine failed in a later iteration
  EngineNoGain,    // another engine pass does not improve the mesh
};
std::string_view stop_reason_name(StopReason reason);  // "target-met", "iteration-limit", ...

struct RefineResult {
  Mesh mesh;  // the best mesh seen (the input when nothing helped)
  std::vector<Iteration> history;
  std::size_t best_iteration = 0;
  bool changed = false;  // false: the input came back unchanged
  bool target_met = false;
  bool flipped_input = false;                    // every input cell was negatively oriented (handled as its mirror)
  Strategy strategy_used = Strategy::Improve;    // what produced the mesh (auto: the winner)
  StopReason stop = StopReason::IterationLimit;  // why the loop stopped
  std::string reason;                            // the same in words, with details (and why the input came back)
  double seconds = 0.0;
  std::vector<std::string> warnings;
  // Boundary keep: the best value of the measure that some constrained face (hull or interface)
  // allows any cell on it, found by optimising an apex over it (NaN when not computed); no
  // refinement that keeps the boundary can bring the worst cell above it.
  double boundary_bound = std::numeric_limits<double>::quiet_NaN();
  std::vector<Index> bound_face;  // that face's vertices
  // Boundary keep: the smallest angle of the domain at a boundary (interface) edge in 3D or
  // vertex in 2D, or lower in 2D the bound that the grading between a short and a long boundary
  // edge at a vertex sets, degrees: no mesh with this boundary has a larger minimum (dihedral)
  // angle.
  double angle_bound = std::numeric_limits<double>::quiet_NaN();
  std::vector<Index> angle_bound_at;
  // What sets it: "the domain's angle at vertex" (edge), or in 2D the grading of a short and a
  // long boundary edge at a vertex; angle_bound_at's ids follow it.
  std::string angle_bound_reason;
  // An angle target that was missed: the minimum (dihedral) angle the result's own cells allow,
  // the smallest share of the domain's angle at a boundary or interface edge (2D: vertex) per
  // cell of one region around it, degrees (NaN when not computed). Not a bound on refinement:
  // what stops there needs the count of cells at that edge changed (a house's gable edge of 90
  // degrees shared by three cells: 30).
  double fan_limit = std::numeric_limits<double>::quiet_NaN();
  std::vector<Index> fan_limit_at;                                    // the edge's (vertex's) ids
  int fan_limit_cells = 0;                                            // the cells around it
  double fan_limit_angle = std::numeric_limits<double>::quiet_NaN();  // the domain's angle there
};

// Orientation: see count_orientations and flip_cells in core/geometry.h.

// The "worse than" rule of a target: per-cell flags (1 = misses the target).
std::vector<std::uint8_t> cells_missing(const Mesh& mesh, const Target& target);
// A mesh's row for the history (worst, cells missing, relative, classes, counts; iteration 0).
// `values`: the target's measure per cell (shape for a class target) when the caller has them
// already, e.g. from the studio's evaluation; the class counts are then left empty unless the
// target is a class filter.
Iteration evaluate_target(const Mesh& mesh, const Target& target, const std::vector<double>* values = nullptr);
// Whether row a is better than row b for the target: the better lowest relative value with
// further bounds, otherwise the better worst value; on a tie, fewer cells missing the target.
bool better_iteration(const Iteration& a, const Iteration& b, const Target& target);

// Refines `input`. Throws InvalidMeshError (wrong kind of mesh, inverted cells; named `name`),
// InvalidArgumentError (bad parameters), Cancelled. Iterations are reported through `progress`
// (stage "iteration k/N: worst ...") and, when it wants results, each iteration's mesh is
// published with the label "iteration k".
RefineResult refine(const Mesh& input, const RefineParams& params, Progress* progress = nullptr,
                    const std::string& name = "mesh");

// The strategy whose iterations refine() streams (on_iteration, the published meshes): the
// strategy asked for, or for auto the first of its runs (triangles outside keep: combined;
// otherwise improve). When RefineResult::strategy_used differs, the other run won.
Strategy streamed_strategy(const RefineParams& params, const Mesh& input);

std::string_view boundary_policy_name(BoundaryPolicy policy);
BoundaryPolicy parse_boundary_policy(std::string_view name);
std::string_view strategy_name(Strategy strategy);
Strategy parse_strategy(std::string_view name);

}  // namespace amesh::refine
