// Medit / INRIA .mesh (ASCII): Vertices, Edges, Triangles, Tetrahedra with references.
#include <sstream>

#include "core/errors.h"
#include "core/hull.h"
#include "core/io/formats.h"

namespace amesh::io {
namespace {

// Sections we do not use but must skip: keyword and the number of values per entry.
struct Skippable {
  const char* keyword;
  int values;
};
constexpr Skippable kSkippable[] = {{"Corners", 1},        {"RequiredVertices", 1},  {"Ridges", 1},
                                    {"RequiredEdges", 1},  {"RequiredTriangles", 1}, {"Normals", 3},
                                    {"Tangents", 3},       {"NormalAtVertices", 2},  {"TangentAtVertices", 2},
                                    {"TangentAtEdges", 3}, {"Quadrilaterals", 5},    {"Identifier", 0},
                                    {"Geometry", 0}};

}  // namespace

Mesh read_medit(const std::string& path) {
  TextReader in(path);
  in.set_comment('#');
  CellSoup soup;
  int dimension = 0;
  bool saw_vertices = false;
  std::size_t nv = 0;
  while (!in.at_end()) {
    const std::string_view keyword = in.token("keyword");
    if (iequals(keyword, "MeshVersionFormatted")) {
      in.integer("mesh version", 1, 4);
    } else if (iequals(keyword, "Dimension")) {
      dimension = static_cast<int>(in.integer("dimension", 2, 3));
    } else if (iequals(keyword, "Vertices")) {
      if (dimension == 0) in.fail("'Vertices' before 'Dimension'");
      const auto count = in.integer("number of vertices", 0, INT32_MAX);
      in.check_count(count, 2 * (dimension + 1), "vertices");
      soup.points.reserve(static_cast<std::size_t>(count) * 3);
      for (std::int64_t i = 0; i < count; ++i) {
        for (int c = 0; c < dimension; ++c) soup.points.push_back(in.real("vertex coordinate"));
        if (dimension == 2) soup.points.push_back(0.0);
        in.integer("vertex reference", INT32_MIN, INT32_MAX);
      }
      nv = static_cast<std::size_t>(count);
      saw_vertices = true;
    } else if (iequals(keyword, "Edges") || iequals(keyword, "Triangles") || iequals(keyword, "Tetrahedra")) {
      const int p = iequals(keyword, "Edges") ? 1 : (iequals(keyword, "Triangles") ? 2 : 3);
      if (!saw_vertices) in.fail("'" + std::string(keyword) + "' before 'Vertices'");
      const auto count = in.integer("number of cells", 0, INT32_MAX);
      in.check_count(count, 2 * (p + 2), "cells");
      auto& cells = soup.cells[static_cast<std::size_t>(p)];
      auto& refs = soup.regions[static_cast<std::size_t>(p)];
      cells.reserve(static_cast<std::size_t>(count) * static_cast<std::size_t>(p + 1));
      for (std::int64_t i = 0; i < count; ++i) {
        for (int k = 0; k <= p; ++k) {
          const auto v = in.integer("vertex id", INT32_MIN, INT32_MAX);
          if (v < 1 || static_cast<std::size_t>(v) > nv) {
            in.fail("vertex id " + std::to_string(v) + " is out of range (1.." + std::to_string(nv) + ")");
          }
          cells.push_back(static_cast<Index>(v - 1));
        }
        refs.push_back(static_cast<Index>(in.integer("reference", INT32_MIN, INT32_MAX)));
      }
      soup.has_regions[static_cast<std::size_t>(p)] = true;
    } else if (iequals(keyword, "End")) {
      break;  // customary but optional
    } else if (iequals(keyword, "Hexahedra") || iequals(keyword, "Prisms") || iequals(keyword, "Pyramids")) {
      in.fail("'" + std::string(keyword) + "' are not supported (only edges, triangles and tetrahedra)");
    } else {
      const Skippable* skip = nullptr;
      for (const auto& s : kSkippable) {
        if (iequals(keyword, s.keyword)) skip = &s;
      }
      if (!skip) in.fail("unknown keyword '" + std::string(keyword) + "'");
      if (skip->values == 0) {
        in.skip_line();
        continue;
      }
      const auto count = in.integer("number of entries", 0, INT32_MAX);
      in.check_count(count, 2 * skip->values, "entries");
      for (std::int64_t i = 0; i < count * skip->values; ++i) in.token("value");
    }
  }
  if (!saw_vertices) throw ParseError(path, 0, -1, "no 'Vertices' section");
  return finish_soup(std::move(soup), path, false, dimension);
}

void write_medit(const Mesh& mesh, const std::string& path) {
  require_kind(mesh, "Medit .mesh", {{3, 3}, {2, 3}, {2, 2}, {1, 2}, {1, 3}});
  std::ostringstream out;
  const auto d = static_cast<std::size_t>(mesh.dimension);
  out << "MeshVersionFormatted 2\nDimension " << d << "\n\nVertices\n" << mesh.vertex_count() << '\n';
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    for (std::size_t c = 0; c < d; ++c) out << format_double(mesh.points[v * d + c]) << ' ';
    out << "0\n";
  }
  auto write_cells = [&out](const char* keyword, const Mesh& m) {
    const auto k = static_cast<std::size_t>(m.vertices_per_cell());
    out << '\n' << keyword << '\n' << m.cell_count() << '\n';
    for (std::size_t c = 0; c < m.cell_count(); ++c) {
      for (std::size_t i = 0; i < k; ++i) out << m.cells[c * k + i] + 1 << ' ';
      out << (m.has_regions() ? m.regions[c] : 0) << '\n';
    }
  };
  static const char* keywords[] = {"", "Edges", "Triangles", "Tetrahedra"};
  if (mesh.cell_dimension == 3) {
    // The boundary triangles too, as other Medit readers (CGAL, mmg) expect; the reader keeps
    // only the highest dimension, so they do not come back as cells.
    HullOptions options;
    options.compact = false;
    write_cells(keywords[2], hull(mesh, options));
  }
  write_cells(keywords[mesh.cell_dimension], mesh);
  out << "\nEnd\n";
  write_text_file(path, out.str());
}

}  // namespace amesh::io
