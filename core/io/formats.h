// The readers and writers of the individual formats (internal to core/io).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/io/text_reader.h"
#include "core/mesh.h"

namespace amesh::io {

// Cells of mixed dimension as a file lists them; finish() keeps the highest dimension.
struct CellSoup {
  std::vector<double> points;                 // 3 coordinates per vertex
  std::array<std::vector<Index>, 4> cells;    // by cell dimension
  std::array<std::vector<Index>, 4> regions;  // by cell dimension; empty when the file has none
  std::array<bool, 4> has_regions{};
};

// Builds a mesh from the soup: the highest cell dimension present, vertex ids checked, 2D when
// `planar_to_2d` and every z is 0 (or `dimension` forces 2 or 3). Fails when there is no cell.
Mesh finish_soup(CellSoup&& soup, const std::string& path, bool planar_to_2d, int dimension = 0);

// Writes text; throws FileError when the file cannot be written.
void write_text_file(const std::string& path, const std::string& text);
void write_binary_file(const std::string& path, const std::string& bytes);
// Shortest text that reads back to the same double.
std::string format_double(double x);
// A region id read as a number (a "region" array of doubles): a whole number in Index's range, or
// a ParseError naming the file and the cell.
Index region_id(double value, const std::string& path, std::size_t cell);

// For the formats of surfaces in space (PLY, STL, OFF, OBJ): a 2D mesh as the same mesh at z = 0 in
// R^3 (copied into `storage`); any other mesh as it is.
const Mesh& in_space(const Mesh& mesh, Mesh& storage);

// Throws InvalidArgumentError unless mesh has cells of one of the allowed (p, d) kinds.
void require_kind(const Mesh& mesh, const char* format, std::initializer_list<std::array<int, 2>> allowed);

// .vtu through the plugin libamesh_vtu.so (vtu_client.cpp), which calls the *_with_vtk pair
// (format_vtu.cpp, in the static library amesh_vtk).
Mesh read_vtu(const std::string& path);
void write_vtu(const Mesh& mesh, const std::string& path);
Mesh read_vtu_with_vtk(const std::string& path);
void write_vtu_with_vtk(const Mesh& mesh, const std::string& path);
Mesh read_vtk_legacy(const std::string& path);
void write_vtk_legacy(const Mesh& mesh, const std::string& path);
Mesh read_msh(const std::string& path);  // 2.2 or 4.1, ASCII or binary
void write_msh22(const Mesh& mesh, const std::string& path, bool binary);
void write_msh41(const Mesh& mesh, const std::string& path, bool binary);
Mesh read_tetgen(const std::string& path);  // .node, .ele or .face (finds the siblings)
void write_tetgen(const Mesh& mesh, const std::string& path);
Mesh read_poly_mesh(const std::string& path);
void write_poly_mesh(const Mesh& mesh, const std::string& path);
Mesh read_medit(const std::string& path);
void write_medit(const Mesh& mesh, const std::string& path);
Mesh read_off(const std::string& path);
void write_off(const Mesh& mesh, const std::string& path);
Mesh read_obj(const std::string& path);
void write_obj(const Mesh& mesh, const std::string& path);
Mesh read_stl(const std::string& path);  // ASCII or binary
void write_stl(const Mesh& mesh, const std::string& path, bool binary);
Mesh read_ply(const std::string& path);  // ASCII or binary
void write_ply(const Mesh& mesh, const std::string& path, bool binary);

}  // namespace amesh::io
