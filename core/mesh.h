// The mesh model: a simplicial complex stored as plain arrays.
//
// Vertices live in R^d (d = 2 or 3); all cells share one topological dimension p (0..3):
// p = 3 tetrahedra, p = 2 triangles (also in R^3: surfaces), p = 1 segments (hulls of triangle
// meshes), p = 0 points. Cell c uses vertices cells[c*(p+1) .. c*(p+1)+p]. A positively oriented
// cell (p = d) has positive signed measure; see core/geometry.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace amesh {

using Index = std::int32_t;

// A named per-vertex or per-cell array with `components` values per item (colour RGBA: 4).
struct Attribute {
  std::string name;
  int components = 1;
  std::vector<double> values;  // items * components
};

// The name of the colour attribute (RGBA, 0..255; per vertex, or per cell): image meshes carry it,
// the renderer and the studio draw it, PLY and OFF read and write it as their colours.
inline constexpr const char* kColourAttribute = "color";
// The name of the per-cell flag of an image mesh in fill mode: 1 for a triangle over ignored pixels
// (a transparent or ignored-colour area the mesh fills but the picture does not have), else 0.
// Pictures draw those triangles as background, not in the colours interpolated across them.
inline constexpr const char* kIgnoredAttribute = "ignored";

struct Mesh {
  int dimension = 3;           // embedding dimension d: 2 or 3
  int cell_dimension = 3;      // topological dimension p of every cell: 0..3
  std::vector<double> points;  // vertex_count * dimension coordinates
  std::vector<Index> cells;    // cell_count * (cell_dimension + 1) vertex ids, 0-based
  std::vector<Index> regions;  // empty, or one region (material) id per cell
  std::vector<Attribute> vertex_attributes;
  std::vector<Attribute> cell_attributes;

  int vertices_per_cell() const { return cell_dimension + 1; }
  std::size_t vertex_count() const { return dimension > 0 ? points.size() / static_cast<std::size_t>(dimension) : 0; }
  std::size_t cell_count() const { return cells.size() / static_cast<std::size_t>(vertices_per_cell()); }
  bool has_regions() const { return !regions.empty(); }

  const Attribute* find_vertex_attribute(std::string_view name) const;
  const Attribute* find_cell_attribute(std::string_view name) const;
  // Adds or replaces a cell / vertex attribute.
  void set_cell_attribute(Attribute attribute);
  void set_vertex_attribute(Attribute attribute);
  // Many at once, in order, as if set one by one (a name given again replaces the earlier one),
  // in time linear in their number (a PLY header may declare 100,000 properties).
  void set_cell_attributes(std::vector<Attribute> attributes);
  void set_vertex_attributes(std::vector<Attribute> attributes);
};

// Throws InvalidMeshError when array sizes disagree, a vertex id is out of range, a coordinate
// is not finite or the dimensions are unsupported. `what` names the mesh in the message.
void validate(const Mesh& mesh, const std::string& what = "mesh");

// Human-readable name of a cell kind: "tetrahedron", "triangle", "segment", "point".
std::string_view cell_kind_name(int cell_dimension);
// Plural: "tetrahedra", "triangles", "segments", "points".
std::string_view cell_kind_plural(int cell_dimension);

}  // namespace amesh
