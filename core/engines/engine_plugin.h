// The interface between the engines netgen and gmsh (plugin_engines.cpp) and their libraries'
// plugins (libamesh_netgen.so on nglib, libamesh_gmsh.so on the Gmsh API). The libraries pull in
// OpenCASCADE, MPI and more (about ninety shared libraries each): the programs and the worker's
// other engines do not load them; the worker opens a plugin on the first job for its engine.
// The request arrives checked and prepared (a closed, outward-oriented triangle surface in 3D; in
// 2D the domain's pieces and their boundary loops, planar_domain.h); the plugin meshes it and
// fills `out` with the cells as the library made them (2D: with the region of every triangle).
// No exception crosses the boundary: the plugin returns the error's kind and message.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "core/engines/mesher.h"
#include "core/engines/planar_domain.h"
#include "core/geometry.h"

namespace amesh::engines::plugin {

enum class EngineErrorKind : int { None = 0, Engine = 1, InvalidArgument = 2, InvalidInput = 3, OutOfMemory = 4 };

struct EngineFailure {
  EngineErrorKind kind = EngineErrorKind::None;
  std::string message;
};

// What a plugin made: the mesh (3D: tetrahedra; 2D: triangles), the request in the library's own
// terms for the report, and warnings.
struct EngineOutput {
  Mesh mesh;
  std::string options;
  std::vector<std::string> warnings;
};

struct EnginePluginApi {
  int version;                  // kEnginePluginVersion
  std::size_t mesh_size;        // sizeof(Mesh) in the plugin's build: a layout check
  std::size_t request_size;     // sizeof(MeshRequest)
  const char* engine;           // "netgen" or "gmsh"
  const char* library_version;  // the library's version, for `amesh --version` and reports
  std::size_t domain_size;      // sizeof(PlanarDomain)
  void (*mesh)(const MeshRequest& request, EngineOutput& out, EngineFailure& failure);
  // 2D: the request's PSLG as `domain` (the request's input is not used).
  void (*mesh_2d)(const PlanarDomain& domain, const MeshRequest& request, EngineOutput& out, EngineFailure& failure);
};

inline constexpr int kEnginePluginVersion = 2;

// An engine option of the request, or `fallback` (the engine class checked its range).
inline double engine_option(const MeshRequest& r, const char* name, double fallback) {
  const auto it = r.engine_options.find(name);
  return it == r.engine_options.end() ? fallback : it->second;
}

// Cells turned positive (the libraries' own orientation conventions differ): two vertices of
// each tetrahedron (triangle) of negative volume (area; core's cell_measure) swapped.
inline void orient_positively(Mesh& m) {
  const std::size_t n = static_cast<std::size_t>(m.cell_dimension) + 1;
  for (std::size_t c = 0; c < m.cell_count(); ++c)
    if (cell_measure(m, c) < 0) std::swap(m.cells[n * c], m.cells[n * c + 1]);
}

// The edge length of an equilateral triangle of area `area` (2D size bounds as lengths).
inline double triangle_edge_of_area(double area) { return std::sqrt(4.0 * area / std::sqrt(3.0)); }

// While it lives, standard output goes to /dev/null: the libraries print pages of progress there
// (the worker points its standard output at standard error, the caller's terminal or log).
// Their messages to standard error stay.
class QuietStdout {
 public:
  QuietStdout() {
    std::cout.flush();
    std::fflush(stdout);
    saved_ = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 0);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) ::dup2(null, STDOUT_FILENO);
    if (null >= 0) ::close(null);
  }
  ~QuietStdout() {
    std::cout.flush();
    std::fflush(stdout);
    if (saved_ >= 0) {
      ::dup2(saved_, STDOUT_FILENO);
      ::close(saved_);
    }
  }
  QuietStdout(const QuietStdout&) = delete;
  QuietStdout& operator=(const QuietStdout&) = delete;

 private:
  int saved_ = -1;
};

}  // namespace amesh::engines::plugin

// Each plugin's one exported symbol.
extern "C" const amesh::engines::plugin::EnginePluginApi* amesh_engine_plugin();
