// Classification of cells by shape (DOMAIN.md section 4). Every cell gets a class and a degree
// in percent telling how pronounced the class is.
//   triangles:   round (radius ratio >= 0.5), dagger (one short edge), blade (one angle near 180)
//   tetrahedra:  round; wedge, slat, needle (short edges: some face is a dagger of >= 50 %);
//                spindle, spade, cap, sliver (by the ratios of sorted dihedral angles)
// Degenerate cells (zero measure) are classified by the same rules and flagged.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/mesh.h"

namespace amesh {

enum class CellClass : std::uint8_t { Round, Dagger, Blade, Wedge, Slat, Needle, Spindle, Spade, Cap, Sliver };

// "round", "dagger", ...; parse_cell_class throws InvalidArgumentError for an unknown name.
std::string_view class_name(CellClass c);
CellClass parse_cell_class(std::string_view name);
// The classes cells of dimension p can get (triangles: 3, tetrahedra: 8).
std::vector<CellClass> classes_for_dimension(int cell_dimension);

struct Classification {
  int cell_dimension = 3;
  std::vector<CellClass> classes;        // one per cell
  std::vector<float> degrees;            // percent, 0..100
  std::vector<std::uint8_t> degenerate;  // 1 where the cell has zero measure
};

// Class and degree of every cell (triangles in R^2/R^3 or tetrahedra); uses all cores.
Classification classify_cells(const Mesh& mesh);

struct ClassCount {
  CellClass cell_class = CellClass::Round;
  std::size_t count = 0;
  double percent = 0.0;  // of all cells
};

// Count per class, in classes_for_dimension order (classes with no cell included).
std::vector<ClassCount> class_counts(const Classification& classification);
// Number of degenerate cells.
std::size_t degenerate_count(const Classification& classification);

// Ids of the cells whose class is one of `classes` and whose degree is >= min_degree percent.
std::vector<Index> filter_cells(const Classification& classification, const std::vector<CellClass>& classes,
                                double min_degree = 0.0);

// Class of a triangle with side lengths a, b, c (any order): used for triangle cells and for the
// faces of tetrahedra.
struct ClassAndDegree {
  CellClass cell_class = CellClass::Round;
  float degree = 0.0f;
};
ClassAndDegree classify_triangle(double a, double b, double c);

}  // namespace amesh
