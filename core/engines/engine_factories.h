// Constructors of the built-in engines (internal to core/engines).
#pragma once

#include <chrono>
#include <memory>

#include "core/engines/mesher.h"

namespace amesh::engines {

// A result whose report names the engine and counts the input points.
MeshResult begin_result(const Mesher& engine, const MeshRequest& request);

// Fills the report's counts from the result mesh: vertices, cells, Steiner points (vertices
// beyond the input and extra points) and the time since `start`.
void finish_report(MeshResult& result, const MeshRequest& request, std::chrono::steady_clock::time_point start);

std::unique_ptr<Mesher> make_cgal2d_engine();
std::unique_ptr<Mesher> make_tetgen_engine();
std::unique_ptr<Mesher> make_cgal3d_engine();

}  // namespace amesh::engines
