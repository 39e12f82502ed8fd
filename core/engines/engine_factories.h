// Constructors of the built-in engines (internal to core/engines).
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/engines/mesher.h"

namespace amesh::engines {

// A result whose report names the engine and counts the input points.
MeshResult begin_result(const Mesher& engine, const MeshRequest& request);

// Fills the report's counts from the result mesh: vertices, cells, Steiner points (vertices
// beyond the input and extra points) and the time since `start`.
void finish_report(MeshResult& result, const MeshRequest& request, std::chrono::steady_clock::time_point start);

// Runs `job` (an engine's call of its worker) on the request. When `risk` is not empty (a bound
// that may keep the engine from ending, in words: "a minimum dihedral angle above 20 degrees")
// and the request has no time limit of its own, the job runs under request.guard_time_limit; the
// result then carries a warning, and a stop at the limit is a TimeLimitError naming the risk and
// `remedy`.
MeshResult run_guarded(const MeshRequest& request, const std::string& engine, const std::string& risk,
                       const std::string& remedy, const std::function<MeshResult(const MeshRequest&)>& job);

// cgal3d's Mesher::mesh_volume (cgal_image_engine.cpp): Mesh_3 on a labelled or grey image.
MeshResult cgal3d_mesh_volume(const Mesher& engine, const volume::Volume& image, const MeshRequest& request,
                              const CancelFlag* cancel);

// The closed pieces of space a PLC's facets bound, as TetGen reads them (every enclosed space a
// piece; a hole seed removes its piece, a region seed names it), each with the triangles around it
// turned outward from it: TetGen's triangulation of the facets without points added on them (-Y),
// so an input of triangles keeps its triangles. Runs TetGen in this process (in the worker: the
// engines that fill one closed surface at a time, netgen and gmsh, use it). Input errors name
// `engine`.
struct SurfacePiece {
  Plc surface;           // the piece's boundary, outward, with only the points it uses
  double attribute = 0;  // its region attribute (0 without region seeds)
};
struct SurfacePieces {
  std::vector<SurfacePiece> pieces;
  std::size_t inner_faces = 0;  // facet triangles with the same piece on both sides (not part of any boundary)
};
SurfacePieces surface_pieces(const Plc& plc, const std::string& engine, const CancelFlag* cancel = nullptr);

std::unique_ptr<Mesher> make_cgal2d_engine();
std::unique_ptr<Mesher> make_tetgen_engine();
std::unique_ptr<Mesher> make_cgal3d_engine();
std::unique_ptr<Mesher> make_netgen_engine();
std::unique_ptr<Mesher> make_gmsh_engine();
std::unique_ptr<Mesher> make_netgen2d_engine();
std::unique_ptr<Mesher> make_gmsh2d_engine();

}  // namespace amesh::engines
