// Hull -> volume remeshing (amesh remesh and the studio's Mesh > Remesh): the engine request for a
// new tetrahedral mesh of a volume mesh (its hull plus region interfaces as facets, one seed per
// region) or of a closed triangle surface, or for a new triangle mesh of a plane mesh's domain
// (its boundary and region interfaces as segments), and the clean-up of the engine's result.
#pragma once

#include <functional>

#include <optional>
#include <set>
#include <string>

#include "core/engines/mesher.h"

namespace amesh::engines {

struct RemeshPlan {
  MeshRequest request;                 // input filled in; quality options copied from the caller's request
  bool volume_input = false;           // the input was a tetrahedral mesh
  std::set<Index> keep;                // regions to keep (volume input): cells elsewhere lie in cavities
  bool drop_regions = false;           // the input had no regions: the result gets none either
  std::optional<Index> single_region;  // the input's one region, restored after an engine without regions
  bool plane_input = false;            // a triangle mesh in the plane: its domain as a PSLG
  std::vector<Index> region_of_piece;  // (plane input) the region of the piece whose seed has attribute k + 1
};

// Fits the plan to what the engine can do: one region (or none) is no region to keep, so its
// seed is dropped for an engine that does not take regions and the region id is given back by
// finish_remesh.
void fit_plan(RemeshPlan& plan, const Mesher& engine);

// Throws InvalidMeshError (named after `name`) for anything but a tetrahedral mesh, a closed
// triangle surface in R^3 or a triangle mesh in the plane (remeshed by a 2D engine; its inner
// vertices are points of the PSLG only with `keep_vertices`, as refinement keeps them).
RemeshPlan plan_remesh(const Mesh& input, const MeshRequest& options, const std::string& name,
                       bool keep_vertices = false, const CancelFlag* cancel = nullptr);

// Removes the cells outside the kept regions (TetGen fills cavities with a region of its own)
// and, for input without regions, the region ids; updates the report's counts.
void finish_remesh(MeshResult& result, const RemeshPlan& plan);

// The PSLG of a triangle mesh in the plane: every vertex as a point, the boundary and region
// interface edges as segments, one region seed per connected piece of every region (inside its
// best-shaped triangle; attribute = the piece's number + 1). Holes get no seed.
struct TrianglePslg {
  Plc plc;
  std::vector<Index> region_of_piece;  // the mesh's region of piece k (0 without regions)
};
TrianglePslg triangle_mesh_pslg(const Mesh& mesh);

// Runs an engine call whose errors then name the input `name` (its file), keeping their kind
// (EngineError, WorkerError, TimeLimitError, InvalidMeshError); an empty name adds nothing.
MeshResult naming_input(const std::string& name, const std::function<MeshResult()>& run);

// plan_remesh, the engine, finish_remesh.
MeshResult remesh(const Mesh& input, const MeshRequest& options, const std::string& engine, const std::string& name,
                  const CancelFlag* cancel = nullptr, Progress* progress = nullptr);

}  // namespace amesh::engines
