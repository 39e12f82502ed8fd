// TetGen/Triangle .poly files as piecewise linear complexes (core/plc.h).
#pragma once

#include <string>

#include "core/plc.h"

namespace amesh::io {

// Reads a 2D PSLG or 3D PLC; points may come from the sibling .node file when the .poly lists
// none. Ids may be 0- or 1-based (the first point decides, as in TetGen). Throws ParseError.
Plc read_poly(const std::string& path);
// Writes 1-based ids.
void write_poly(const Plc& plc, const std::string& path);

}  // namespace amesh::io
