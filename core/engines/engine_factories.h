// Constructors of the built-in engines (internal to core/engines).
#pragma once

#include <memory>

#include "core/engines/mesher.h"

namespace amesh::engines {

std::unique_ptr<Mesher> make_cgal2d_engine();
std::unique_ptr<Mesher> make_tetgen_engine();
std::unique_ptr<Mesher> make_cgal3d_engine();

}  // namespace amesh::engines
