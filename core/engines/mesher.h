// One interface for all mesher engines (DOMAIN.md section 6). Callers describe the input (a PSLG
// or PLC with holes and regions) and the properties they want; an engine from the registry turns
// it into a core Mesh with region ids and a report. No engine type appears here.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/progress.h"
#include "core/mesh.h"
#include "core/plc.h"

namespace amesh::volume {
struct Volume;
}

namespace amesh::engines {

enum class Triangulation {
  Delaunay,     // plain Delaunay triangulation of the points (segments/facets ignored)
  Constrained,  // constrained Delaunay: input segments/facets are edges/faces of the result
  Conforming,   // conforming Delaunay: constraints are split until every element is Delaunay
};

struct MeshRequest {
  Plc input;  // 2D PSLG or 3D PLC
  Triangulation triangulation = Triangulation::Constrained;
  double min_angle = 0.0;     // 2D: smallest angle in degrees (0: no bound; engines guarantee ~20.7)
  double radius_edge = 0.0;   // 3D: largest circumradius / shortest edge (0: no bound; TetGen >= 1.0)
  double min_dihedral = 0.0;  // 3D: smallest dihedral angle in degrees (0: no bound), where supported
  double max_size = 0.0;      // largest cell area (2D) or volume (3D) (0: no bound); regions may set their own
  // The cell budget: a request whose size bound asks for more cells (estimated as the input's
  // bounding-box area or volume over max_size) is refused before any work, and an engine that
  // passes it anyway stops with an error (cgal2d counts its triangles, the engines in worker
  // processes get a memory limit in proportion). 0: no budget.
  std::size_t max_cells = kDefaultMaxCells;
  static constexpr std::size_t kDefaultMaxCells = 50'000'000;
  bool split_boundary = true;        // whether Steiner points may be added on input segments / facets
  std::vector<double> extra_points;  // more points to insert (dimension coordinates each)
  // Engine-specific settings by name (Capabilities::options lists what an engine takes), e.g.
  // cgal3d's facet_distance or lloyd. An unknown name is an error.
  std::map<std::string, double> engine_options;
  // Wall-clock seconds the engine may take (0: no limit): an engine in a worker process is killed
  // when they have passed (a TimeLimitError). Not part of the engine's own options.
  double time_limit = 0.0;
  // The time limit an engine sets itself when time_limit is 0 and a bound may keep it from ending
  // (TetGen's dihedral bound past about 20 degrees); the error then says so.
  double guard_time_limit = 60.0;
};

struct MeshReport {
  std::string engine;
  std::string options;  // the request in the engine's own terms (TetGen switches, CGAL criteria)
  std::size_t input_points = 0;
  std::size_t vertices = 0;
  std::size_t cells = 0;
  std::size_t steiner_points = 0;  // vertices - input points - extra points
  double seconds = 0.0;
  // The peak resident memory of the worker process that ran the engine (its own, from
  // /proc/self/status VmHWM); 0 when the engine ran in the caller's process.
  std::size_t worker_peak_bytes = 0;
  std::vector<std::string> warnings;
};

struct MeshResult {
  Mesh mesh;
  MeshReport report;
};

// Cancellation: engines poll it between steps and throw Cancelled.
using amesh::CancelFlag;
using amesh::Cancelled;
using amesh::check_cancel;

// The engine could not mesh the input (its message says why).
class EngineError : public Error {
 public:
  using Error::Error;
};

// The engine did not end within the request's time limit (it was stopped).
class TimeLimitError : public EngineError {
 public:
  using EngineError::EngineError;
};

// One engine option of Mesher::mesh, with its range (check_options enforces it), its default and
// what it does: the CLI's help, the studio's Remesh dialog and the checks read it from here.
struct EngineOption {
  std::string name;
  double min = 0, max = 1;
  double fallback = 0;    // the engine's value when the option is not given (NaN: from the input)
  bool whole = false;     // a count (or a switch when the range is 0..1)
  bool open_min = false;  // the range is (min, max]
  std::string what;
};

// What an engine offers; asking for anything else is an InvalidArgumentError.
struct Capabilities {
  int dimension = 2;
  bool delaunay = true;
  bool constrained = true;
  bool conforming = true;
  bool min_angle = false;
  bool radius_edge = false;
  bool min_dihedral = false;
  bool max_size = true;
  bool keep_boundary = false;  // can refuse Steiner points on the boundary
  bool extra_points = true;
  bool regions = true;
  bool holes = true;
  std::vector<std::string> options;         // names accepted in MeshRequest::engine_options
  std::vector<EngineOption> option_info;    // those options described (every engine describes all of them)
  std::string guarantees;                   // what the engine promises, in a sentence (tooltips, help)
  bool refines_meshes = false;              // Mesher::refine_mesh takes an existing mesh
  std::vector<std::string> refine_options;  // names accepted by refine_mesh in engine_options
  bool meshes_images = false;               // Mesher::mesh_volume takes a 3D image
  std::vector<std::string> image_options;   // names accepted by mesh_volume in engine_options
};

class Mesher {
 public:
  virtual ~Mesher() = default;
  virtual std::string name() const = 0;
  virtual std::string description() const = 0;
  virtual Capabilities capabilities() const = 0;
  // Meshes the request; throws InvalidArgumentError (unsupported request), EngineError, Cancelled.
  virtual MeshResult mesh(const MeshRequest& request, const CancelFlag* cancel = nullptr) const = 0;
  // Refines an existing mesh of this engine's dimension (its boundary and region interfaces as
  // constraints) with the request's quality bounds, split_boundary and engine_options (the input
  // PLC of the request is not used). Engines without Capabilities::refines_meshes throw
  // InvalidArgumentError.
  virtual MeshResult refine_mesh(const Mesh& mesh, const MeshRequest& request,
                                 const CancelFlag* cancel = nullptr) const;
  // Meshes a 3D image (core/volume/volume.h): every cell inside one label, region id = the
  // label; voxels of value 0 are outside. With the engine option "isovalue", a grey image: the
  // domain is where the value is above it (region 1). The request's input PLC is not used; its
  // radius_edge, max_cells, time_limit and engine_options are. Engines without
  // Capabilities::meshes_images throw InvalidArgumentError.
  virtual MeshResult mesh_volume(const volume::Volume& image, const MeshRequest& request,
                                 const CancelFlag* cancel = nullptr) const;
  // The engine's rules on its options beyond their ranges (check_options calls it last): throws
  // InvalidArgumentError, e.g. for a value inside the range that the library lacks.
  virtual void check_settings(const MeshRequest& request) const { (void)request; }
};

// The registry: every engine built into this program.
std::vector<std::string> engine_names();
std::unique_ptr<Mesher> make_engine(const std::string& name);
// The default engine for a dimension: cgal2d in 2D, tetgen in 3D.
std::string default_engine(int dimension);

// Throws InvalidArgumentError naming the first property of `request` that `engine` lacks.
void check_request(const Mesher& engine, const MeshRequest& request);
// The number of cells a size bound asks for: the input's bounding-box area (volume) over
// max_size; 0 without a bound.
double estimated_cells(const MeshRequest& request);
// The two halves of check_request: the input itself (its dimension, points, regions, holes),
// thrown as InvalidMeshError (an input error), and the options (InvalidArgumentError).
void check_input(const Mesher& engine, const MeshRequest& request);
void check_options(const Mesher& engine, const MeshRequest& request);

}  // namespace amesh::engines
