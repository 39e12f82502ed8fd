// The local improver behind refine()'s "improve" strategy (internal to core/refine).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/quality.h"
#include "core/refine/refine.h"

namespace amesh::refine::detail {

// What one pass did.
struct PassStats {
  std::size_t smoothed = 0, flips = 0, removals = 0, insertions = 0, contractions = 0, attempts = 0;
  std::size_t operations() const { return smoothed + flips + removals + insertions + contractions; }
  std::string note() const;
};

class Improver {
 public:
  virtual ~Improver() = default;
  // `mesh`: positively oriented triangles in R^2 or tetrahedra in R^3. With `bounds` the
  // objective is the lowest value relative to them (refine::relative_to_bound), not `objective`.
  static std::unique_ptr<Improver> make(const Mesh& mesh, QualityMeasure objective, BoundaryPolicy policy,
                                        bool insertion, std::size_t max_cells, std::vector<Bound> bounds = {});
  // One pass over the cells flagged by `missing` (indices of the current mesh()), worst first.
  // New cells whose objective is below `requeue_below` (the target in objective units; -inf for a
  // class target) are worked on in the same pass. `stop` is polled between cells: true ends the
  // pass early.
  virtual PassStats pass(const std::vector<std::uint8_t>& missing, double requeue_below,
                         const std::function<bool()>& stop) = 0;
  // The objective (higher is better) of a value of the measure: lower-is-worse measures as they
  // are, the others negated.
  static double to_objective(QualityMeasure measure, double value);
  // Under a boundary that must stay (keep), a cell on a constrained face can be no better than
  // the best cell that face can have with any apex: the lowest such bound over the constrained
  // faces (objective units; +inf without constrained faces), and the face's vertices.
  virtual double face_bound(std::vector<Index>* face) const = 0;
  // Also under keep: the smallest angle of the domain at a constrained edge (3D: the sum of the
  // dihedral angles of the cells of one region around a boundary or interface edge) or vertex
  // (2D), in degrees; every cell at it has its angle there no larger,
  // so the mesh's minimum angle cannot exceed it. In 2D also the grading bound at a boundary
  // vertex between a short and a long boundary edge, when lower. `where`: the edge's (vertex's)
  // ids; `why`: what bounds it, ending with "at edge" or "at vertex" (where's ids follow).
  virtual double angle_bound(std::vector<Index>* where, std::string* why) const = 0;
  // The smallest share of the domain's angle at a constrained edge (3D) or vertex (2D) per cell of
  // its region around it, degrees: the current cells allow no larger minimum angle (each cell's
  // angle there is at most the share of one of them). No bound on refinement: flips and
  // insertion at the sub-face change the count. `where`: its ids; `cells`: how many share
  // `total` degrees.
  virtual double fan_limit(std::vector<Index>* where, int* cells, double* total) const = 0;
  // A way out of a stall (tetrahedra, angle objectives): at the worst cells, a face flipped or
  // an interior vertex contracted into a neighbour although the cells it makes are worse, the
  // `skip`-th best such operation by the worst cell it makes. Local improvement, which takes
  // only what is better, cannot leave a configuration when every single step out is worse, as
  // where a vertex holds one cell too many around a boundary edge (the shared elephant under
  // keep at 35 degrees, the slanted prism under shape at 38). False when there is none; `what`
  // names it.
  virtual bool force_operation(std::size_t skip, std::string* what) = 0;
  // The current mesh (live cells, in order; new vertices appended; attributes carried over).
  virtual Mesh mesh() const = 0;
};

}  // namespace amesh::refine::detail
