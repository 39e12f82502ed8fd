// The interface between core/io (vtu_client.cpp) and the .vtu plugin (libamesh_vtu.so), which holds
// VTK's XML reader and writer (format_vtu.cpp, vtk_grid.cpp). VTK's libraries cost every program
// start a few milliseconds of loading although most runs never touch a .vtu file; the plugin is
// opened on the first .vtu read or write. No exception crosses the boundary: the plugin returns the
// error's kind and its parts, and the client throws the same error again.
#pragma once

#include <cstdint>
#include <string>

#include "core/mesh.h"

namespace amesh::io::plugin {

enum class ErrorKind : int {
  None = 0,
  File = 1,
  Parse = 2,
  InvalidMesh = 3,
  InvalidArgument = 4,
  OutOfMemory = 5,
  Other = 6
};

struct VtuError {
  ErrorKind kind = ErrorKind::None;
  std::string message;  // what() of the error (Parse: the problem only)
  std::string file;     // Parse: the file, line and byte offset as ParseError has them
  std::int64_t line = 0;
  std::int64_t byte_offset = -1;
};

struct VtuPluginApi {
  int version;            // kVtuPluginVersion
  std::size_t mesh_size;  // sizeof(Mesh) in the plugin's build: a layout check
  void (*read)(const std::string& path, Mesh& out, VtuError& error);
  void (*write)(const Mesh& mesh, const std::string& path, VtuError& error);
};

inline constexpr int kVtuPluginVersion = 1;

}  // namespace amesh::io::plugin

// The plugin's one exported symbol.
extern "C" const amesh::io::plugin::VtuPluginApi* amesh_vtu_plugin();
