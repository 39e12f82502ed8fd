// The engine comparison (amesh compare-engines, the studio's Mesh > Compare Engines): one input
// meshed by every engine that takes it, with the same bounds, and one row per engine: counts,
// angle range, worst shape, the classes of the bad cells, time and peak memory. An engine that
// cannot take the input or a bound says why in its row; the others still run.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/classify.h"
#include "core/engines/mesher.h"

namespace amesh::engines {

struct CompareRequest {
  // The bounds every engine gets (the input is filled in per engine; engine_options unused).
  MeshRequest bounds;
  // Each engine's own settings, by engine name.
  std::map<std::string, std::map<std::string, double>> engine_options;
  // The engines to run, in this order; empty: every engine of the input's dimension.
  std::vector<std::string> engines;
};

struct EngineRow {
  enum class Outcome { Meshed, Refused, Failed };
  std::string engine;
  Outcome outcome = Outcome::Meshed;
  std::string why;  // Refused: what the engine cannot do; Failed: the error
  MeshReport report;
  std::size_t cells = 0, vertices = 0;
  double min_angle = 0, max_angle = 0;  // degrees: dihedral angles of tetrahedra, angles of triangles
  double min_shape = 0;
  std::vector<ClassCount> classes;  // every class but the good one (round), with its count
  double seconds = 0;               // wall clock of the engine call, the worker's start included
  std::size_t peak_bytes = 0;       // the worker's peak resident memory; 0: the engine ran in process
  std::shared_ptr<const Mesh> mesh;
};

// Meshes `input` (a mesh: its hull, as amesh remesh; or, with `plc`, that PLC/PSLG as amesh
// mesh) with each engine. `name` names the input in messages. Cancelled propagates.
std::vector<EngineRow> compare_engines(const Mesh* input, const Plc* plc, const CompareRequest& request,
                                       const std::string& name, const CancelFlag* cancel = nullptr,
                                       Progress* progress = nullptr);

std::string_view outcome_name(EngineRow::Outcome outcome);

}  // namespace amesh::engines
