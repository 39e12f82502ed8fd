// Refinement's report and history, written once for every front end: the report tree that
// `amesh refine --json`, Python's refine and the studio share (docs/reports.md), the before/after
// figures of a mesh, and the history as CSV (the CLI's --history and the panel's Save history).
#pragma once

#include <string>
#include <vector>

#include "core/refine/refine.h"
#include "core/report_tree.h"

namespace amesh::refine {

// A mesh's figures for the target: its measure's worst and mean, the cells missing the target,
// the extreme angles, the lowest shape, the counts and the classification.
struct MeshFigures {
  double worst = 0, mean = 0, min_angle = 0, max_angle = 0, min_shape = 0;
  std::size_t below = 0, cells = 0, vertices = 0;
  Classification classes;
};
MeshFigures mesh_figures(const Mesh& mesh, const Target& target);

// The measure the target judges by (shape for a class target) and its threshold (the table's
// default when the target gives none).
QualityMeasure target_measure(const Target& target);
double target_threshold(const Target& target);
// Whether the target bounds the minimum angle (dihedral for tetrahedra), as its measure or as a
// further bound: what the angle bounds and fan limits of a result speak of.
bool bounds_min_angle(const Target& target);

// One history row: iteration, worst, relative (NaN without bounds), also_worst, below, cells,
// vertices, classes, seconds, operations, note.
report::Node iteration_node(const Iteration& row);
// The whole report: the request (strategy, boundary, target), the result (strategy_used, changed,
// target_met, stop, reason, bounds, best_iteration, seconds, warnings), before/after (from
// `before` and `after`) and the history.
report::Node report_node(const RefineParams& params, const RefineResult& result, const MeshFigures& before,
                         const MeshFigures& after);

// The history as CSV: iteration, worst, [relative,] below, cells, vertices, seconds, operations,
// one column per class of `cell_dimension` (empty where a row has no counts), note; 10 digits.
std::string history_csv(const std::vector<Iteration>& rows, int cell_dimension);

}  // namespace amesh::refine
