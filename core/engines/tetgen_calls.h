// What the tetgen engine (tetgen_engine.cpp) and TetGen's reading of a PLC into pieces
// (surface_pieces.cpp) share: the PLC as TetGen's input, TetGen's call with its failures as
// engine errors, and the naming of self-intersecting facets after a failure. Internal to
// core/engines.
#pragma once

#define TETLIBRARY
#include <tetgen.h>

#include "core/engines/mesher.h"

namespace amesh::engines {

// The PLC's facets (with their polygons, holes and markers), holes and regions as TetGen's input.
void plc_facets_input(const Plc& plc, tetgenio& in);

// TetGen's tetrahedralize with its failures as engine errors.
void run_tetgen(char* switches, tetgenio* from, tetgenio* to, tetgenio* add);

// TetGen failed (or crashed) on `plc`: when its facets intersect, repeat or have no area, throws
// that message (with TetGen's own); otherwise returns, and the caller rethrows `failure` as it is.
void explain_failure(const Plc& plc, const EngineError& failure);

}  // namespace amesh::engines
