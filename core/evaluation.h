// The full per-cell evaluation in one pass: shape quality, min/max (dihedral) angle, class and
// degree. This is what the quality view of the application and `amesh quality` show; one pass
// shares the edge lengths and the Gram adjugate between all measures.
#pragma once

#include <vector>

#include "core/classify.h"
#include "core/mesh.h"
#include "core/progress.h"

namespace amesh {

struct CellEvaluation {
  std::vector<double> shape;      // core/quality.h QualityMeasure::Shape
  std::vector<double> min_angle;  // degrees (dihedral for tetrahedra)
  std::vector<double> max_angle;  // degrees
  Classification classification;
};

// Triangles (R^2 or R^3) or tetrahedra; uses all cores.
// `progress` (optional): fractions as blocks of cells finish; cancellable between blocks.
CellEvaluation evaluate_cells(const Mesh& mesh, Progress* progress = nullptr);

}  // namespace amesh
