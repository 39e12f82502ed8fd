// Reading and writing meshes in the formats mesh users exchange. The format follows from the
// file extension unless given; readers reject malformed input with a ParseError naming the file,
// the line (or byte offset) and the problem, and never allocate more than the file can hold.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/output_file.h"
#include "core/mesh.h"
#include "core/progress.h"

namespace amesh::io {

enum class MeshFormat {
  Vtu,          // VTK XML unstructured grid (.vtu), through VTK's own reader and writer
  VtkLegacy,    // legacy VTK (.vtk), UNSTRUCTURED_GRID (and POLYDATA when reading), ASCII or BINARY
  Msh22,        // Gmsh 2.2 ASCII (.msh)
  Msh41,        // Gmsh 4.1 ASCII (.msh; the default when writing .msh)
  Msh22Binary,  // Gmsh 2.2 binary (.msh)
  Msh41Binary,  // Gmsh 4.1 binary (.msh)
  TetGen,       // TetGen / Triangle .node + .ele (tetrahedra, 2D triangles) or .node + .face (surfaces)
  Poly,         // TetGen / Triangle .poly (surfaces as PLC facets, 2D segments as a PSLG)
  Medit,        // Medit / INRIA .mesh
  Off,          // Object File Format (.off)
  Obj,          // Wavefront (.obj)
  StlAscii,     // STL, ASCII
  StlBinary,    // STL, binary (the default when writing .stl)
  PlyAscii,     // Stanford PLY, ASCII
  PlyBinary,    // Stanford PLY, binary little endian (the default when writing .ply)
};

struct FormatInfo {
  MeshFormat format;
  std::string_view name;  // what --format takes: vtu, vtk, msh2, msh4, msh2-binary, msh4-binary, node, poly, mesh, off,
                          // obj, stl-ascii, stl, ply-ascii, ply
  std::string_view extension;  // with the dot
  std::string_view description;
  std::string_view holds;  // which cells and attributes survive
};

const std::vector<FormatInfo>& mesh_formats();
const FormatInfo& format_info(MeshFormat format);
// From the extension (.vtu .vtk .msh .node .ele .face .poly .mesh .off .obj .stl .ply); throws
// InvalidArgumentError for an unknown one. Reading detects ASCII/binary and the Gmsh version itself.
MeshFormat format_for_path(const std::string& path);
MeshFormat parse_format_name(std::string_view name);
// The format of an existing file: format_for_path refined by the file's first bytes (Gmsh version
// and ASCII/binary, STL and PLY ASCII/binary). Falls back to format_for_path when the header is
// not recognised (reading then names the problem).
MeshFormat detect_format(const std::string& path);

// Reads a mesh. Throws FileError (cannot open), ParseError (malformed) or InvalidMeshError.
// `progress` (optional): "reading" and "checking" stages; cancellable between them.
Mesh read_mesh(const std::string& path, std::optional<MeshFormat> format = std::nullopt, Progress* progress = nullptr);
// Writes a mesh. Throws FileError, or InvalidArgumentError when the format cannot hold the mesh
// (a tetrahedral mesh as .off, say).
void write_mesh(const Mesh& mesh, const std::string& path, std::optional<MeshFormat> format = std::nullopt,
                Progress* progress = nullptr);

}  // namespace amesh::io
